#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/fluid/flow_quantities.h>
#include <valsalva/io/output_files.h>
#include <valsalva/scene/fluid_simulation.h>

#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace valsalva
{
  using namespace dealii;

  namespace
  {
    /// Vorticity: curl u (a scalar in 2d, a vector in 3d).
    template <int dim>
    class VorticityPostprocessor : public DataPostprocessor<dim>
    {
    public:
      void evaluate_vector_field(const DataPostprocessorInputs::Vector<dim> &inputs,
                                 std::vector<Vector<double>>                &computed) const override
      {
        for (unsigned int q = 0; q < inputs.solution_gradients.size(); ++q)
          {
            const auto &g = inputs.solution_gradients[q];
            if (dim == 2)
              computed[q](0) = g[1][0] - g[0][1];
            else
              {
                computed[q](0) = g[2][1] - g[1][2];
                computed[q](1) = g[0][2] - g[2][0];
                computed[q](2) = g[1][0] - g[0][1];
              }
          }
      }
      std::vector<std::string> get_names() const override
      {
        return std::vector<std::string>(dim == 2 ? 1 : dim, "vorticity");
      }
      std::vector<DataComponentInterpretation::DataComponentInterpretation>
      get_data_component_interpretation() const override
      {
        return std::vector<DataComponentInterpretation::DataComponentInterpretation>(
          dim == 2 ? 1 : dim,
          dim == 2 ? DataComponentInterpretation::component_is_scalar :
                     DataComponentInterpretation::component_is_part_of_vector);
      }
      UpdateFlags get_needed_update_flags() const override { return update_gradients; }
    };

  } // namespace

  template <int dim>
  FluidSimulation<dim>::FluidSimulation(Scene &scene, MPI_Comm comm, std::ostream &log)
    : scene_(scene)
    , scene_parameters_(scene.parameters())
    , comm_(comm)
    , log_(log, Utilities::MPI::this_mpi_process(comm) == 0)
    , triangulation_(comm,
                     typename Triangulation<dim>::MeshSmoothing(
                       Triangulation<dim>::limit_level_difference_at_vertices |
                       Triangulation<dim>::smoothing_on_refinement | Triangulation<dim>::smoothing_on_coarsening))
    , timer_(log_, TimerOutput::never, TimerOutput::wall_times)
    , fluid_record_(scene.parameters().output_directory + "/fluid.pvd", comm)
  {
    auto &prm = scene.prm();
    fluid_parameters_.parse_parameters(prm);
    prm.enter_subsection("Fluid");
    prm.enter_subsection("Mesh");
    mesh_parameters_.parse_parameters(prm, "Fluid/Mesh");
    prm.leave_subsection();
    boundary_conditions_.parse_parameters(prm);
    prm.leave_subsection();
    refinement_parameters_.parse_parameters(prm);
    diagnostics_parameters_.parse_parameters(prm);

    TimerOutput::Scope t(timer_, "setup");
    create_mesh(triangulation_, mesh_parameters_);
    boundary_conditions_.check_against_mesh(collect_boundary_ids(triangulation_));
    for (const auto id : diagnostics_parameters_.force_ids)
      boundary_conditions_[id]; // throws if the id has no condition
    build_circulation();
    solver_ = std::make_unique<fluid::NavierStokes<dim>>(fluid_parameters_, boundary_conditions_, triangulation_);
    solver_->setup_dofs();
    measurements_ = std::make_unique<FluidMeasurements<dim>>(diagnostics_parameters_, fluid_parameters_.density);
    if (scene_parameters_.has("coupling"))
      immersed_ = std::make_unique<ImmersedStructures<dim>>(scene_, *solver_, timer_, log);
  }

  template <int dim>
  void FluidSimulation<dim>::build_circulation()
  {
    const auto circulation_ids = boundary_conditions_.ids_of_type(fluid::BoundaryType::circulation);
    if (!scene_parameters_.has("circulation"))
      {
        for (const auto id : circulation_ids)
          AssertThrow(false,
                      ExcInvalidEntry("Fluid/Boundary conditions/Boundary " + std::to_string(id) + "/Type",
                                      "circulation",
                                      "the scene's effects do not include circulation: add it to Scene/Effects, "
                                      "or choose another type"));
        return;
      }
    AssertThrow(!scene_parameters_.steady,
                ExcInvalidEntry("Time stepping/Mode", "steady",
                                "the circulation effect needs Mode = unsteady (its models have a state in time)"));
    circulation::CirculationParameters parameters;
    parameters.parse_parameters(scene_.prm());
    std::set<types::boundary_id> model_ids;
    for (const auto &[id, model] : parameters.models)
      model_ids.insert(id);
    AssertThrow(model_ids == circulation_ids,
                ExcInvalidEntry("Circulation/Boundary ids",
                                format_boundary_ids(model_ids),
                                "it must list exactly the fluid boundaries of Type = circulation (" +
                                  format_boundary_ids(circulation_ids) + ")"));
    circulation_ = std::make_unique<circulation::Circulation>(parameters);
  }

  template <int dim>
  void FluidSimulation<dim>::impose_circulation_pressures(const double t_new, const double dt)
  {
    if (!circulation_)
      return;
    for (const auto id : circulation_->boundary_ids())
      {
        const auto law                                 = circulation_->pressure_law(id, t_new, dt);
        boundary_conditions_[id].external_pressure   = law.offset;
        boundary_conditions_[id].external_resistance = law.resistance;
      }
  }

  template <int dim>
  std::map<types::boundary_id, double> FluidSimulation<dim>::circulation_fluxes() const
  {
    std::map<types::boundary_id, double> fluxes;
    for (const auto id : circulation_->boundary_ids())
      fluxes[id] = fluid::integrate_over_boundary(solver_->mapping(), solver_->dof_handler(), solver_->solution(), id).flux;
    return fluxes;
  }

  template <int dim>
  BuildReport FluidSimulation<dim>::report() const
  {
    BuildReport r;
    r.effects         = std::vector<std::string>(scene_parameters_.effects.begin(), scene_parameters_.effects.end());
    r.n_cells         = triangulation_.n_global_active_cells();
    r.n_velocity_dofs = solver_->n_velocity_dofs();
    r.n_pressure_dofs = solver_->n_pressure_dofs();
    r.n_ranks         = Utilities::MPI::n_mpi_processes(comm_);
    if (immersed_)
      r.coupled_parts = immersed_->report();
    return r;
  }

  template <int dim>
  void FluidSimulation<dim>::refine_initial_regions()
  {
    if (!refinement_parameters_.enabled || refinement_parameters_.regions.empty())
      return;
    auto regions_only      = refinement_parameters_;
    regions_only.indicator = "none";
    for (unsigned int k = 0; k < refinement_parameters_.max_level; ++k)
      {
        if (!fluid::mark_cells(*solver_, regions_only, triangulation_))
          break;
        solver_->execute_refinement();
      }
  }

  template <int dim>
  void FluidSimulation<dim>::refine_initial_band()
  {
    if (!immersed_ || immersed_->parameters().band_level == 0)
      return;
    for (unsigned int k = 0; k < immersed_->parameters().band_level; ++k)
      {
        if (!immersed_->mark_band(triangulation_, false))
          break;
        solver_->execute_refinement();
        immersed_->fluid_mesh_changed();
        immersed_->start(); // the points again, for the next level's band
      }
  }

  template <int dim>
  void FluidSimulation<dim>::write_fields(const unsigned int step)
  {
    if (immersed_)
      immersed_->write_fields(step, solver_->time());
    TimerOutput::Scope t(timer_, "output");
    DataOut<dim>       data_out;
    data_out.attach_dof_handler(solver_->dof_handler());
    std::vector<std::string> names(dim, "velocity");
    names.emplace_back("pressure");
    std::vector<DataComponentInterpretation::DataComponentInterpretation> interpretation(
      dim, DataComponentInterpretation::component_is_part_of_vector);
    interpretation.push_back(DataComponentInterpretation::component_is_scalar);
    data_out.add_data_vector(solver_->solution(), names, DataOut<dim>::type_dof_data, interpretation);
    VorticityPostprocessor<dim> vorticity;
    data_out.add_data_vector(solver_->solution(), vorticity);
    Vector<float> level(triangulation_.n_active_cells()), subdomain(triangulation_.n_active_cells());
    for (const auto &cell : triangulation_.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          level(cell->active_cell_index())     = cell->level();
          subdomain(cell->active_cell_index()) = triangulation_.locally_owned_subdomain();
        }
    data_out.add_data_vector(level, "refinement_level");
    data_out.add_data_vector(subdomain, "subdomain");
    data_out.build_patches(solver_->mapping(), fluid_parameters_.velocity_degree, DataOut<dim>::curved_inner_cells);
    const std::string piece = data_out.write_vtu_with_pvtu_record(scene_parameters_.output_directory + "/", "fluid",
                                                                  step, comm_, 5);
    fluid_record_.add(solver_->time(), piece);
  }

  template <int dim>
  void FluidSimulation<dim>::write_summary(const std::string &status, const std::string &error) const
  {
    io::JsonObject summary;
    summary.set("scene", scene_.filename());
    summary.set("description", scene_parameters_.description);
    summary.set("status", status);
    if (!error.empty())
      summary.set("error", error);
    summary.set("effects", std::vector<std::string>(scene_parameters_.effects.begin(), scene_parameters_.effects.end()));
    summary.set("dimension", static_cast<long long>(dim));
    summary.set("mpi_ranks", static_cast<long long>(Utilities::MPI::n_mpi_processes(comm_)));
    summary.set("cells", static_cast<long long>(triangulation_.n_global_active_cells()));
    summary.set("velocity_dofs", static_cast<long long>(solver_->n_velocity_dofs()));
    summary.set("pressure_dofs", static_cast<long long>(solver_->n_pressure_dofs()));
    summary.set("dofs", static_cast<long long>(solver_->dof_handler().n_dofs()));
    summary.set("steps", static_cast<long long>(steps_taken_));
    summary.set("linear_iterations", static_cast<long long>(total_linear_iterations_));
    summary.set("average_linear_iterations",
                steps_taken_ > 0 ? double(total_linear_iterations_) / steps_taken_ : 0.0);
    summary.set("robust_preconditioner_fallbacks", static_cast<long long>(solver_->robust_fallbacks()));
    summary.set("final_time", solver_->time());
    summary.set("wall_time", wall_time_);
    io::JsonObject phases;
    for (const auto &[phase, seconds] : timer_.get_summary_data(TimerOutput::total_wall_time))
      phases.set(phase, seconds);
    summary.set("wall_time_by_phase", phases);
    if (diagnostics_parameters_.cylinder_benchmark && last_coefficients_.size() == 3)
      {
        summary.set("drag_coefficient", last_coefficients_[0]);
        summary.set("lift_coefficient", last_coefficients_[1]);
        summary.set("pressure_difference", last_coefficients_[2]);
        if (!scene_parameters_.steady)
          {
            const auto periodic = analyse_periodic_coefficients(times_, drag_, lift_, diagnostics_parameters_.diameter,
                                                                diagnostics_parameters_.mean_velocity);
            summary.set("strouhal_number", periodic.strouhal);
            summary.set("max_drag_coefficient", periodic.max_drag);
            summary.set("max_lift_coefficient", periodic.max_lift);
            summary.set("shedding_periods_analysed", static_cast<long long>(periodic.periods));
          }
      }
    if (!diagnostics_parameters_.exact_solution.empty())
      {
        const auto exact = fluid::make_expression<dim>("Diagnostics/Exact solution",
                                                       diagnostics_parameters_.exact_solution, dim + 1);
        exact->set_time(solver_->time());
        const auto [u_error, p_error] =
          fluid::compute_l2_errors(solver_->mapping(), solver_->dof_handler(), solver_->solution(), *exact);
        summary.set("velocity_l2_error", u_error);
        summary.set("pressure_l2_error", p_error);
      }
    if (circulation_)
      summary.set("circulation", circulation_->summary());
    if (immersed_)
      summary.set("coupled_parts", immersed_->summary());
    summary.write(scene_parameters_.output_directory + "/summary.json", comm_);
  }

  template <int dim>
  std::string FluidSimulation<dim>::run()
  {
    const auto start = std::chrono::steady_clock::now();
    auto       elapsed = [&]() {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    const std::string directory = scene_parameters_.output_directory;
    io::create_directory(directory, comm_);
    io::write_parameters(scene_.prm(), directory + "/parameters.prm", comm_);

    std::vector<std::string> columns = {"step", "time", "dt", "linear_iterations", "kinetic_energy",
                                        "max_velocity", "divergence_l2", "step_wall_time", "cells", "cfl"};
    for (const auto &c : measurements_->column_names())
      columns.push_back(c);
    if (circulation_)
      for (const auto &c : circulation_->column_names())
        columns.push_back(c);
    if (immersed_)
      for (const auto &c : immersed_->column_names())
        columns.push_back(c);
    io::TimeSeriesWriter series(directory + "/timeseries.csv", columns, comm_);

    try
      {
        {
          TimerOutput::Scope t(timer_, "setup");
          solver_->set_initial_condition(scene_parameters_.start_time);
          refine_initial_regions();
          if (immersed_)
            {
              immersed_->start();
              refine_initial_band();
            }
          solver_->set_initial_condition(scene_parameters_.start_time);
        }
        log_ << "Fluid: " << triangulation_.n_global_active_cells() << " cells, "
             << solver_->dof_handler().n_dofs() << " DoFs (" << solver_->n_velocity_dofs() << " velocity + "
             << solver_->n_pressure_dofs() << " pressure) on " << Utilities::MPI::n_mpi_processes(comm_)
             << " rank(s)" << std::endl;

        auto record_step = [&](const unsigned int step, const unsigned int iterations, const double step_time) {
          TimerOutput::Scope t(timer_, "diagnostics");
          const auto d = fluid::compute_flow_diagnostics(solver_->mapping(), solver_->dof_handler(),
                                                         solver_->solution(), fluid_parameters_.density);
          AssertThrow(std::isfinite(d.kinetic_energy) && std::isfinite(d.max_velocity),
                      ExcSceneError("The fluid solution is not finite (NaN or Inf) at step " + std::to_string(step) +
                                    ", time " + std::to_string(solver_->time()) +
                                    " s. The time step is probably too large for this mesh and flow."));
          // Cell CFL number: the BDF2 scheme with extrapolated convection loses accuracy (and the
          // 2D-2 benchmark its smoothness) once it is well above 1; see doc/fluid.md.
          const double cfl = scene_parameters_.steady ? 0.0 : solver_->time_step() * d.max_speed_per_length;
          if (cfl > 1 && !cfl_warning_given_)
            {
              std::ostringstream warning;
              warning << "Warning: the cell CFL number reached " << std::setprecision(3) << cfl << " at step " << step
                      << " (t = " << solver_->time() << " s); above about 1 the time discretisation loses "
                      << "accuracy. Consider a smaller Time stepping/Time step.";
              log_ << warning.str() << std::endl;
              cfl_warning_given_ = true;
            }
          std::vector<double> row = {double(step), solver_->time(), scene_parameters_.steady ? 0.0 : solver_->time_step(),
                                     double(iterations), d.kinetic_energy, d.max_velocity, d.divergence_l2, step_time,
                                     double(triangulation_.n_global_active_cells()), cfl};
          const auto measured = measurements_->measure(*solver_);
          row.insert(row.end(), measured.begin(), measured.end());
          if (circulation_)
            {
              const auto values = circulation_->column_values();
              row.insert(row.end(), values.begin(), values.end());
            }
          if (immersed_)
            {
              const auto values = immersed_->column_values();
              row.insert(row.end(), values.begin(), values.end());
            }
          series.write_row(row);
          if (diagnostics_parameters_.cylinder_benchmark)
            {
              last_coefficients_.assign(measured.end() - 3, measured.end());
              times_.push_back(solver_->time());
              drag_.push_back(last_coefficients_[0]);
              lift_.push_back(last_coefficients_[1]);
            }
          return d;
        };

        if (scene_parameters_.steady)
          {
            const auto step_start = elapsed();
            fluid::SteadySolveInfo info;
            {
              TimerOutput::Scope t(timer_, "fluid solve");
              info = solver_->solve_steady(scene_parameters_.start_time);
            }
            AssertThrow(info.converged,
                        ExcSceneError("The steady solver did not converge in " +
                                      std::to_string(info.nonlinear_iterations) + " iterations (relative residual " +
                                      Utilities::to_string(info.residual) +
                                      "). Raise Fluid/Nonlinear solver/Maximum iterations, or use Mode = unsteady."));
            steps_taken_             = 1;
            total_linear_iterations_ = info.linear_iterations;
            log_ << "Steady solve: " << info.nonlinear_iterations << " nonlinear iterations, "
                 << info.linear_iterations << " linear iterations, relative residual " << info.residual << std::endl;
            record_step(0, info.linear_iterations, elapsed() - step_start);
            write_fields(0);
          }
        else
          {
            const double dt      = scene_parameters_.time_step;
            const double t_end   = scene_parameters_.end_time;
            const auto   n_steps = static_cast<unsigned int>(
              std::ceil((t_end - scene_parameters_.start_time) / dt - 1e-9));
            solver_->set_time_step(dt);
            if (circulation_)
              circulation_->start(scene_parameters_.start_time);
            record_step(0, 0, 0.0);
            write_fields(0);
            const double loop_start = elapsed();
            for (unsigned int step = 1; step <= n_steps; ++step)
              {
                const double          step_start = elapsed();
                fluid::LinearSolveInfo info;
                {
                  TimerOutput::Scope t(timer_, "fluid solve");
                  impose_circulation_pressures(scene_parameters_.start_time + step * dt, dt);
                }
                // The explicit IBFE step: forces at the half step before, positions after the fluid.
                std::unique_ptr<fluid::BlockVector> old_solution;
                if (immersed_)
                  {
                    old_solution = std::make_unique<fluid::BlockVector>(solver_->solution());
                    immersed_->before_fluid_step(dt);
                  }
                {
                  TimerOutput::Scope t(timer_, "fluid solve");
                  info = solver_->advance(scene_parameters_.start_time + step * dt);
                }
                if (immersed_)
                  immersed_->after_fluid_step(*old_solution, dt, step);
                if (circulation_)
                  {
                    TimerOutput::Scope t(timer_, "circulation");
                    circulation_->accept(solver_->time(), dt, circulation_fluxes());
                  }
                steps_taken_ = step;
                total_linear_iterations_ += info.iterations;
                const auto d = record_step(step, info.iterations, elapsed() - step_start);

                const bool last = step == n_steps;
                if (last || (scene_parameters_.field_output_interval > 0 &&
                             step % scene_parameters_.field_output_interval == 0))
                  write_fields(step);
                const bool refine_fluid = refinement_parameters_.enabled && step % refinement_parameters_.interval == 0;
                const bool refine_band  = immersed_ && immersed_->parameters().band_level > 0 &&
                                         step % immersed_->parameters().band_interval == 0;
                if (!last && (refine_fluid || refine_band))
                  {
                    TimerOutput::Scope t(timer_, "refinement");
                    bool flagged = refine_fluid && fluid::mark_cells(*solver_, refinement_parameters_, triangulation_);
                    if (refine_band)
                      flagged = immersed_->mark_band(triangulation_, !refinement_parameters_.enabled) || flagged;
                    if (flagged)
                      {
                        solver_->execute_refinement();
                        if (immersed_)
                          immersed_->fluid_mesh_changed();
                      }
                  }
                if (step % scene_parameters_.progress_interval == 0 || last)
                  {
                    const double per_step = (elapsed() - loop_start) / step;
                    std::ostringstream line;
                    line << "step " << step << "/" << n_steps << "  t = " << std::setprecision(6)
                         << solver_->time() << " s  linear its " << info.iterations << "  max|u| "
                         << std::setprecision(4) << d.max_velocity << "  elapsed " << io::format_duration(elapsed())
                         << "  ETA " << io::format_duration(per_step * (n_steps - step));
                    log_ << line.str() << std::endl;
                  }
              }
          }
      }
    catch (ExceptionBase &e)
      {
        std::ostringstream message;
        e.print_info(message);
        wall_time_ = elapsed();
        write_summary("failed", message.str());
        throw;
      }
    wall_time_ = elapsed();
    write_summary("completed", "");
    log_ << "Results in " << directory << "/ (fluid.pvd, timeseries.csv, summary.json); wall time "
         << io::format_duration(wall_time_) << std::endl;
    return directory + "/summary.json";
  }

  template class FluidSimulation<2>;
  template class FluidSimulation<3>;
} // namespace valsalva
