#pragma once
/**
 * The Lagrangian parts of a coupled (fluid + structure + coupling) scene and the explicit IBFE
 * time step that moves them with the fluid, as the fluid run calls it:
 *
 *   before_fluid_step:  U^n = interpolate(u^n) at chi^n;  chi^{n+1/2} = chi^n + dt/2 U^n;
 *                       F^{n+1/2} = forces at chi^{n+1/2};  spread F^{n+1/2} into the fluid;
 *   (the fluid steps u^n -> u^{n+1})
 *   after_fluid_step:   U^{n+1/2} = interpolate((u^n + u^{n+1}) / 2) at chi^{n+1/2};
 *                       chi^{n+1} = chi^n + dt U^{n+1/2}.
 *
 * This is the midpoint rule (forward Euler positions are known to be unstable for IB). With the
 * fluid's BDF2 it grows an undamped oscillation (a tethered wall) by (omega dt)^2 / 4 per step
 * (doc/coupling.md, "Position update"). Coupling/Position update = BDF2 instead moves the parts
 * as the fluid steps:
 *
 *   before_fluid_step:  F^{n+1,*} = forces at chi^{n+1,*} = chi^n + dt U^n;  spread it;
 *   after_fluid_step:   U^{n+1} = interpolate(u^{n+1}) at chi^{n+1,*};
 *                       chi^{n+1} = (4 chi^n - chi^{n-1} + 2 dt U^{n+1}) / 3
 *
 * (chi^{n+1} = chi^n + dt U^{n+1} at the first step), second order and damping such a mode. A
 * stability guard stops the run with a message when a part moves more than a set fraction of an
 * Eulerian spacing in one step or an element inverts. Each step yields diagnostics per part:
 * elastic energy, volume, enclosed volume, largest displacement and step, and the defects of
 * force spreading and of the adjointness of the two operators. The Eulerian mesh can be kept
 * at a given level in a band around every part (structure-aware refinement).
 */
