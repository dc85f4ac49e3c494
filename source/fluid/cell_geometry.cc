#include <valsalva/fluid/cell_geometry.h>

#include <deal.II/fe/fe_values.h>

namespace valsalva::fluid
{
  using namespace dealii;

  template <int dim>
  CellGeometryCache<dim>::CellGeometryCache(const Mapping<dim> &mapping, const DoFHandler<dim> &dof_handler,
                                            const Quadrature<dim> &quadrature)
    : quadrature_(quadrature)
    , n_q_(quadrature.size())
  {
    const std::size_t n = std::size_t(dof_handler.get_triangulation().n_active_cells()) * n_q_;
    JxW_.resize(n);
    inverse_jacobians_.resize(n);
    points_.resize(n);
    FEValues<dim> fe_values(mapping, dof_handler.get_fe(), quadrature,
                            update_JxW_values | update_inverse_jacobians | update_quadrature_points);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          const std::size_t first = offset(*cell);
          for (unsigned int q = 0; q < n_q_; ++q)
            {
              JxW_[first + q]               = fe_values.JxW(q);
              inverse_jacobians_[first + q] = fe_values.inverse_jacobian(q);
              points_[first + q]            = fe_values.quadrature_point(q);
            }
        }
  }

  template class CellGeometryCache<2>;
  template class CellGeometryCache<3>;
} // namespace valsalva::fluid
