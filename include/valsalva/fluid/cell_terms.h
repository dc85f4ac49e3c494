#pragma once
/**
 * The Navier-Stokes terms of one cell, split by how often they change:
 * - constant: mass (rho alpha0 / dt), viscous, grad-div and the pressure coupling. They change
 *   only with the mesh or the time step, so a time step assembles them once;
 * - convection (Oseen, skew-symmetric form rho (w.grad) u + rho/2 (div w) u): the same scalar
 *   block for every velocity component, so it is computed (and added to the global matrix)
 *   once per component as a matrix of the scalar shape functions;
 * - the Newton terms (steady solves only) and the right-hand side.
 * The loops read the shape data of the (primitive) system element as scalars, which is several
 * times faster than tensor-valued views, and each field's DoF values are read once per cell.
 * The cell's geometry comes from a CellGeometryCache: shape values are those of the reference
 * cell, and each scalar base function's gradient is mapped once and shared by the components.
 */
#include <valsalva/fluid/cell_geometry.h>

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/base/table.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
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
      double mass = 0; ///< rho alpha0 / dt (0 when steady)
    };

    /// Terms of @p fe at the quadrature points of @p geometry (which must outlive this object).
    MomentumCellTerms(const dealii::FESystem<dim> &fe, const CellGeometryCache<dim> &geometry,
                      const Coefficients &coefficients);

    /// Shape data on @p cell, and the fields the terms need there (nullptr: not needed):
    /// @p convecting the velocity w, @p history the BDF formula's history h (du/dt ~ alpha0/dt u - h).
    void reinit(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
                const dealii::TrilinosWrappers::MPI::BlockVector *convecting,
                const dealii::TrilinosWrappers::MPI::BlockVector *history);

    /// Adds the constant terms to @p matrix (all DoFs of the cell).
    void add_constant(dealii::FullMatrix<double> &matrix) const;
    /// Adds the convection to @p scalar_block (n_scalar() x n_scalar(): the block of each
    /// velocity component, rows and columns in the order of component_shapes(c)).
    void add_convection(dealii::FullMatrix<double> &scalar_block) const;
    /// Adds the Newton terms rho (grad w) u + rho/2 (div u) w to @p matrix (all DoFs).
    void add_newton(dealii::FullMatrix<double> &matrix) const;
    /// Adds the body force @p body_force (nullptr: none), the BDF history and, with @p newton,
    /// the Newton right-hand side rho (grad w) w + rho/2 (div w) w.
    void add_rhs(dealii::Vector<double> &rhs, const dealii::Function<dim> *body_force, const bool newton) const;
    /// Adds @p scalar_block (as add_convection() fills it) to every velocity component's block
    /// of @p matrix (all DoFs).
    void add_to_components(const dealii::FullMatrix<double> &scalar_block, dealii::FullMatrix<double> &matrix) const;

    /// The cell's shape functions of velocity component @p c, in the order of a scalar block.
    const std::vector<unsigned int> &component_shapes(const unsigned int c) const { return shapes_of_[c]; }
    /// Shape functions per velocity component: the size of a scalar block.
    unsigned int                     n_scalar() const { return n_scalar_; }
    /// The cell's DoFs, from the last reinit().
    const std::vector<dealii::types::global_dof_index> &dof_indices() const { return dofs_; }
    /// The convecting velocity w of the last reinit() and its divergence, at the quadrature points.
    const std::vector<dealii::Tensor<1, dim>> &convecting_values() const { return w_; }
    const std::vector<double>                 &convecting_divergence() const { return div_w_; }
    /// JxW at quadrature point @p q of the last reinit()'s cell.
    double JxW(const unsigned int q) const { return JxW_[q]; }

  private:
    /// @p field's velocity (and, unless nullptr, its gradient) at the quadrature points.
    void evaluate(const dealii::TrilinosWrappers::MPI::BlockVector &field, std::vector<dealii::Tensor<1, dim>> &values,
                  std::vector<dealii::Tensor<2, dim>> *gradients) const;

    const Coefficients            coefficients_;
    const CellGeometryCache<dim> &geometry_;
    const unsigned int            n_, n_q_, n_scalar_;
    /// shapes_of_[c][a]: the system shape function of component c whose base function is a.
    std::vector<std::vector<unsigned int>> shapes_of_;
    std::vector<dealii::types::global_dof_index> dofs_;
    mutable std::vector<double>            local_values_; ///< scratch of evaluate(): (c, a) as c * n_scalar_ + a
    dealii::Table<2, double>               phi_;      ///< (q, k) of the system element, the reference cell's
    dealii::Table<2, dealii::Tensor<1, dim>> reference_grad_phi_; ///< (q, k)
    dealii::Table<2, double>               scalar_phi_;      ///< (q, a) of the scalar velocity functions
    dealii::Table<2, dealii::Tensor<1, dim>> scalar_grad_phi_; ///< (q, a) on the last reinit()'s cell
    /// (q, k) of the system element on the last reinit()'s cell, filled on demand (only the
    /// constant and Newton terms, assembled rarely, need them).
    void                                             fill_system_gradients() const;
    mutable dealii::Table<2, dealii::Tensor<1, dim>> grad_phi_;
    mutable bool                                     system_gradients_filled_ = false;
    const double                              *JxW_    = nullptr; ///< of the last reinit()'s cell
    const dealii::Point<dim>                  *points_ = nullptr;
    const dealii::DerivativeForm<1, dim, dim> *inverse_jacobians_ = nullptr;
    std::vector<dealii::Tensor<1, dim>>    w_, history_;
    std::vector<dealii::Tensor<2, dim>>    grad_w_;
    std::vector<double>                    div_w_;
    bool                                   has_convecting_ = false, has_history_ = false;
    mutable std::vector<double>            convection_reaction_; ///< scratch of add_convection()
  };
} // namespace valsalva::fluid
