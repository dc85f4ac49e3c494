#include <valsalva/fluid/flow_quantities.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>

#include <limits>

namespace valsalva::fluid
{
  using namespace dealii;

  template <int dim>
  FlowDiagnostics compute_flow_diagnostics(const Mapping<dim>    &mapping,
                                           const DoFHandler<dim> &dof_handler,
                                           const BlockVector     &solution,
                                           const double           density)
  {
    const auto       &fe = dof_handler.get_fe();
    const QGauss<dim> quadrature(fe.degree + 1);
    FEValues<dim>     fe_values(mapping, fe, quadrature, update_values | update_gradients | update_JxW_values);
    std::vector<Tensor<1, dim>>      u(quadrature.size());
    std::vector<double>              div_u(quadrature.size());
    Vector<double>                   local_values(fe.n_dofs_per_cell());
    std::vector<unsigned int>        component_of_shape(fe.n_dofs_per_cell()); // primitive element
    for (unsigned int k = 0; k < fe.n_dofs_per_cell(); ++k)
      component_of_shape[k] = fe.system_to_component_index(k).first;
    FlowDiagnostics                  d;
    double                           div_squared = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          // The cell's values read once (a ghosted Trilinos vector's element access is a hash
          // lookup) for both the values and the divergences.
          cell->get_dof_values(solution, local_values);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              u[q]     = Tensor<1, dim>();
              div_u[q] = 0;
              for (unsigned int k = 0; k < fe.n_dofs_per_cell(); ++k)
                if (const unsigned int c = component_of_shape[k]; c < dim)
                  {
                    u[q][c] += local_values[k] * fe_values.shape_value(k, q);
                    div_u[q] += local_values[k] * fe_values.shape_grad(k, q)[c];
                  }
            }
          const double shortest_edge = cell->minimum_vertex_distance();
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              d.kinetic_energy += 0.5 * density * u[q].norm_square() * fe_values.JxW(q);
              d.max_velocity = std::max(d.max_velocity, u[q].norm());
              d.max_speed_per_length = std::max(d.max_speed_per_length, u[q].norm() / shortest_edge);
              div_squared += div_u[q] * div_u[q] * fe_values.JxW(q);
              d.volume += fe_values.JxW(q);
            }
        }
    const MPI_Comm comm = dof_handler.get_communicator();
    d.kinetic_energy    = Utilities::MPI::sum(d.kinetic_energy, comm);
    d.max_velocity      = Utilities::MPI::max(d.max_velocity, comm);
    d.max_speed_per_length = Utilities::MPI::max(d.max_speed_per_length, comm);
    d.divergence_l2     = std::sqrt(Utilities::MPI::sum(div_squared, comm));
    d.volume            = Utilities::MPI::sum(d.volume, comm);
    return d;
  }

  template <int dim>
  BoundaryIntegrals integrate_over_boundary(const Mapping<dim>      &mapping,
                                            const DoFHandler<dim>   &dof_handler,
                                            const BlockVector       &solution,
                                            const types::boundary_id id)
  {
    const auto           &fe = dof_handler.get_fe();
    const QGauss<dim - 1> quadrature(fe.degree + 1);
    FEFaceValues<dim>     fe_face_values(mapping, fe, quadrature,
                                     update_values | update_normal_vectors | update_JxW_values);
    std::vector<Tensor<1, dim>> u(quadrature.size());
    std::vector<double>         p(quadrature.size());
    double                      area = 0, flux = 0, pressure = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary() && face->boundary_id() == id)
            {
              fe_face_values.reinit(cell, face);
              fe_face_values[FEValuesExtractors::Vector(0)].get_function_values(solution, u);
              fe_face_values[FEValuesExtractors::Scalar(dim)].get_function_values(solution, p);
              for (unsigned int q = 0; q < quadrature.size(); ++q)
                {
                  area += fe_face_values.JxW(q);
                  flux += u[q] * fe_face_values.normal_vector(q) * fe_face_values.JxW(q);
                  pressure += p[q] * fe_face_values.JxW(q);
                }
            }
    const MPI_Comm    comm = dof_handler.get_communicator();
    BoundaryIntegrals b;
    b.area          = Utilities::MPI::sum(area, comm);
    b.flux          = Utilities::MPI::sum(flux, comm);
    b.mean_pressure = b.area > 0 ? Utilities::MPI::sum(pressure, comm) / b.area : 0.0;
    return b;
  }

  template <int dim>
  double point_pressure(const Mapping<dim>    &mapping,
                        const DoFHandler<dim> &dof_handler,
                        const BlockVector     &solution,
                        const Point<dim>      &point)
  {
    double value = 0, found = 0;
    try
      {
        const auto cell_and_point = GridTools::find_active_cell_around_point(mapping, dof_handler, point);
        if (cell_and_point.first.state() == IteratorState::valid && cell_and_point.first->is_locally_owned())
          {
            const Quadrature<dim> q(GeometryInfo<dim>::project_to_unit_cell(cell_and_point.second));
            FEValues<dim>         fe_values(mapping, dof_handler.get_fe(), q, update_values);
            fe_values.reinit(cell_and_point.first);
            std::vector<double> p(1);
            fe_values[FEValuesExtractors::Scalar(dim)].get_function_values(solution, p);
            value = p[0];
            found = 1;
          }
      }
    catch (...)
      {
        // Not in this rank's part of the mesh.
      }
    const MPI_Comm comm     = dof_handler.get_communicator();
    const double   n_found  = Utilities::MPI::sum(found, comm);
    return n_found > 0 ? Utilities::MPI::sum(value, comm) / n_found : std::numeric_limits<double>::quiet_NaN();
  }

  template <int dim>
  std::pair<double, double> compute_l2_errors(const Mapping<dim>    &mapping,
                                              const DoFHandler<dim> &dof_handler,
                                              const BlockVector     &solution,
                                              const Function<dim>   &exact)
  {
    const auto       &fe = dof_handler.get_fe();
    const QGauss<dim> quadrature(fe.degree + 2);
    FEValues<dim>     fe_values(mapping, fe, quadrature, update_values | update_quadrature_points | update_JxW_values);
    const unsigned int          n_q = quadrature.size();
    std::vector<Tensor<1, dim>> u(n_q);
    std::vector<double>         p(n_q);
    std::vector<Vector<double>> exact_values(n_q, Vector<double>(dim + 1));
    // Pass 1: mean pressure difference. Pass 2: errors.
    double mean_difference = 0, volume = 0, u_error = 0, p_error = 0;
    for (unsigned int pass = 0; pass < 2; ++pass)
      {
        for (const auto &cell : dof_handler.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              fe_values.reinit(cell);
              fe_values[FEValuesExtractors::Vector(0)].get_function_values(solution, u);
              fe_values[FEValuesExtractors::Scalar(dim)].get_function_values(solution, p);
              exact.vector_value_list(fe_values.get_quadrature_points(), exact_values);
              for (unsigned int q = 0; q < n_q; ++q)
                {
                  const double dp = p[q] - exact_values[q][dim];
                  if (pass == 0)
                    {
                      mean_difference += dp * fe_values.JxW(q);
                      volume += fe_values.JxW(q);
                      continue;
                    }
                  for (unsigned int d = 0; d < dim; ++d)
                    u_error += std::pow(u[q][d] - exact_values[q][d], 2) * fe_values.JxW(q);
                  p_error += std::pow(dp - mean_difference, 2) * fe_values.JxW(q);
                }
            }
        if (pass == 0)
          {
            const MPI_Comm comm = dof_handler.get_communicator();
            mean_difference     = Utilities::MPI::sum(mean_difference, comm) / Utilities::MPI::sum(volume, comm);
          }
      }
    const MPI_Comm comm = dof_handler.get_communicator();
    return {std::sqrt(Utilities::MPI::sum(u_error, comm)), std::sqrt(Utilities::MPI::sum(p_error, comm))};
  }

#define INSTANTIATE(dim)                                                                                       \
  template FlowDiagnostics compute_flow_diagnostics<dim>(const Mapping<dim> &, const DoFHandler<dim> &,      \
                                                         const BlockVector &, const double);                  \
  template BoundaryIntegrals integrate_over_boundary<dim>(const Mapping<dim> &, const DoFHandler<dim> &,     \
                                                          const BlockVector &, const types::boundary_id);     \
  template double point_pressure<dim>(const Mapping<dim> &, const DoFHandler<dim> &, const BlockVector &,    \
                                      const Point<dim> &);                                                    \
  template std::pair<double, double> compute_l2_errors<dim>(const Mapping<dim> &, const DoFHandler<dim> &,   \
                                                            const BlockVector &, const Function<dim> &);
  INSTANTIATE(2)
  INSTANTIATE(3)
#undef INSTANTIATE
} // namespace valsalva::fluid
