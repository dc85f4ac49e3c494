#pragma once
/**
 * The Navier-Stokes terms of one cell, split by how often they change:
 * - constant: mass (rho alpha0 / dt), viscous, grad-div and the pressure coupling. They change
 *   only with the mesh or the time step, so a time step assembles them once;
 * - convection (Oseen, skew-symmetric form rho (w.grad) u + rho/2 (div w) u): the same scalar
 *   block for every velocity component, so it is computed once per cell as a matrix of the
 *   scalar shape functions and copied to the components;
 * - the Newton terms (steady solves only) and the right-hand side.
 * The loops read the shape data of the (primitive) system element as scalars, which is several
 * times faster than tensor-valued views.
 */
#include <deal.II/base/function.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/base/table.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/trilinos_parallel_block_vector.h>
#include <deal.II/lac/vector.h>

#include <vector>

namespace valsalva::fluid
{
  template <int dim>
  class MomentumCellTerms
  {
  public:
    struct Coefficients
    {
      double rho = 1, mu = 0, gamma = 0;
      double mass        = 0; ///< rho alpha0 / dt (0 when steady)
      double history_n   = 0; ///< right-hand side rho (history_n u^n + history_nm1 u^{n-1})
      double history_nm1 = 0;
    };

    MomentumCellTerms(const dealii::Mapping<dim> &mapping, const dealii::FESystem<dim> &fe,
                      const dealii::Quadrature<dim> &quadrature, const Coefficients &coefficients);

    /// Shape data on @p cell, and the fields the terms need there (nullptr: not needed):
    /// @p convecting the velocity w, @p u_n and @p u_nm1 the history of the BDF formula.
    void reinit(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
                const dealii::TrilinosWrappers::MPI::BlockVector *convecting,
                const dealii::TrilinosWrappers::MPI::BlockVector *u_n,
                const dealii::TrilinosWrappers::MPI::BlockVector *u_nm1);

    /// Adds the constant terms to @p matrix (all DoFs of the cell).
    void add_constant(dealii::FullMatrix<double> &matrix) const;
    /// Adds the convection to @p velocity_matrix (the cell's velocity DoFs, in the order of
    /// velocity_shapes()).
    void add_convection(dealii::FullMatrix<double> &velocity_matrix) const;
    /// Adds the Newton terms rho (grad w) u + rho/2 (div u) w to @p matrix (all DoFs).
    void add_newton(dealii::FullMatrix<double> &matrix) const;
    /// Adds the body force @p body_force (nullptr: none), the BDF history and, with @p newton,
    /// the Newton right-hand side rho (grad w) w + rho/2 (div w) w.
    void add_rhs(dealii::Vector<double> &rhs, const dealii::Function<dim> *body_force, const bool newton) const;
    /// Adds @p velocity_matrix (as add_convection() fills it) to @p matrix (all DoFs).
    void add_velocity_part(const dealii::FullMatrix<double> &velocity_matrix, dealii::FullMatrix<double> &matrix) const;

    /// The cell's shape functions of the velocity components, in the order of a velocity matrix.
    const std::vector<unsigned int> &velocity_shapes() const { return velocity_shapes_; }
    /// Shape functions per velocity component (a velocity matrix has dim blocks of this size).
    unsigned int                     n_scalar() const { return n_scalar_; }
    const dealii::FEValues<dim>     &fe_values() const { return fe_values_; }

  private:
    const Coefficients    coefficients_;
    dealii::FEValues<dim> fe_values_;
    const unsigned int    n_, n_q_, n_scalar_;
    /// shapes_of_[c][a]: the system shape function of component c whose base function is a.
    std::vector<std::vector<unsigned int>> shapes_of_;
    std::vector<unsigned int>              velocity_shapes_;
    dealii::Table<2, double>               phi_;      ///< (q, k)
    dealii::Table<2, dealii::Tensor<1, dim>> grad_phi_; ///< (q, k)
    std::vector<dealii::Tensor<1, dim>>    w_, u_n_, u_nm1_;
    std::vector<dealii::Tensor<2, dim>>    grad_w_;
    std::vector<double>                    div_w_;
    bool                                   has_convecting_ = false, has_history_ = false;
    mutable dealii::FullMatrix<double>     scalar_block_;        ///< scratch of add_convection()
    mutable std::vector<double>            convection_reaction_; ///< scratch of add_convection()
  };
} // namespace valsalva::fluid
