#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/base/mesh.h>
#include <valsalva/fluid/flow_quantities.h>
#include <valsalva/io/output_files.h>
#include <valsalva/scene/fluid_simulation.h>

#include <deal.II/dofs/dof_tools.h>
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

    io::CheckpointParameters parse_checkpoint_parameters(ParameterHandler &prm)
    {
      io::CheckpointParameters parameters;
      parameters.parse_parameters(prm);
      return parameters;
    }

    /// The scene's effects as one line, as a checkpoint records them.
    std::string effects_text(const SceneParameters &parameters)
    {
      return join(std::vector<std::string>(parameters.effects.begin(), parameters.effects.end()), ", ");
    }

    std::string describe_time(const double t)
    {
      std::ostringstream s;
      s << std::setprecision(6) << t << " s";
      return s.str();
    }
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
    , checkpoint_parameters_(parse_checkpoint_parameters(scene.prm()))
    , checkpoints_(scene.parameters().output_directory, checkpoint_parameters_, comm)
    , time_origin_(scene.parameters().start_time)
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
    if (fluid_parameters_.excluded_region.enabled())
      exclude_region();
    solver_->setup_dofs();
    if (excluded_surface_)
      log_excluded_region();
    measurements_ = std::make_unique<FluidMeasurements<dim>>(diagnostics_parameters_, fluid_parameters_.density);
    if (scene_parameters_.has("coupling"))
      {
        immersed_ = std::make_unique<ImmersedStructures<dim>>(scene_, *solver_, timer_, log);
        if (Utilities::MPI::n_mpi_processes(comm_) > 1)
          load_balance_ = std::make_unique<CouplingLoadBalance<dim>>(triangulation_, *immersed_,
                                                                     immersed_->parameters().partition_by_coupling);
      }
  }

  template <int dim>
  void FluidSimulation<dim>::exclude_region()
  {
    const auto &region = fluid_parameters_.excluded_region;
    const auto &parts  = scene_.structure().parts;
    const auto  part   = std::find_if(parts.begin(), parts.end(), [&](const auto &p) { return p.name == region.part; });
    AssertThrow(part != parts.end(),
                ExcInvalidEntry("Fluid/Excluded region/Part", region.part,
                                "the name of one of the parts in Structure/Parts (a part used only for its surface needs no "
                                "structure effect), or empty for no excluded region"));
    // The reference configuration: the tethered wall this is meant for stays within a fraction
    // of a spacing of it.
    Triangulation<dim> mesh;
    create_mesh(mesh, part->discretisation.mesh);
    excluded_surface_ = std::make_shared<fluid::SurfaceExterior<dim>>(mesh, region.surface_ids,
                                                                       "Fluid/Excluded region/Surface boundary ids");
    solver_->set_excluded_region(excluded_surface_, region.depth_tolerance);
  }

  template <int dim>
  void FluidSimulation<dim>::log_excluded_region() const
  {
    const auto &dofs    = solver_->dof_handler();
    const auto  at_rest = solver_->excluded_dofs() & dofs.locally_owned_dofs();
    const auto &region = fluid_parameters_.excluded_region;
    log_ << "Excluded region (beyond part " << region.part << "'s surface " << format_boundary_ids(region.surface_ids)
         << "): " << Utilities::MPI::sum(at_rest.n_elements(), comm_) << " of " << dofs.n_dofs()
         << " fluid DoFs held at rest, up to " << Utilities::MPI::max(solver_->excluded_depth(), comm_)
         << " cm inside the surface (Depth tolerance " << region.depth_tolerance << ")." << std::endl;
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
      {
        // The run refines the regions and the band before its first step; the dry run has not.
        const unsigned int finest = triangulation_.n_global_levels() - 1;
        unsigned int       target = finest;
        if (refinement_parameters_.enabled && !refinement_parameters_.regions.empty())
          target = std::max(target, refinement_parameters_.max_level);
        target          = std::max(target, immersed_->parameters().band_level);
        r.coupled_parts = immersed_->report(target - finest);
      }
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
  void FluidSimulation<dim>::balance_coupling_load()
  {
    if (!load_balance_)
      return;
    auto describe = [this]() {
      const auto         b = load_balance_->balance();
      std::ostringstream s;
      s << std::setprecision(3) << b.pair_imbalance << " times the mean share of the coupling's " << b.total_pairs
        << " point-cell pairs and " << b.work_imbalance << " times the mean work ("
        << CouplingLoadBalance<dim>::cell_weight << " pairs per cell plus the pairs)";
      return s.str();
    };
    if (load_balance_->weighted())
      {
        const std::string by_count = describe();
        solver_->execute_repartition();
        immersed_->fluid_mesh_changed();
        immersed_->place_points();
        log_ << "Fluid mesh partitioned by the coupling's work: the busiest rank has " << describe()
             << "; partitioned by cell count it had " << by_count << "." << std::endl;
      }
    else
      log_ << "Fluid mesh partitioned by cell count: the busiest rank has " << describe() << "." << std::endl;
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
    if (std::isfinite(solver_->diffusion_number()))
      summary.set("diffusion_number", solver_->diffusion_number());
    for (const auto &[method, solves] : solver_->solves_by_velocity_preconditioner())
      summary.set("solves_with_velocity_preconditioner_" + method, static_cast<long long>(solves));
    summary.set("final_time", solver_->time());
    if (!restarted_from_.empty())
      summary.set("restarted_from", restarted_from_);
    if (!checkpoints_.latest().empty())
      summary.set("latest_checkpoint", checkpoints_.latest());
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
  double FluidSimulation<dim>::step_time(const unsigned int step) const
  {
    return time_origin_ + (step - time_origin_step_) * scene_parameters_.time_step;
  }

  template <int dim>
  typename FluidSimulation<dim>::StepSnapshot FluidSimulation<dim>::take_snapshot(const unsigned int step) const
  {
    StepSnapshot s;
    s.valid = true;
    s.step  = step;
    s.fluid = solver_->history();
    if (immersed_)
      s.parts = immersed_->snapshot();
    if (circulation_)
      circulation_->save(s.circulation);
    s.steps_taken       = steps_taken_;
    s.linear_iterations = total_linear_iterations_;
    s.n_coefficients    = times_.size();
    return s;
  }

  template <int dim>
  void FluidSimulation<dim>::restore_snapshot(const StepSnapshot &s)
  {
    solver_->restore(s.fluid);
    if (immersed_)
      immersed_->restore(s.parts);
    if (circulation_)
      circulation_->load(s.circulation);
    steps_taken_             = s.steps_taken;
    total_linear_iterations_ = s.linear_iterations;
    times_.resize(s.n_coefficients);
    drag_.resize(s.n_coefficients);
    lift_.resize(s.n_coefficients);
  }

  template <int dim>
  std::string FluidSimulation<dim>::write_checkpoint(const unsigned int step, const double wall_seconds)
  {
    TimerOutput::Scope t(timer_, "checkpoint");
    const std::string  folder = checkpoints_.begin(step, wall_seconds);
    solver_->save(io::CheckpointStore::mesh_file(folder));
    io::CheckpointStore::kill_point(step);

    io::StateArchive archive;
    archive.set_text("scene/file", scene_.filename());
    archive.set_text("scene/effects", effects_text(scene_parameters_));
    archive.set("scene/dimension", dim);
    archive.set("scene/start time", scene_parameters_.start_time);
    archive.set("scene/ranks", Utilities::MPI::n_mpi_processes(comm_));
    archive.set("fluid/velocity degree", fluid_parameters_.velocity_degree);
    archive.set("run/step", step);
    archive.set("run/time origin step", time_origin_step_);
    archive.set("run/time origin", time_origin_);
    archive.set("run/steps taken", steps_taken_);
    archive.set("run/linear iterations", total_linear_iterations_);
    archive.set("run/cfl warning given", cfl_warning_given_ ? 1.0 : 0.0);
    archive.set("run/coefficients/time", times_);
    archive.set("run/coefficients/drag", drag_);
    archive.set("run/coefficients/lift", lift_);
    const auto history = solver_->history();
    archive.set("fluid/time", history.time);
    archive.set("fluid/dt", history.dt);
    archive.set("fluid/history steps", history.history_steps);
    archive.set("fluid/fingerprint", solver_->fingerprint());
    archive.set("fluid/cells", triangulation_.n_global_active_cells());
    fluid_record_.save(archive, "fluid/pvd");
    if (circulation_)
      circulation_->save(archive);
    if (immersed_)
      immersed_->save(archive);
    if (Utilities::MPI::this_mpi_process(comm_) == 0)
      archive.write(io::CheckpointStore::state_file(folder));
    return checkpoints_.commit(step);
  }

  template <int dim>
  void FluidSimulation<dim>::check_compatible(const io::StateArchive &archive, const std::string &folder) const
  {
    const std::string effects = effects_text(scene_parameters_);
    auto mismatch = [&](const std::string &what, const std::string &theirs, const std::string &ours) {
      return ExcSceneError("The checkpoint <" + folder + "> cannot continue this scene: its " + what + " is " + theirs +
                           ", this scene's is " + ours + ". Restart with the scene of the interrupted run (" +
                           archive.text("scene/file") + "), changing only what does not alter the state "
                           "(End time, output intervals, checkpoints).");
    };
    AssertThrow(archive.text("scene/effects") == effects, mismatch("Scene/Effects", archive.text("scene/effects"), effects));
    AssertThrow(archive.get_count("scene/dimension") == dim,
                mismatch("Scene/Dimension", std::to_string(archive.get_count("scene/dimension")), std::to_string(dim)));
    AssertThrow(archive.get_count("fluid/velocity degree") == fluid_parameters_.velocity_degree,
                mismatch("Fluid/Velocity degree", std::to_string(archive.get_count("fluid/velocity degree")),
                         std::to_string(fluid_parameters_.velocity_degree)));
    AssertThrow(archive.get_scalar("scene/start time") == scene_parameters_.start_time,
                mismatch("Time stepping/Start time", Utilities::to_string(archive.get_scalar("scene/start time")),
                         Utilities::to_string(scene_parameters_.start_time)));
  }

  template <int dim>
  unsigned int FluidSimulation<dim>::resume(const std::string &folder)
  {
    TimerOutput::Scope t(timer_, "checkpoint");
    const auto         archive = io::StateArchive::read(io::CheckpointStore::state_file(folder));
    check_compatible(archive, folder);
    // deal.II loads a refined mesh onto its coarse mesh only.
    triangulation_.clear();
    MeshParameters coarse     = mesh_parameters_;
    coarse.global_refinements = 0;
    create_mesh(triangulation_, coarse);
    typename fluid::NavierStokes<dim>::History history;
    history.time          = archive.get_scalar("fluid/time");
    history.dt            = archive.get_scalar("fluid/dt");
    history.history_steps = archive.get_count("fluid/history steps");
    const unsigned int step = archive.get_count("run/step");
    time_origin_step_       = archive.get_count("run/time origin step");
    time_origin_            = archive.get_scalar("run/time origin");
    const bool new_time_step = history.dt != scene_parameters_.time_step;
    if (new_time_step)
      {
        // A new time step (after a stability-guard stop, say): BDF2's history was taken with the
        // old one, so the next step is BDF1, and step times count from the checkpoint.
        log_ << "Time step changed from " << history.dt << " s (checkpoint) to " << scene_parameters_.time_step
             << " s: the first step after the restart is BDF1 (the fluid's, and the parts' BDF2 positions)." << std::endl;
        history.history_steps = 0;
        time_origin_step_     = step;
        time_origin_          = history.time;
      }
    solver_->load(io::CheckpointStore::mesh_file(folder), history);
    const auto expected = archive.get("fluid/fingerprint"), found = solver_->fingerprint();
    for (unsigned int i = 0; i < found.size() && i < expected.size(); ++i)
      AssertThrow(std::abs(found[i] - expected[i]) <= 1e-10 * std::max(std::abs(expected[i]), 1e-300),
                  ExcSceneError("The checkpoint <" + folder + "> is corrupt: the fluid fields read from " +
                                io::CheckpointStore::mesh_file(folder) + " do not match the norms recorded in its "
                                "state.txt. Restart from an earlier checkpoint."));
    if (circulation_)
      circulation_->load(archive);
    if (immersed_)
      {
        immersed_->load(archive, !new_time_step);
        if (load_balance_ && load_balance_->weighted())
          {
            immersed_->place_points();
            balance_coupling_load();
          }
      }
    fluid_record_.load(archive, "fluid/pvd");
    steps_taken_             = archive.get_count("run/steps taken");
    total_linear_iterations_ = archive.get_count("run/linear iterations");
    cfl_warning_given_       = archive.get_scalar("run/cfl warning given") != 0;
    times_                   = archive.get("run/coefficients/time");
    drag_                    = archive.get("run/coefficients/drag");
    lift_                    = archive.get("run/coefficients/lift");
    checkpoints_.set_latest(folder);
    return step;
  }

  template <int dim>
  std::string FluidSimulation<dim>::run(const std::string &restart)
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

    const std::string restart_argument = restart.empty() ? checkpoint_parameters_.restart_from : restart;
    AssertThrow(restart_argument.empty() || !scene_parameters_.steady,
                ExcInvalidEntry("Checkpoints/Restart from (or --restart)", restart_argument,
                                "a steady scene has no time steps to continue (Time stepping/Mode = steady)"));
    std::unique_ptr<io::TimeSeriesWriter> series;
    StepSnapshot                          last_good; // the start of the current step
    unsigned int                          current_step = 0;

    try
      {
        unsigned int first_step = 1;
        if (!restart_argument.empty())
          {
            restarted_from_           = io::CheckpointStore::resolve(restart_argument);
            const unsigned int step   = resume(restarted_from_);
            first_step                = step + 1;
            series = std::make_unique<io::TimeSeriesWriter>(directory + "/timeseries.csv", columns, comm_, step);
            log_ << "Restarted from " << restarted_from_ << ": step " << step << ", t = "
                 << describe_time(solver_->time()) << std::endl;
            // Later checkpoints belong to the interrupted run's future, which this run replaces.
            if (const unsigned int removed = checkpoints_.discard_after(step); removed > 0)
              log_ << "Removed " << removed << " checkpoint(s) after step " << step << " in " << directory
                   << "/checkpoints (the time series continues from step " << step << " too)." << std::endl;
          }
        else
          {
            series = std::make_unique<io::TimeSeriesWriter>(directory + "/timeseries.csv", columns, comm_);
            // A fresh run rewrites the results; an earlier run's checkpoints would not match them.
            if (const unsigned int removed = checkpoints_.discard_after(-1); removed > 0)
              log_ << "Removed " << removed << " checkpoint(s) of an earlier run in " << directory << "/checkpoints."
                   << std::endl;
            io::remove_earlier_series(directory, log_, comm_);
            TimerOutput::Scope t(timer_, "setup");
            solver_->set_initial_condition(scene_parameters_.start_time);
            refine_initial_regions();
            if (immersed_)
              {
                immersed_->start();
                refine_initial_band();
                balance_coupling_load();
                immersed_->log_placement();
              }
            solver_->set_initial_condition(scene_parameters_.start_time);
          }
        log_ << "Fluid: " << triangulation_.n_global_active_cells() << " cells, "
             << solver_->dof_handler().n_dofs() << " DoFs (" << solver_->n_velocity_dofs() << " velocity + "
             << solver_->n_pressure_dofs() << " pressure) on " << Utilities::MPI::n_mpi_processes(comm_)
             << " rank(s)" << std::endl;

        auto record_step = [&](const unsigned int step, const unsigned int iterations, const double step_time) {
          TimerOutput::Scope t(timer_, "diagnostics");
          const auto d = fluid::compute_flow_diagnostics(*solver_);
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
          series->write_row(row);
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
            const auto   n_steps = time_origin_step_ + static_cast<unsigned int>(
                                                       std::ceil((t_end - time_origin_) / dt - 1e-9));
            AssertThrow(first_step <= n_steps,
                        ExcInvalidEntry("Time stepping/End time", Utilities::to_string(t_end),
                                        "the checkpoint is at step " + std::to_string(first_step - 1) + " (t = " +
                                          describe_time(solver_->time()) + "), already at the end: raise End time "
                                          "to continue the run"));
            solver_->set_time_step(dt);
            if (first_step == 1)
              {
                if (circulation_)
                  circulation_->start(scene_parameters_.start_time);
                record_step(0, 0, 0.0);
                write_fields(0);
              }
            const bool   checkpoints_on = checkpoint_parameters_.interval_steps > 0 || checkpoint_parameters_.interval_minutes > 0;
            const double loop_start     = elapsed();
            for (unsigned int step = first_step; step <= n_steps; ++step)
              {
                current_step = step;
                last_good    = take_snapshot(step - 1);
                const double          step_start = elapsed();
                fluid::LinearSolveInfo info;
                {
                  TimerOutput::Scope t(timer_, "fluid solve");
                  impose_circulation_pressures(step_time(step), dt);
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
                  info = solver_->advance(step_time(step));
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
                // Counted from the time origin, so that after a restart with a new step the
                // fields fall every interval * dt from there, not off that grid.
                if (last || (scene_parameters_.field_output_interval > 0 &&
                             (step - time_origin_step_) % scene_parameters_.field_output_interval == 0))
                  write_fields(step);
                // From here on the mesh may change: a failure can no longer be undone in memory.
                last_good.valid        = false;
                const bool refine_fluid = refinement_parameters_.enabled && step % refinement_parameters_.interval == 0;
                const bool refine_band  = immersed_ && immersed_->parameters().band_level > 0 &&
                                         step % immersed_->parameters().band_interval == 0;
                // A run that ends with a checkpoint refines after its last step too, so that the
                // checkpoint is the state a longer run has after this step.
                if ((!last || checkpoints_on) && (refine_fluid || refine_band))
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
                // The last step's checkpoint lets a later run continue to a later End time.
                if (last ? checkpoints_on : checkpoints_.due(step, elapsed()))
                  {
                    const std::string folder = write_checkpoint(step, elapsed());
                    if (!last)
                      resume(folder);
                  }
                if (step % scene_parameters_.progress_interval == 0 || last)
                  {
                    const double per_step = (elapsed() - loop_start) / (step - first_step + 1);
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
        std::string text = message.str();
        text.erase(0, text.find_first_not_of(" \n"));
        while (!text.empty() && text.back() == '\n')
          text.pop_back();
        if (current_step > 0)
          {
            std::ostringstream where;
            where << "\nThe run stopped in step " << current_step << " (t = "
                  << describe_time(step_time(current_step)) << ").";
            // The last good state: the start of the failed step, unless the mesh had changed.
            if (last_good.valid && !checkpoints_.has(last_good.step))
              try
                {
                  restore_snapshot(last_good);
                  write_checkpoint(last_good.step, elapsed());
                }
              catch (ExceptionBase &)
                {
                  where << " Writing a checkpoint of the last good step failed too.";
                }
            if (!checkpoints_.latest().empty())
              where << " The last good state is the checkpoint " << checkpoints_.latest()
                    << "; after fixing the cause, continue with: valsalva --restart " << checkpoints_.latest() << " "
                    << scene_.filename();
            else
              where << " No checkpoint was written before.";
            text += where.str();
          }
        wall_time_ = elapsed();
        write_summary("failed", text);
        AssertThrow(false, ExcSceneError(text));
      }
    wall_time_ = elapsed();
    write_summary("completed", "");
    log_ << "Results in " << directory << "/ (fluid.pvd, timeseries.csv, summary.json"
         << (checkpoints_.latest().empty() ? "" : ", checkpoints/") << "); wall time " << io::format_duration(wall_time_)
         << std::endl;
    return directory + "/summary.json";
  }

  template class FluidSimulation<2>;
  template class FluidSimulation<3>;
} // namespace valsalva
