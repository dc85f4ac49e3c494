#pragma once
/**
 * The mapped geometry of every locally owned cell at the points of one quadrature rule: JxW,
 * the inverse Jacobian and the points themselves, computed once per mesh. A time step's
 * assembly and the step's diagnostics visit every cell of a mesh that changes only at a
 * refinement; reading these from memory instead of evaluating a curved MappingQ at each visit
 * is most of what a small 2D step saves (doc/performance.md). Memory: (dim^2 + dim + 1) doubles
 * per quadrature point, 1.9 kB per cell for Q2 velocities in 3D.
 */
#include <deal.II/base/derivative_form.h>
#include <deal.II/base/point.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/grid/tria_accessor.h>

#include <vector>

namespace valsalva::fluid
{
  template <int dim>
  class CellGeometryCache
  {
  public:
    CellGeometryCache(const dealii::Mapping<dim> &mapping, const dealii::DoFHandler<dim> &dof_handler,
                      const dealii::Quadrature<dim> &quadrature);

    const dealii::Quadrature<dim> &quadrature() const { return quadrature_; }
    unsigned int                   n_quadrature_points() const { return n_q_; }

    /// The n_quadrature_points() values on a locally owned @p cell.
    const double *JxW(const dealii::CellAccessor<dim> &cell) const { return &JxW_[offset(cell)]; }
    const dealii::DerivativeForm<1, dim, dim> *inverse_jacobians(const dealii::CellAccessor<dim> &cell) const
    {
      return &inverse_jacobians_[offset(cell)];
    }
    const dealii::Point<dim> *points(const dealii::CellAccessor<dim> &cell) const { return &points_[offset(cell)]; }

  private:
    std::size_t offset(const dealii::CellAccessor<dim> &cell) const
    {
      Assert(cell.is_locally_owned(), dealii::ExcMessage("The geometry is cached for locally owned cells only"));
      return std::size_t(cell.active_cell_index()) * n_q_;
    }

    const dealii::Quadrature<dim>                    quadrature_;
    const unsigned int                               n_q_;
    std::vector<double>                              JxW_;
    std::vector<dealii::DerivativeForm<1, dim, dim>> inverse_jacobians_;
    std::vector<dealii::Point<dim>>                  points_;
  };
} // namespace valsalva::fluid
