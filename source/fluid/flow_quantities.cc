#include <valsalva/fluid/flow_quantities.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>

#include <limits>

namespace valsalva::fluid
{
  using namespace dealii;

  namespace
  {
    /// Calls visit() with @p fe_face_values reinitialised on each locally owned face of boundary @p id.
    template <int dim, typename Visit>
    void for_each_boundary_face(const DoFHandler<dim> &dof_handler, const types::boundary_id id,
                                FEFaceValues<dim> &fe_face_values, const Visit &visit)
    {
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const auto &face : cell->face_iterators())
            if (face->at_boundary() && face->boundary_id() == id)
              {
                fe_face_values.reinit(cell, face);
                visit();
              }
    }
  } // namespace

  template <int dim>
  FlowDiagnostics compute_flow_diagnostics(const NavierStokes<dim> &solver)
  {
    const double              density = solver.parameters().density;
    MomentumCellTerms<dim>    velocity_at_points(solver.fe(), solver.cell_geometry(), {});
    const unsigned int        n_q = solver.cell_geometry().n_quadrature_points();
    FlowDiagnostics           d;
    double                    div_squared = 0;
    for (const auto &cell : solver.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          velocity_at_points.reinit(cell, &solver.solution(), nullptr);
          const auto  &u     = velocity_at_points.convecting_values();
          const auto  &div_u = velocity_at_points.convecting_divergence();
          const double shortest_edge = cell->minimum_vertex_distance();
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double JxW = velocity_at_points.JxW(q);
              d.kinetic_energy += 0.5 * density * u[q].norm_square() * JxW;
              d.max_velocity = std::max(d.max_velocity, u[q].norm());
              d.max_speed_per_length = std::max(d.max_speed_per_length, u[q].norm() / shortest_edge);
              div_squared += div_u[q] * div_u[q] * JxW;
              d.volume += JxW;
            }
        }
    const MPI_Comm comm = solver.communicator();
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
    for_each_boundary_face(dof_handler, id, fe_face_values, [&]() {
      fe_face_values[FEValuesExtractors::Vector(0)].get_function_values(solution, u);
      fe_face_values[FEValuesExtractors::Scalar(dim)].get_function_values(solution, p);
      for (unsigned int q = 0; q < quadrature.size(); ++q)
        {
          area += fe_face_values.JxW(q);
          flux += u[q] * fe_face_values.normal_vector(q) * fe_face_values.JxW(q);
          pressure += p[q] * fe_face_values.JxW(q);
        }
    });
    const MPI_Comm    comm = dof_handler.get_communicator();
    BoundaryIntegrals b;
    b.area          = Utilities::MPI::sum(area, comm);
    b.flux          = Utilities::MPI::sum(flux, comm);
    b.mean_pressure = b.area > 0 ? Utilities::MPI::sum(pressure, comm) / b.area : 0.0;
    return b;
  }

  template <int dim>
  Tensor<1, dim> traction_force(const Mapping<dim>      &mapping,
                                const DoFHandler<dim>   &dof_handler,
                                const BlockVector       &solution,
                                const types::boundary_id id,
                                const double             viscosity)
  {
    const auto           &fe = dof_handler.get_fe();
    const QGauss<dim - 1> quadrature(fe.degree + 1);
    FEFaceValues<dim>     fe_face_values(mapping, fe, quadrature,
                                     update_values | update_gradients | update_normal_vectors | update_JxW_values);
    std::vector<Tensor<2, dim>> grad_u(quadrature.size());
    std::vector<double>         p(quadrature.size());
    Tensor<1, dim>              force;
    for_each_boundary_face(dof_handler, id, fe_face_values, [&]() {
      fe_face_values[FEValuesExtractors::Vector(0)].get_function_gradients(solution, grad_u);
      fe_face_values[FEValuesExtractors::Scalar(dim)].get_function_values(solution, p);
      for (unsigned int q = 0; q < quadrature.size(); ++q)
        {
          const Tensor<1, dim> &n = fe_face_values.normal_vector(q);
          force += (p[q] * n - viscosity * ((grad_u[q] + transpose(grad_u[q])) * n)) * fe_face_values.JxW(q);
        }
    });
    for (unsigned int d = 0; d < dim; ++d)
      force[d] = Utilities::MPI::sum(force[d], dof_handler.get_communicator());
    return force;
  }

  template <int dim>
  PointPressureProbe<dim>::PointPressureProbe(const Point<dim> &point)
    : point_(point)
  {}

  template <int dim>
  void PointPressureProbe<dim>::locate(const NavierStokes<dim> &solver)
  {
    generation_ = solver.mesh_generation();
    dofs_.clear();
    weights_.clear();
    const auto &fe = solver.fe();
    try
      {
        const auto [cell, unit_point] = GridTools::find_active_cell_around_point(solver.mapping(), solver.dof_handler(), point_);
        if (cell.state() != IteratorState::valid || !cell->is_locally_owned())
          return;
        const Point<dim> inside = GeometryInfo<dim>::project_to_unit_cell(unit_point);
        std::vector<types::global_dof_index> cell_dofs(fe.n_dofs_per_cell());
        cell->get_dof_indices(cell_dofs);
        for (unsigned int k = 0; k < fe.n_dofs_per_cell(); ++k)
          if (fe.system_to_component_index(k).first == dim)
            {
              dofs_.push_back(cell_dofs[k]);
              weights_.push_back(fe.shape_value(k, inside));
            }
      }
    catch (...)
      {
        // Not in this rank's part of the mesh.
      }
  }

  template <int dim>
  double PointPressureProbe<dim>::value(const NavierStokes<dim> &solver)
  {
    if (generation_ != solver.mesh_generation())
      locate(solver);
    double value = 0;
    for (unsigned int i = 0; i < dofs_.size(); ++i)
      value += weights_[i] * solver.solution()(dofs_[i]);
    const double   found[2] = {dofs_.empty() ? 0.0 : 1.0, value};
    double         total[2];
    Utilities::MPI::sum(ArrayView<const double>(found, 2), solver.communicator(), ArrayView<double>(total, 2));
    return total[0] > 0 ? total[1] / total[0] : std::numeric_limits<double>::quiet_NaN();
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
  template FlowDiagnostics compute_flow_diagnostics<dim>(const NavierStokes<dim> &);                         \
  template class PointPressureProbe<dim>;                                                                     \
  template BoundaryIntegrals integrate_over_boundary<dim>(const Mapping<dim> &, const DoFHandler<dim> &,     \
                                                          const BlockVector &, const types::boundary_id);     \
  template Tensor<1, dim> traction_force<dim>(const Mapping<dim> &, const DoFHandler<dim> &, const BlockVector &, \
                                             const types::boundary_id, const double);                         \
  template std::pair<double, double> compute_l2_errors<dim>(const Mapping<dim> &, const DoFHandler<dim> &,   \
                                                            const BlockVector &, const Function<dim> &);
  INSTANTIATE(2)
  INSTANTIATE(3)
#undef INSTANTIATE
} // namespace valsalva::fluid
