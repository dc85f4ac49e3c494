#pragma once
/**
 * Fibre frames of a part, per cell and quadrature point: constant (a block of tissue with the
 * mean fibre along a given axis) or by the paper's Poisson interpolation on the leaflet mesh:
 * Laplace(u) = 0 with u = 0 on the attachment line and 1 on the free edge, Laplace(v) = 0 with
 * v = 0 on the ventricular and 1 on the aortic face (zero Neumann elsewhere);
 * v1 = grad u x grad v / |.|, v3 = grad v / |.|, v2 = v3 x v1.
 */
#include <valsalva/structure/material_laws.h>
#include <valsalva/structure/part.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/lac/trilinos_vector.h>

#include <list>
#include <memory>
#include <set>
#include <vector>

namespace valsalva::structure
{
  struct FibreParameters
  {
    std::string  source = "none"; ///< none, constant or Poisson
    Tensor<1, 3> mean_direction, in_layer_normal;
    std::set<dealii::types::boundary_id> attachment_ids, free_edge_ids, ventricular_ids, aortic_ids;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm, const std::string &path);
    /// Poisson fibres on the ids of the idealised_leaflet generator (1 attachment, 2 free edge,
    /// 3 ventricular, 4 aortic face).
    static FibreParameters idealised_leaflet();
  };

  template <int dim>
  class FibreField
  {
  public:
    /// Builds the field (solving the two Poisson problems if asked).
    FibreField(const Part<dim> &part, const FibreParameters &parameters);

    /// The frames at the points of @p quadrature of every locally owned cell, by active cell
    /// index (computed once per quadrature rule and kept).
    const std::vector<std::vector<FibreFrame>> &frames(const dealii::Quadrature<dim> &quadrature) const;
    /// The cell average of the frames at the part's quadrature, re-orthonormalised (output).
    FibreFrame cell_average(const unsigned int active_cell_index) const;

    bool defined() const { return parameters_.source != "none"; }
    /// The Poisson fields u and v (with ghosts), empty unless Source = Poisson.
    const dealii::TrilinosWrappers::MPI::Vector &u() const { return u_; }
    const dealii::TrilinosWrappers::MPI::Vector &v() const { return v_; }
    const dealii::DoFHandler<dim>               &scalar_dof_handler() const { return scalar_dofs_; }

  private:
    dealii::TrilinosWrappers::MPI::Vector solve_laplace(const std::set<dealii::types::boundary_id> &zero_ids,
                                                        const std::set<dealii::types::boundary_id> &one_ids);

    const Part<dim>                                             &part_;
    FibreParameters                                              parameters_;
    std::unique_ptr<dealii::FiniteElement<dim>>                  scalar_fe_;
    dealii::DoFHandler<dim>                                      scalar_dofs_;
    dealii::TrilinosWrappers::MPI::Vector                        u_, v_;
    // A list: references handed out stay valid when another rule is added.
    mutable std::list<std::pair<const dealii::Quadrature<dim> *, std::vector<std::vector<FibreFrame>>>> cache_;
  };
} // namespace valsalva::structure