#include <valsalva/coupling/immersed_coupling.h>
#include <valsalva/coupling/step_limit.h>
#include <valsalva/fluid/navier_stokes.h>
#include <valsalva/io/output_files.h>
#include <valsalva/io/state_archive.h>
#include <valsalva/scene/scene.h>
#include <valsalva/structure/elastic_forces.h>
#include <valsalva/structure/fibres.h>
#include <valsalva/structure/materials.h>
#include <valsalva/structure/part.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace valsalva
{
  /// The "Coupling" section: the guard, the mass of the force density, the refinement band and
  /// one "Part NAME" subsection per part.
  struct CouplingSceneParameters
  {
    double       max_step_fraction = 0.5; ///< Eulerian spacings per step
    bool         lumped_mass       = false;
    unsigned int band_level        = 0;   ///< 0: no band refinement
    double       band_width        = 2;   ///< Eulerian spacings beyond the kernel's reach
    unsigned int band_interval     = 10;  ///< steps between re-refinements of the band
    bool         partition_by_coupling = true; ///< weight the fluid partition by the coupling's work
    /// How the parts' positions step: the midpoint rule, or BDF2 as the fluid (see above).
    enum class PositionUpdate
    {
      midpoint,
      bdf2
    } position_update = PositionUpdate::midpoint;
    std::map<std::string, coupling::CouplingParameters>        parts;
    std::map<std::string, std::set<dealii::types::boundary_id>> enclosing_ids;

    static void declare_parameters(dealii::ParameterHandler &prm, const std::vector<std::string> &part_names);
    void        parse_parameters(dealii::ParameterHandler &prm, const std::vector<std::string> &part_names);
  };

  template <int dim>
  class ImmersedStructures
  {
  public:
    ImmersedStructures(Scene &scene, fluid::NavierStokes<dim> &fluid, dealii::TimerOutput &timer, std::ostream &log);
    ~ImmersedStructures();

    /// For the dry run; @p levels_to_come: refinement levels the run adds at its start (by
    /// regions or the band), which halve the spacing each and tighten the step limit.
    std::vector<std::string> report(const unsigned int levels_to_come = 0) const;
    /// Sets the initial displacements and places the points (again after each band level).
    void start();
    /// Logs each part's points, spacing and step limit: once, when the fluid mesh is final.
    void log_placement() const;
    void before_fluid_step(const double dt);
    /// @p old_solution: the fluid solution before the step (with ghosts).
    void after_fluid_step(const dealii::TrilinosWrappers::MPI::BlockVector &old_solution, const double dt,
                          const unsigned int step);

    /// Flags cells near the parts for refinement to the band level (and others above the base
    /// level for coarsening if @p coarsen_elsewhere); true if any cell is flagged.
    bool mark_band(dealii::parallel::distributed::Triangulation<dim> &triangulation, const bool coarsen_elsewhere) const;
    /// After the fluid mesh changed (refinement): the couplings recompute spacing and search.
    void fluid_mesh_changed();
    /// Places every part's points at its current displacement (searching as needed).
    void place_points();
    /// Per locally owned fluid cell, the Lagrangian points of all parts whose kernel may reach
    /// it (the coupling's work there), from the last search.
    std::map<dealii::CellId, unsigned int> cell_loads() const;
    const CouplingSceneParameters &parameters() const { return parameters_; }

    std::vector<std::string> column_names() const;
    std::vector<double>      column_values() const;
    void                     write_fields(const unsigned int step, const double time);
    std::vector<io::JsonObject> summary() const;

    /// Every part's displacement and velocity (cell by cell, so that any number of ranks can
    /// read them), the output records and the band's base level, for a checkpoint.
    void save(io::StateArchive &archive) const;
    /// Puts back what save() wrote, after the fluid mesh was loaded: the couplings search again.
    /// Without @p keep_history (a restart with a new time step) the parts' chi^{n-1} is dropped:
    /// BDF2 positions then take one first-order step, as the fluid takes one BDF1 step.
    void load(const io::StateArchive &archive, const bool keep_history);

    /// The parts' state at the start of a step, kept so that a failed step can be undone.
    struct Snapshot
    {
      std::vector<dealii::TrilinosWrappers::MPI::Vector> displacements, velocities;
      std::vector<dealii::TrilinosWrappers::MPI::Vector> previous_displacements; ///< BDF2's chi^{n-1}
      std::vector<bool>                                  have_previous;
    };
    Snapshot snapshot() const;
    void     restore(const Snapshot &snapshot);

  private:
    struct CoupledPart;
    bool bdf2_positions() const { return parameters_.position_update == CouplingSceneParameters::PositionUpdate::bdf2; }
    void measure(CoupledPart &p) const;
    /// The thin-wall step limit (coupling/step_limit.h) of a part thinner than its kernel at the
    /// displacement @p d (with ghosts), on the fluid mesh refined @p levels_to_come more times;
    /// none for thicker parts and steady scenes.
    std::optional<coupling::ThinWallStepLimit> step_limit_of(const CoupledPart &p, const dealii::TrilinosWrappers::MPI::Vector &d,
                                                             const unsigned int levels_to_come) const;
    /// The limit at rest as a log line, with a warning if the scene's dt is above it; empty if
    /// the law does not apply.
    std::string step_limit_report(const CoupledPart &p, const unsigned int levels_to_come = 0) const;
    /// Re-estimates the limit at the part's current deformation (its step_limit column) and
    /// warns once per part when @p dt goes above its safe fraction (stretched fibres stiffen).
    void update_step_limit(CoupledPart &p, const double dt, const unsigned int step) const;
    /// Steps between re-estimates of the step limit (a tangent evaluation at every quadrature
    /// point; every step would add about half a force evaluation to each step).
    static constexpr unsigned int step_limit_interval = 10;
    /// The part whose elastic energy (where the forces act) grew most in this step, if by more
    /// than energy_jump times: when the stability guard stops a run, the cause. In the n = 12
    /// beat at dt 4e-4 s a leaflet's energy grew 2.6-fold in the step the fluid blew up, the
    /// wall's by 1 % (doc/results.md, "A larger step through the closure"); a step otherwise
    /// changes it by a few per cent.
    const CoupledPart *energy_jump_part() const;
    static constexpr double energy_jump = 1.5;

    Scene                                    &scene_;
    fluid::NavierStokes<dim>                 &fluid_;
    dealii::TimerOutput                      &timer_;
    dealii::ConditionalOStream                log_;
    CouplingSceneParameters                   parameters_;
    std::vector<std::unique_ptr<CoupledPart>> parts_;
    /// Per velocity component, the FE vector of the constant unit velocity (total spread force).
    std::vector<dealii::TrilinosWrappers::MPI::Vector> unit_velocities_;
    unsigned int base_level_ = dealii::numbers::invalid_unsigned_int; ///< the scene's coarsest fluid level
  };
} // namespace valsalva
