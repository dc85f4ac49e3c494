#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/fluid/adaptive_refinement.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/grid_refinement.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/numerics/error_estimator.h>

namespace valsalva::fluid
{
  using namespace dealii;

  template <int dim>
  void RefinementParameters<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Adaptive refinement");
    prm.declare_entry("Enabled", "false", Patterns::Bool(), "Refine and coarsen the fluid mesh during the run.");
    prm.declare_entry("Interval", "10", Patterns::Integer(1), "Steps between two refinements.");
    prm.declare_entry("Indicator",
                      "kelly",
                      Patterns::Selection("kelly|vorticity|none"),
                      "kelly: Kelly estimator of the velocity; vorticity: |curl u| h; none: only "
                      "the regions below.");
    prm.declare_entry("Refine fraction", "0.3", Patterns::Double(0, 1), "Fraction of cells (by count) refined.");
    prm.declare_entry("Coarsen fraction", "0.1", Patterns::Double(0, 1), "Fraction of cells (by count) coarsened.");
    prm.declare_entry("Minimum level", "0", Patterns::Integer(0, 20), "No cell is coarsened below this level.");
    prm.declare_entry("Maximum level", "2", Patterns::Integer(0, 20), "No cell is refined beyond this level.");
    prm.declare_entry("Regions",
                      "",
                      Patterns::Anything(),
                      "Boxes kept at the maximum level, as 'lower corner : upper corner' pairs "
                      "separated by ';', coordinates by ',' (cm), e.g. 0.1, 0.1 : 0.3, 0.3");
    prm.leave_subsection();
  }

  template <int dim>
  void RefinementParameters<dim>::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Adaptive refinement");
    enabled          = prm.get_bool("Enabled");
    interval         = prm.get_integer("Interval");
    indicator        = prm.get("Indicator");
    refine_fraction  = prm.get_double("Refine fraction");
    coarsen_fraction = prm.get_double("Coarsen fraction");
    min_level        = prm.get_integer("Minimum level");
    max_level        = prm.get_integer("Maximum level");
    const std::string regions_text = prm.get("Regions");
    prm.leave_subsection();
    AssertThrow(min_level <= max_level,
                ExcInvalidEntry("Adaptive refinement/Minimum level",
                                std::to_string(min_level),
                                "it must not exceed the Maximum level (" + std::to_string(max_level) + ")"));
    AssertThrow(refine_fraction + coarsen_fraction <= 1,
                ExcInvalidEntry("Adaptive refinement/Refine fraction",
                                std::to_string(refine_fraction),
                                "Refine fraction + Coarsen fraction must not exceed 1"));
    regions.clear();
    for (const auto &box : split_and_trim(regions_text, ';'))
      {
        const auto corners = split_and_trim(box, ':');
        AssertThrow(corners.size() == 2,
                    ExcInvalidEntry("Adaptive refinement/Regions", regions_text,
                                    "each box is 'lower corner : upper corner'"));
        const auto lower = parse_points<dim>("Adaptive refinement/Regions", corners[0]);
        const auto upper = parse_points<dim>("Adaptive refinement/Regions", corners[1]);
        regions.emplace_back(std::make_pair(lower[0], upper[0]));
      }
  }

  template <int dim>
  bool mark_cells(const NavierStokes<dim>              &solver,
                  const RefinementParameters<dim>      &parameters,
                  parallel::distributed::Triangulation<dim> &triangulation)
  {
    const auto &dof_handler = solver.dof_handler();
    if (parameters.indicator != "none")
      {
        Vector<float> indicator(triangulation.n_active_cells());
        const FEValuesExtractors::Vector velocities(0);
        if (parameters.indicator == "kelly")
          KellyErrorEstimator<dim>::estimate(solver.mapping(), dof_handler,
                                             QGauss<dim - 1>(solver.fe().degree + 1),
                                             {}, solver.solution(), indicator,
                                             solver.fe().component_mask(velocities));
        else
          {
            const QGauss<dim> quadrature(solver.fe().degree);
            FEValues<dim>     fe_values(solver.mapping(), solver.fe(), quadrature, update_gradients | update_JxW_values);
            std::vector<Tensor<2, dim>> grad_u(quadrature.size());
            for (const auto &cell : dof_handler.active_cell_iterators())
              if (cell->is_locally_owned())
                {
                  fe_values.reinit(cell);
                  fe_values[velocities].get_function_gradients(solver.solution(), grad_u);
                  double integral = 0, volume = 0;
                  for (unsigned int q = 0; q < quadrature.size(); ++q)
                    {
                      const auto   antisymmetric = grad_u[q] - transpose(grad_u[q]);
                      integral += antisymmetric.norm() / std::sqrt(2.0) * fe_values.JxW(q);
                      volume += fe_values.JxW(q);
                    }
                  indicator(cell->active_cell_index()) = integral / volume * cell->diameter();
                }
          }
        parallel::distributed::GridRefinement::refine_and_coarsen_fixed_number(
          triangulation, indicator, parameters.refine_fraction, parameters.coarsen_fraction);
      }
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const bool in_region = std::any_of(parameters.regions.begin(), parameters.regions.end(),
                                             [&](const auto &box) { return box.point_inside(cell->center()); });
          if (in_region)
            {
              cell->clear_coarsen_flag();
              if (static_cast<unsigned int>(cell->level()) < parameters.max_level)
                cell->set_refine_flag();
            }
          if (static_cast<unsigned int>(cell->level()) >= parameters.max_level)
            cell->clear_refine_flag();
          if (static_cast<unsigned int>(cell->level()) <= parameters.min_level)
            cell->clear_coarsen_flag();
        }
    bool any = false;
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned() && (cell->refine_flag_set() || cell->coarsen_flag_set()))
        any = true;
    return Utilities::MPI::logical_or(any, triangulation.get_communicator());
  }

  template struct RefinementParameters<2>;
  template struct RefinementParameters<3>;
  template bool mark_cells<2>(const NavierStokes<2> &, const RefinementParameters<2> &, parallel::distributed::Triangulation<2> &);
  template bool mark_cells<3>(const NavierStokes<3> &, const RefinementParameters<3> &, parallel::distributed::Triangulation<3> &);
} // namespace valsalva::fluid
