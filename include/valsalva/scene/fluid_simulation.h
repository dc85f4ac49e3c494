#pragma once
/**
 * The run of a fluid scene: builds the mesh, the boundary conditions and the Navier-Stokes
 * solver from the scene, then steps in time (or solves the steady problem), writing
 * timeseries.csv every step, fluid fields every N steps, progress lines with ETA, and
 * summary.json at the end (also when the run fails, with the error).
 */
#include <valsalva/circulation/circulation.h>
#include <valsalva/fluid/adaptive_refinement.h>
#include <valsalva/base/mesh.h>
#include <valsalva/fluid/navier_stokes.h>
#include <valsalva/io/checkpoints.h>
#include <valsalva/io/output_files.h>
#include <valsalva/io/state_archive.h>
#include <valsalva/scene/coupling_load_balance.h>
#include <valsalva/scene/fluid_diagnostics.h>
#include <valsalva/scene/immersed_structures.h>
#include <valsalva/scene/scene.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>

#include <memory>

namespace valsalva
{
  /// What a dry run reports: the effects and the size of what would be built.
  struct BuildReport
  {
    std::vector<std::string>           effects;
    dealii::types::global_cell_index   n_cells = 0;
    dealii::types::global_dof_index    n_velocity_dofs = 0, n_pressure_dofs = 0;
    unsigned int                       n_ranks = 1;
    std::vector<std::string>           coupled_parts; ///< one line per immersed part
  };

  template <int dim>
  class FluidSimulation
  {
  public:
    /// Reads every fluid entry of @p scene, builds the mesh and the solver (no time stepping).
    FluidSimulation(Scene &scene, MPI_Comm comm, std::ostream &log);

    BuildReport report() const;
    /// Runs the scene to its end time (or the steady solution); returns the summary path.
    /// With @p restart (a checkpoint or output folder; else Checkpoints/Restart from), the run
    /// continues from that checkpoint.
    std::string run(const std::string &restart = "");

  private:
    /// What a failed step needs to be undone: the state at the start of the step.
    struct StepSnapshot
    {
      bool                                              valid = false;
      unsigned int                                      step  = 0; ///< the last completed step
      typename fluid::NavierStokes<dim>::History        fluid;
      typename ImmersedStructures<dim>::Snapshot        parts;
      io::StateArchive                                  circulation;
      unsigned int                                      steps_taken = 0, linear_iterations = 0;
      std::size_t                                       n_coefficients = 0;
    };
    double       step_time(const unsigned int step) const;
    StepSnapshot take_snapshot(const unsigned int step) const;
    void         restore_snapshot(const StepSnapshot &snapshot);
    /// Writes the checkpoint of @p step (atomically) and returns its folder.
    std::string  write_checkpoint(const unsigned int step, const double wall_seconds);
    /// Replaces the whole state by the checkpoint in @p folder; returns its step. A run also
    /// does this right after writing a checkpoint, so that a continued run and a restarted
    /// one compute with the same mesh ordering and search state: bit for bit the same.
    unsigned int resume(const std::string &folder);
    /// Throws if the checkpoint was written for a scene this one cannot continue.
    void         check_compatible(const io::StateArchive &archive, const std::string &folder) const;

    /// Fluid/Excluded region: the solver holds the fluid beyond the named part's surface at rest.
    void        exclude_region();
    /// How many DoFs the region holds, and how far inside its surface.
    void        log_excluded_region() const;
    void        refine_initial_regions();
    /// Refines the fluid mesh in the band around the parts (coupling), level by level.
    void        refine_initial_band();
    /// Repartitions the fluid mesh by the coupling's work, once the parts' points are placed.
    void        balance_coupling_load();
    /// The circulation models, if the scene has the effect (checked against the fluid's ids).
    void        build_circulation();
    /// Sets the pressure laws of the circulation boundaries for the step to @p t_new.
    void        impose_circulation_pressures(const double t_new, const double dt);
    std::map<dealii::types::boundary_id, double> circulation_fluxes() const;
    void        write_fields(const unsigned int step);
    void        write_summary(const std::string &status, const std::string &error) const;

    Scene                                       &scene_;
    const SceneParameters                       &scene_parameters_;
    MPI_Comm                                     comm_;
    dealii::ConditionalOStream                   log_;
    fluid::FluidParameters                       fluid_parameters_;
    MeshParameters                        mesh_parameters_;
    fluid::BoundaryConditions<dim>               boundary_conditions_;
    fluid::RefinementParameters<dim>             refinement_parameters_;
    DiagnosticsParameters<dim>                   diagnostics_parameters_;
    dealii::parallel::distributed::Triangulation<dim> triangulation_;
    std::unique_ptr<fluid::NavierStokes<dim>>    solver_;
    std::shared_ptr<fluid::SurfaceExterior<dim>> excluded_surface_; ///< Fluid/Excluded region's, if any
    std::unique_ptr<FluidMeasurements<dim>>      measurements_;
    std::unique_ptr<circulation::Circulation>    circulation_; ///< only with the circulation effect
    std::unique_ptr<ImmersedStructures<dim>>     immersed_;    ///< only with the coupling effect
    std::unique_ptr<CouplingLoadBalance<dim>>    load_balance_; ///< coupling on more than one rank
    mutable dealii::TimerOutput                  timer_;

    // Results gathered for the summary.
    unsigned int        steps_taken_ = 0;
    bool                cfl_warning_given_ = false;
    unsigned int        total_linear_iterations_ = 0;
    double              wall_time_ = 0;
    std::vector<double> times_, drag_, lift_;
    std::vector<double> last_coefficients_;
    io::PvdRecord       fluid_record_; ///< fluid.pvd
    io::CheckpointParameters checkpoint_parameters_;
    io::CheckpointStore      checkpoints_;
    std::string              restarted_from_; ///< the checkpoint folder a restarted run began with
    /// Step times are time_origin_ + (step - time_origin_step_) dt: from the start time, or from
    /// a checkpoint where the time step was changed.
    unsigned int time_origin_step_ = 0;
    double       time_origin_      = 0;
  };
} // namespace valsalva
