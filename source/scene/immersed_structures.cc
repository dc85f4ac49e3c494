#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/coupling/nearby_points.h>
#include <valsalva/coupling/step_limit.h>
#include <valsalva/fluid/boundary_conditions.h>
#include <valsalva/scene/immersed_structures.h>
#include <valsalva/scene/part_output.h>
#include <valsalva/structure/part_geometry.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values_extractors.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace valsalva
{
  using namespace dealii;
  using Vector      = TrilinosWrappers::MPI::Vector;
  using BlockVector = TrilinosWrappers::MPI::BlockVector;

  void CouplingSceneParameters::declare_parameters(ParameterHandler &prm, const std::vector<std::string> &part_names)
  {
    prm.enter_subsection("Coupling");
    prm.declare_entry("Max displacement per step", "0.5", Patterns::Double(0),
                      "Stability guard: the run stops with an error when a part moves more than this many "
                      "Eulerian node spacings in one time step (the explicit coupling is then unstable or "
                      "inaccurate; reduce the time step).");
    prm.declare_entry("Force density mass", "consistent", Patterns::Selection("lumped|consistent"),
                      "Mass matrix that turns nodal forces into the force density that is spread (and the "
                      "interpolated velocity into the part's velocity field): consistent (a CG solve), or "
                      "lumped (HRZ; cheaper, but it redistributes force between the nodes of an element: "
                      "first-order force errors, -8.7 % in the pressurized-ring benchmark, doc/coupling.md).");
    prm.declare_entry("Band refinement level", "0", Patterns::Integer(0),
                      "Structure-aware refinement: fluid cells within the kernel's reach plus Band width of a "
                      "part are refined to this level and re-refined as the parts move; cells elsewhere are "
                      "coarsened back, never below the scene's mesh. Levels count from the coarse mesh, as "
                      "deal.II does: a hyper_cube with Global refinements = 3 starts at level 3. 0: off.");
    prm.declare_entry("Band width", "2", Patterns::Double(0),
                      "Extra width of the refined band beyond the kernel's reach, in Eulerian node spacings "
                      "at the band level.");
    prm.declare_entry("Band interval", "10", Patterns::Integer(1), "Time steps between re-refinements of the band.");
    prm.declare_entry("Partition by coupling work", "true", Patterns::Bool(),
                      "On more than one rank: weight the fluid mesh's partition by the coupling's work (the "
                      "Lagrangian points each cell's kernel meets) as well as by cell count. false: by cell "
                      "count only, as deal.II does, which can put all of the coupling on one rank.");
    prm.declare_entry("Position update", "midpoint", Patterns::Selection("midpoint|BDF2"),
                      "How the parts move with the fluid in a time step: midpoint (forces at chi^n + dt/2 U^n, "
                      "positions by the mean of the old and new fluid velocity, as IBAMR's IBFE), or BDF2 "
                      "(forces at chi^n + dt U^n, positions by the fluid's own BDF2 from the new velocity). "
                      "With the fluid's BDF2 the midpoint rule grows an undamped oscillation by (omega dt)^2 / 4 "
                      "per step (a tethered wall rings at its tether's frequency sqrt(kappa / rho)); BDF2 damps "
                      "it, and a thin wall's explicit step limit is 3.6 times the midpoint rule's in the 3D demo "
                      "(5.6 on thin 2D rings; doc/performance.md). Both are second order (doc/coupling.md).");
    for (const auto &name : part_names)
      {
        prm.enter_subsection("Part " + name);
        coupling::CouplingParameters::declare_parameters(prm);
        prm.declare_entry("Enclosing boundary ids", "", Patterns::Anything(),
                          "Boundary ids of the part that together close a curve (2d) or surface (3d): the "
                          "enclosed area or volume is reported each step (the fluid trapped inside must keep it).");
        prm.leave_subsection();
      }
    prm.leave_subsection();
  }

  void CouplingSceneParameters::parse_parameters(ParameterHandler &prm, const std::vector<std::string> &part_names)
  {
    prm.enter_subsection("Coupling");
    max_step_fraction = prm.get_double("Max displacement per step");
    check_positive("Coupling/Max displacement per step", max_step_fraction);
    lumped_mass   = prm.get("Force density mass") == "lumped";
    band_level    = prm.get_integer("Band refinement level");
    band_width    = prm.get_double("Band width");
    band_interval = prm.get_integer("Band interval");
    partition_by_coupling = prm.get_bool("Partition by coupling work");
    position_update = prm.get("Position update") == "BDF2" ? PositionUpdate::bdf2 : PositionUpdate::midpoint;
    for (const auto &name : part_names)
      {
        const std::string path = "Coupling/Part " + name;
        prm.enter_subsection("Part " + name);
        parts[name].parse_parameters(prm, path);
        const std::string ids = prm.get("Enclosing boundary ids");
        if (!ids.empty())
          {
            const auto list     = parse_boundary_ids(path + "/Enclosing boundary ids", ids);
            enclosing_ids[name] = std::set<types::boundary_id>(list.begin(), list.end());
          }
        prm.leave_subsection();
      }
    prm.leave_subsection();
  }

  template <int dim>
  struct ImmersedStructures<dim>::CoupledPart
  {
    const structure::PartParameters                       *parameters = nullptr;
    std::unique_ptr<structure::Part<dim>>                  part;
    std::unique_ptr<structure::FibreField<dim>>            fibres;
    structure::MaterialMap                                 materials;
    std::unique_ptr<structure::ElasticForces<dim>>         forces;
    /// Turns nodal vectors into fields at the coupling's points; none for nodal points, whose
    /// point values are the nodal vectors themselves.
    std::unique_ptr<structure::ForceDensityProjection<dim>> projection;
    std::unique_ptr<coupling::ImmersedCoupling<dim>>       coupling;
    std::unique_ptr<io::PvdRecord>                         record;
    Vector d_start, U_start;   ///< owned: d^n and U^n
    Vector d_previous;         ///< owned: d^{n-1}, for BDF2 positions (valid if have_previous)
    bool   have_previous = false;
    Vector d_force, F_force;   ///< with ghosts: where the forces act (chi^{n+1/2}, or chi^{n+1,*} for BDF2), and the forces
    Vector spread;             ///< this part's spread force (fluid velocity layout)

    // Diagnostics of the last step.
    double energy = 0, volume = 0, enclosed = 0, max_displacement = 0, max_velocity = 0, step_fraction = 0, force_defect = 0,
           adjoint_defect = 0;
    double smallest_J      = 1; ///< det F at the quadrature points where the forces acted
    double previous_energy = 0; ///< the elastic energy where the forces acted in the step before
    structure::BoundaryShape<dim> shape; ///< of the enclosing boundary
    unsigned int max_rule = 0;
    double thickness = 0;          ///< reference thickness 2 V / S, for the step limit
    double step_limit = 0;         ///< at the last estimate (0: the thin-wall law does not apply)
    bool   step_limit_warned = false;

    /// The nodal forces @p f at (@p d, @p U), both with ghosts, and the energy and smallest
    /// det F there (the diagnostics of where the forces act).
    void evaluate_forces(const Vector &d, const Vector &U, Vector &f)
    {
      energy     = forces->nodal_forces(d, U, f);
      smallest_J = forces->smallest_jacobian();
    }

    void project(const Vector &nodal, Vector &field) const
    {
      if (projection)
        projection->project(nodal, field);
      else
        field = nodal;
    }

    Vector ghosted(const Vector &owned) const
    {
      Vector v(part->locally_owned_dofs(), part->locally_relevant_dofs(), part->comm());
      v = owned;
      return v;
    }
  };

  template <int dim>
  ImmersedStructures<dim>::~ImmersedStructures() = default;

  template <int dim>
  ImmersedStructures<dim>::ImmersedStructures(Scene &scene, fluid::NavierStokes<dim> &fluid, TimerOutput &timer,
                                              std::ostream &log)
    : scene_(scene)
    , fluid_(fluid)
    , timer_(timer)
    , log_(log, Utilities::MPI::this_mpi_process(fluid.communicator()) == 0)
  {
    const auto              &structure = scene.structure();
    std::vector<std::string> names;
    for (const auto &p : structure.parts)
      names.push_back(p.name);
    parameters_.parse_parameters(scene.prm(), names);
    AssertThrow(structure.n_runs() == 1,
                ExcSceneError("Structure: a coupled scene runs one parameter set; the Driessen materials list " +
                              std::to_string(structure.n_runs()) +
                              " (sweeps over sets are for structure-only scenes). Keep one set in Parameter sets."));
    MPI_Comm comm = fluid.communicator();
    for (const auto &p : structure.parts)
      {
        const std::string path = "Structure/Part " + p.name + "/Boundary conditions";
        for (const auto &[id, condition] : p.conditions.conditions)
          AssertThrow(condition.type == "free" || condition.type == "pressure",
                      ExcInvalidEntry(path + "/Boundary " + std::to_string(id) + "/Type", condition.type,
                                      "in a coupled scene a part moves with the fluid and cannot be held by "
                                      "constraints: use free or pressure, and anchor it with Tether stiffness"));
        auto c        = std::make_unique<CoupledPart>();
        c->parameters = &p;
        c->part       = std::make_unique<structure::Part<dim>>(p.name, p.discretisation, comm);
        p.conditions.check_against_mesh(collect_boundary_ids(c->part->triangulation()), path);
        if (parameters_.enclosing_ids.count(p.name))
          {
            const auto mesh_ids = collect_boundary_ids(c->part->triangulation());
            for (const auto id : parameters_.enclosing_ids.at(p.name))
              AssertThrow(mesh_ids.count(id),
                          ExcInvalidEntry("Coupling/Part " + p.name + "/Enclosing boundary ids", std::to_string(id),
                                          "the part's mesh has boundary ids " + format_boundary_ids(mesh_ids)));
          }
        c->fibres     = std::make_unique<structure::FibreField<dim>>(*c->part, p.fibres);
        c->materials  = p.build_materials(0);
        c->forces     = std::make_unique<structure::ElasticForces<dim>>(*c->part, c->materials, *c->fibres, p.conditions);
        c->thickness  = structure::reference_thickness(*c->part);
        if (!parameters_.parts.at(p.name).nodal)
          c->projection = std::make_unique<structure::ForceDensityProjection<dim>>(*c->part, parameters_.lumped_mass);
        c->coupling   = std::make_unique<coupling::ImmersedCoupling<dim>>(parameters_.parts.at(p.name), *c->part,
                                                                         fluid.dof_handler(), fluid.mapping(),
                                                                         fluid.hanging_node_constraints());
        c->record = std::make_unique<io::PvdRecord>(scene.parameters().output_directory + "/" + p.name + ".pvd", comm);
        parts_.push_back(std::move(c));
      }
    fluid_mesh_changed();
  }

  template <int dim>
  std::vector<std::string> ImmersedStructures<dim>::report(const unsigned int levels_to_come) const
  {
    std::vector<std::string> lines;
    for (const auto &p : parts_)
      lines.push_back("coupled part " + p->part->name() + ": " + p->parameters->discretisation.element + ", " +
                      std::to_string(p->part->triangulation().n_active_cells()) + " cells, " +
                      std::to_string(p->part->n_dofs()) + " DoFs, kernel " +
                      coupling::kernel_name(p->coupling->parameters().kernel) +
                      (p->coupling->parameters().nodal ? ", points at the nodes" :
                                                         ", point density " +
                                                           Utilities::to_string(p->coupling->parameters().point_density)));
    for (const auto &p : parts_)
      if (const std::string limit = step_limit_report(*p, levels_to_come); !limit.empty())
        lines.push_back(limit);
    return lines;
  }

  template <int dim>
  std::optional<coupling::ThinWallStepLimit>
  ImmersedStructures<dim>::step_limit_of(const CoupledPart &p, const Vector &d, const unsigned int levels_to_come) const
  {
    if (scene_.parameters().steady)
      return {};
    coupling::ThinWallStepLimit limit;
    limit.density   = fluid_.parameters().density;
    limit.viscosity = fluid_.parameters().viscosity;
    limit.spacing   = p.coupling->spacing() / std::pow(2.0, levels_to_come);
    limit.thickness = p.thickness;
    limit.bdf2_positions = bdf2_positions();
    limit.modulus   = p.forces->largest_stretch_modulus(d, limit.spacing);
    limit.fibre_reinforced = !std::all_of(p.parameters->materials.begin(), p.parameters->materials.end(),
                                          [](const auto &m) { return m.second.law == "neo-Hookean"; });
    if (limit.modulus <= 0 || !limit.thin(coupling::half_support(p.coupling->parameters().kernel)))
      return {};
    return limit;
  }

  template <int dim>
  std::string ImmersedStructures<dim>::step_limit_report(const CoupledPart &p, const unsigned int levels_to_come) const
  {
    auto limit = step_limit_of(p, p.ghosted(p.part->make_vector()), levels_to_come);
    if (!limit)
      return "";
    if (limit->fibre_reinforced)
      limit->modulus_origin = "its stiffest stretch modulus at rest; stretched fibres are stiffer and the run "
                              "re-estimates it every " + std::to_string(step_limit_interval) + " steps, column " +
                              p.part->name() + "_step_limit";
    return limit->describe(p.part->name(), scene_.parameters().time_step);
  }

  template <int dim>
  void ImmersedStructures<dim>::update_step_limit(CoupledPart &p, const double dt, const unsigned int step) const
  {
    const auto limit = step_limit_of(p, p.part->displacement(), 0);
    p.step_limit     = limit ? limit->estimate() : 0;
    if (!limit || p.step_limit_warned || step == 0) // at the start, step_limit_report has said it
      return;
    auto now           = *limit;
    std::ostringstream where;
    where << "where it is stiffest at step " << step << ", t = " << std::setprecision(6) << fluid_.time() << " s";
    now.modulus_origin = where.str();
    if (const std::string warning = now.warning(p.part->name(), dt); !warning.empty())
      {
        log_ << warning << std::endl;
        p.step_limit_warned = true;
      }
  }

  template <int dim>
  void ImmersedStructures<dim>::fluid_mesh_changed()
  {
    for (auto &p : parts_)
      {
        p->coupling->reinit();
        p->spread.reinit(fluid_.owned_partitioning()[0], fluid_.communicator());
      }
    unit_velocities_.clear();
    for (unsigned int c = 0; c < dim; ++c)
      {
        ComponentMask mask(dim + 1, false);
        mask.set(c, true);
        const IndexSet dofs = DoFTools::extract_dofs(fluid_.dof_handler(), mask);
        Vector         e(fluid_.owned_partitioning()[0], fluid_.communicator());
        for (const auto i : dofs)
          if (e.in_local_range(i))
            e(i) = 1;
        e.compress(VectorOperation::insert);
        unit_velocities_.push_back(e);
      }
  }

  template <int dim>
  void ImmersedStructures<dim>::place_points()
  {
    for (auto &p : parts_)
      p->coupling->move_points(p->part->displacement());
  }

  template <int dim>
  std::map<CellId, unsigned int> ImmersedStructures<dim>::cell_loads() const
  {
    std::map<CellId, unsigned int> loads;
    for (const auto &p : parts_)
      p->coupling->add_cell_loads(loads);
    return loads;
  }

  template <int dim>
  void ImmersedStructures<dim>::start()
  {
    if (base_level_ == numbers::invalid_unsigned_int)
      {
        // Band coarsening never goes below the scene's own mesh.
        unsigned int lowest = numbers::invalid_unsigned_int;
        for (const auto &cell : fluid_.dof_handler().active_cell_iterators())
          if (cell->is_locally_owned())
            lowest = std::min<unsigned int>(lowest, cell->level());
        base_level_ = Utilities::MPI::min(lowest, fluid_.communicator());
      }
    for (auto &p : parts_)
      {
        auto d = p->part->make_vector();
        if (!p->parameters->initial_displacement.empty())
          {
            const auto initial = fluid::make_expression<dim>("Structure/Part " + p->part->name() + "/Initial displacement",
                                                             p->parameters->initial_displacement, dim);
            VectorTools::interpolate(p->part->mapping(), p->part->dof_handler(), *initial, d);
          }
        p->part->set_displacement(d);
        p->part->set_velocity(p->part->make_vector());
        p->coupling->move_points(p->part->displacement());
        measure(*p);
        Vector f = p->part->make_vector();
        p->evaluate_forces(p->part->displacement(), p->part->velocity(), f);
        update_step_limit(*p, scene_.parameters().time_step, 0);
      }
  }

  template <int dim>
  void ImmersedStructures<dim>::log_placement() const
  {
    for (const auto &p : parts_)
      {
        log_ << "Coupled part " << p->part->name() << ": " << p->coupling->n_global_points()
             << " Lagrangian points, Eulerian spacing " << p->coupling->spacing() << " cm, kernel "
             << coupling::kernel_name(p->coupling->parameters().kernel);
        if (p->coupling->points().nodal())
          log_ << ", at the nodes (largest node gap " << std::setprecision(2)
               << p->coupling->points().largest_node_gap() << std::setprecision(6)
               << " Eulerian spacings; above about 0.5 the fluid leaks between them)";
        log_ << std::endl;
        if (const std::string limit = step_limit_report(*p); !limit.empty())
          log_ << limit << std::endl;
      }
  }

  template <int dim>
  void ImmersedStructures<dim>::before_fluid_step(const double dt)
  {
    auto &external = fluid_.external_force();
    external       = 0;
    for (auto &p : parts_)
      {
        auto &part = *p->part;
        {
          TimerOutput::Scope t(timer_, "coupling: points and search");
          p->coupling->move_points(part.displacement());
        }
        p->U_start = part.make_vector();
        {
          TimerOutput::Scope t(timer_, "coupling: interpolation");
          Vector b = part.make_vector();
          p->coupling->interpolate(fluid_.solution(), b);
          p->project(b, p->U_start);
        }
        p->d_start = part.make_vector();
        p->d_start = part.displacement();
        Vector d_force = p->d_start;
        d_force.add(bdf2_positions() ? dt : 0.5 * dt, p->U_start);
        p->d_force = p->ghosted(d_force);
        {
          TimerOutput::Scope t(timer_, "coupling: forces");
          Vector f = part.make_vector(), F = part.make_vector();
          try
            {
              p->previous_energy = p->energy;
              p->evaluate_forces(p->d_force, p->ghosted(p->U_start), f);
            }
          catch (ExceptionBase &e)
            {
              std::ostringstream message;
              e.print_info(message);
              AssertThrow(false, ExcSceneError("Stability guard at t = " + Utilities::to_string(fluid_.time()) +
                                               " s: " + message.str()));
            }
          p->project(f, F);
          p->F_force = p->ghosted(F);
        }
        {
          TimerOutput::Scope t(timer_, "coupling: points and search");
          p->coupling->move_points(p->d_force);
        }
        {
          TimerOutput::Scope t(timer_, "coupling: spreading");
          p->spread = 0;
          p->coupling->spread(p->F_force, p->spread);
          external += p->spread;
        }
      }
    external.compress(VectorOperation::add);
  }

  template <int dim>
  void ImmersedStructures<dim>::after_fluid_step(const BlockVector &old_solution, const double dt,
                                                 const unsigned int step)
  {
    // The fluid velocity the parts move with: (u^n + u^{n+1}) / 2, or u^{n+1} for BDF2 positions.
    BlockVector moving_velocity_owned(fluid_.owned_partitioning(), fluid_.communicator());
    BlockVector new_owned(fluid_.owned_partitioning(), fluid_.communicator());
    new_owned = fluid_.solution();
    moving_velocity_owned = new_owned;
    if (!bdf2_positions())
      {
        moving_velocity_owned = old_solution;
        moving_velocity_owned.sadd(0.5, 0.5, new_owned);
      }
    BlockVector moving_velocity(fluid_.owned_partitioning(), fluid_.relevant_partitioning(), fluid_.communicator());
    moving_velocity = moving_velocity_owned;

    for (auto &p : parts_)
      {
        auto  &part = *p->part;
        // U^{n+1/2} (midpoint) or U^{n+1} (BDF2): the velocity the part moves with in this step.
        Vector b = part.make_vector(), U_moving = part.make_vector();
        {
          TimerOutput::Scope t(timer_, "coupling: interpolation");
          p->coupling->interpolate(moving_velocity, b);
          p->project(b, U_moving);
        }
        // Diagnostics of the operators at this step: the spread force integrates to the total
        // Lagrangian force, and <spread(F), u> = <F, interpolate(u)>.
        {
          Vector F_owned = part.make_vector();
          F_owned        = p->F_force;
          // Scale: int |F| dX, since the total force of a free part is close to zero.
          double scale = 0, defect = 0;
          const auto F_points = p->coupling->points().evaluate(p->F_force);
          for (unsigned int l = 0; l < F_points.size(); ++l)
            scale += p->coupling->points().weights()[l] * F_points[l].norm();
          scale = Utilities::MPI::sum(scale, fluid_.communicator());
          for (unsigned int c = 0; c < dim; ++c)
            {
              Vector e_part = part.make_vector();
              // The Lagrangian total force component: sum_l w_l F(X_l) . e_c = F . b(e_c).
              std::vector<Tensor<1, dim>> unit(F_points.size());
              for (auto &u : unit)
                u[c] = 1;
              p->coupling->points().assemble(unit, e_part);
              defect += std::abs(p->spread * unit_velocities_[c] - F_owned * e_part);
            }
          p->force_defect = scale > 0 ? defect / scale : 0;
          Vector u_moving(fluid_.owned_partitioning()[0], fluid_.communicator());
          u_moving              = moving_velocity_owned.block(0);
          const double eulerian = p->spread * u_moving, lagrangian = F_owned * b;
          const double norm     = std::max(std::abs(eulerian), std::abs(lagrangian));
          p->adjoint_defect     = norm > 0 ? std::abs(eulerian - lagrangian) / norm : 0;
        }

        const double motion   = dt * structure::max_nodal_norm(part, p->ghosted(U_moving));
        p->step_fraction      = motion / p->coupling->spacing();
        if (!std::isfinite(p->step_fraction) || p->step_fraction > parameters_.max_step_fraction)
          {
            std::ostringstream message;
            message << "Stability guard: part " << part.name() << " moved " << std::setprecision(3)
                    << p->step_fraction << " Eulerian spacings (" << motion << " cm) in step " << step << " (t = "
                    << fluid_.time() << " s), more than Coupling/Max displacement per step = "
                    << parameters_.max_step_fraction << ". ";
            if (const CoupledPart *source = energy_jump_part())
              // That part's forces, not this step's size, moved the fluid: a smaller dt from here does not help.
              message << "Part " << source->part->name() << "'s elastic energy jumped " << source->energy / source->previous_energy
                      << "-fold in this step (" << source->previous_energy << " to " << source->energy
                      << " erg; its smallest det F at its quadrature points " << source->smallest_J << ", column "
                      << source->part->name() << "_smallest_J): its forces, and with them the fluid, jumped. The path "
                      << "into this state was lost before this step: resume from an earlier checkpoint with a smaller "
                      << "Time stepping/Time step, or refine that part's mesh.";
            else
              message << "The explicit coupling is unstable or inaccurate at Time stepping/Time step = " << dt
                      << " s; reduce it (to about "
                      << (std::isfinite(p->step_fraction) ? dt * parameters_.max_step_fraction / p->step_fraction / 2 : dt / 10)
                      << " s) or soften the part (tether, material).";
            AssertThrow(false, ExcSceneError(message.str()));
          }
        Vector d_new = p->d_start;
        if (bdf2_positions() && p->have_previous)
          {
            // (3/2 chi^{n+1} - 2 chi^n + 1/2 chi^{n-1}) / dt = U^{n+1}. The fluid has its u^{n-1} whenever
            // the part has chi^{n-1}: both start at the run's first step. A restart from a midpoint
            // checkpoint, which has no chi^{n-1}, or with a new time step (load() drops chi^{n-1};
            // the fluid's step is BDF1 then too) takes one first-order step.
            d_new.sadd(4.0 / 3.0, -1.0 / 3.0, p->d_previous);
            d_new.add(2.0 / 3.0 * dt, U_moving);
          }
        else
          d_new.add(dt, U_moving);
        if (bdf2_positions())
          {
            if (!p->have_previous)
              p->d_previous = part.make_vector();
            p->d_previous    = p->d_start;
            p->have_previous = true;
          }
        part.set_displacement(d_new);
        part.set_velocity(U_moving);
        p->max_rule = p->coupling->points().rule_range().second;
        measure(*p);
        if (step % step_limit_interval == 0)
          update_step_limit(*p, dt, step);
      }
  }

  template <int dim>
  const typename ImmersedStructures<dim>::CoupledPart *ImmersedStructures<dim>::energy_jump_part() const
  {
    const CoupledPart *most = nullptr;
    for (const auto &p : parts_)
      if (p->previous_energy > 0 && p->energy > energy_jump * p->previous_energy &&
          (!most || p->energy / p->previous_energy > most->energy / most->previous_energy))
        most = p.get();
    return most;
  }

  template <int dim>
  void ImmersedStructures<dim>::measure(CoupledPart &p) const
  {
    p.volume = structure::current_volume(*p.part, p.part->displacement());
    if (parameters_.enclosing_ids.count(p.part->name()))
      {
        const auto &ids = parameters_.enclosing_ids.at(p.part->name());
        p.enclosed      = structure::enclosed_volume(*p.part, p.part->displacement(), ids);
        p.shape         = structure::boundary_shape(*p.part, p.part->displacement(), ids);
      }
    p.max_displacement = structure::max_nodal_norm(*p.part, p.part->displacement());
    p.max_velocity     = structure::max_nodal_norm(*p.part, p.part->velocity());
  }

  template <int dim>
  bool ImmersedStructures<dim>::mark_band(parallel::distributed::Triangulation<dim> &triangulation,
                                          const bool coarsen_elsewhere) const
  {
    if (parameters_.band_level == 0)
      return false;
    double reach_in_spacings = parameters_.band_width;
    for (const auto &p : parts_)
      reach_in_spacings =
        std::max(reach_in_spacings, coupling::half_support(p->coupling->parameters().kernel) + parameters_.band_width);
    // Each cell's box grown by the band's reach at the spacing it would have at the band level.
    const unsigned int                               degree = fluid_.fe().base_element(0).degree;
    std::vector<std::pair<CellId, BoundingBox<dim>>> cell_boxes;
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const double target_spacing =
            cell->minimum_vertex_distance() / degree / std::pow(2.0, double(parameters_.band_level) - cell->level());
          auto box = fluid_.mapping().get_bounding_box(cell);
          box.extend(reach_in_spacings * target_spacing);
          cell_boxes.emplace_back(cell->id(), box);
        }
    // Only the points near this rank's cells, of all parts in one exchange (numbered as one list).
    std::vector<Point<dim>> owned;
    for (const auto &p : parts_)
      owned.insert(owned.end(), p->coupling->points().positions().begin(), p->coupling->points().positions().end());
    const auto by_cell = coupling::points_in_cell_boxes(cell_boxes, owned,
                                                        coupling::first_and_total(owned.size(), fluid_.communicator()).first,
                                                        fluid_.communicator());
    bool         any = false;
    unsigned int k   = 0;
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const unsigned int level = cell->level();
          if (!by_cell.in_cell[k++].empty())
            {
              cell->clear_coarsen_flag();
              if (level < parameters_.band_level)
                {
                  cell->set_refine_flag();
                  any = true;
                }
            }
          else if (coarsen_elsewhere && level > base_level_ && !cell->refine_flag_set())
            {
              cell->set_coarsen_flag();
              any = true;
            }
        }
    return Utilities::MPI::logical_or(any, triangulation.get_communicator());
  }

  template <int dim>
  std::vector<std::string> ImmersedStructures<dim>::column_names() const
  {
    std::vector<std::string> names;
    for (const auto &p : parts_)
      {
        const std::string n = p->part->name() + "_";
        for (const char *c : {"elastic_energy", "volume", "enclosed_volume", "enclosing_min_radius",
                              "enclosing_max_radius", "max_displacement", "max_velocity", "step_fraction", "spread_force_defect",
                              "adjoint_defect", "max_points_per_direction", "step_limit", "smallest_J"})
          names.push_back(n + c);
      }
    return names;
  }

  template <int dim>
  std::vector<double> ImmersedStructures<dim>::column_values() const
  {
    std::vector<double> values;
    for (const auto &p : parts_)
      for (const double v : {p->energy, p->volume, p->enclosed, p->shape.min_radius, p->shape.max_radius,
                             p->max_displacement, p->max_velocity, p->step_fraction, p->force_defect, p->adjoint_defect,
                             double(p->max_rule), p->step_limit, p->smallest_J})
        values.push_back(v);
    return values;
  }

  template <int dim>
  void ImmersedStructures<dim>::write_fields(const unsigned int step, const double time)
  {
    TimerOutput::Scope t(timer_, "output");
    for (auto &p : parts_)
      write_part_fields(*p->part, *p->fibres, p->forces->cell_quantities(p->part->displacement()),
                        scene_.parameters().output_directory, step, time, true, *p->record);
  }

  template <int dim>
  std::vector<io::JsonObject> ImmersedStructures<dim>::summary() const
  {
    std::vector<io::JsonObject> result;
    for (const auto &p : parts_)
      {
        io::JsonObject o;
        o.set("name", p->part->name());
        o.set("element", p->parameters->discretisation.element);
        o.set("cells", static_cast<long long>(p->part->triangulation().n_active_cells()));
        o.set("dofs", static_cast<long long>(p->part->n_dofs()));
        o.set("kernel", coupling::kernel_name(p->coupling->parameters().kernel));
        o.set("point_density", p->coupling->parameters().point_density);
        o.set("lagrangian_points", static_cast<long long>(p->coupling->n_global_points()));
        o.set("most_points_received_by_a_rank", static_cast<long long>(p->coupling->most_points_received()));
        o.set("most_points_touched_by_a_rank", static_cast<long long>(p->coupling->most_points_touched()));
        o.set("eulerian_spacing", p->coupling->spacing());
        o.set("searches", static_cast<long long>(p->coupling->n_searches()));
        o.set("elastic_energy", p->energy);
        o.set("volume", p->volume);
        o.set("enclosed_volume", p->enclosed);
        o.set("max_displacement", p->max_displacement);
        result.push_back(o);
      }
    return result;
  }

  namespace
  {
    /// The values of a part's FE vector cell by cell, in the order of its (replicated) mesh:
    /// a layout that does not depend on how many ranks share the DoFs.
    template <int dim>
    std::vector<double> values_by_cell(const structure::Part<dim> &part, const Vector &v)
    {
      // Import into all entries from a vector without ghosts (Epetra imports from a one-to-one map).
      Vector owned = part.make_vector();
      owned        = v;
      Vector all(part.locally_owned_dofs(), complete_index_set(part.n_dofs()), part.comm());
      all = owned;
      std::vector<double>                  values;
      std::vector<types::global_dof_index> dofs(part.fe().n_dofs_per_cell());
      for (const auto &cell : part.dof_handler().active_cell_iterators())
        {
          cell->get_dof_indices(dofs);
          for (const auto i : dofs)
            values.push_back(all(i));
        }
      return values;
    }

    template <int dim>
    Vector vector_from_cells(const structure::Part<dim> &part, const std::vector<double> &values, const std::string &key)
    {
      const unsigned int per_cell = part.fe().n_dofs_per_cell();
      AssertThrow(values.size() == part.triangulation().n_active_cells() * per_cell,
                  ExcSceneError("The checkpoint's <" + key + "> has " + std::to_string(values.size()) +
                                " values, but the part's mesh needs " +
                                std::to_string(part.triangulation().n_active_cells() * per_cell) +
                                ": the part's mesh or element differs from the interrupted run's."));
      Vector                               owned = part.make_vector();
      std::vector<types::global_dof_index> dofs(per_cell);
      std::size_t                          k = 0;
      for (const auto &cell : part.dof_handler().active_cell_iterators())
        {
          cell->get_dof_indices(dofs);
          for (const auto i : dofs)
            {
              if (part.locally_owned_dofs().is_element(i))
                owned(i) = values[k];
              ++k;
            }
        }
      owned.compress(VectorOperation::insert);
      return owned;
    }
  } // namespace

  template <int dim>
  void ImmersedStructures<dim>::save(io::StateArchive &archive) const
  {
    archive.set("coupling/base level", base_level_);
    for (const auto &p : parts_)
      {
        const std::string key = "part " + p->part->name();
        archive.set(key + "/displacement", values_by_cell(*p->part, p->part->displacement()));
        archive.set(key + "/velocity", values_by_cell(*p->part, p->part->velocity()));
        if (p->have_previous)
          archive.set(key + "/previous displacement", values_by_cell(*p->part, p->d_previous));
        p->record->save(archive, key + "/pvd");
        // The step limit is re-estimated every step_limit_interval steps; a restart continues
        // with the last estimate, so that its time series matches an uninterrupted run's.
        archive.set(key + "/step limit", p->step_limit);
        archive.set(key + "/step limit warned", p->step_limit_warned ? 1.0 : 0.0);
      }
  }

  template <int dim>
  void ImmersedStructures<dim>::load(const io::StateArchive &archive, const bool keep_history)
  {
    base_level_ = archive.get_count("coupling/base level");
    fluid_mesh_changed();
    for (auto &p : parts_)
      {
        const std::string key = "part " + p->part->name();
        AssertThrow(archive.has(key + "/displacement"),
                    ExcSceneError("The checkpoint has no part <" + p->part->name() +
                                  ">: the scene's parts differ from the interrupted run's."));
        p->part->set_displacement(vector_from_cells(*p->part, archive.get(key + "/displacement"), key + "/displacement"));
        p->part->set_velocity(vector_from_cells(*p->part, archive.get(key + "/velocity"), key + "/velocity"));
        // A midpoint run keeps no chi^{n-1}: one read from a BDF2 checkpoint would go stale and be
        // written into this run's checkpoints for a later BDF2 restart. Nor does a run with a new
        // time step: chi^{n-1} was taken with the old one.
        p->have_previous = keep_history && bdf2_positions() && archive.has(key + "/previous displacement");
        if (p->have_previous)
          p->d_previous = vector_from_cells(*p->part, archive.get(key + "/previous displacement"), key + "/previous displacement");
        p->record->load(archive, key + "/pvd");
        if (archive.has(key + "/step limit")) // checkpoints written before the column have none
          {
            p->step_limit        = archive.get_scalar(key + "/step limit");
            p->step_limit_warned = archive.get_scalar(key + "/step limit warned") != 0;
          }
        measure(*p); // the points follow in the next step's before_fluid_step()
        // The energy at the loaded state: the first step's jump test (energy_jump_part) needs one.
        Vector f = p->part->make_vector();
        p->evaluate_forces(p->part->displacement(), p->part->velocity(), f);
      }
  }

  template <int dim>
  typename ImmersedStructures<dim>::Snapshot ImmersedStructures<dim>::snapshot() const
  {
    Snapshot s;
    for (const auto &p : parts_)
      {
        s.displacements.push_back(p->part->displacement());
        s.velocities.push_back(p->part->velocity());
        s.previous_displacements.push_back(p->have_previous ? p->d_previous : Vector()); // read only if have_previous
        s.have_previous.push_back(p->have_previous);
      }
    return s;
  }

  template <int dim>
  void ImmersedStructures<dim>::restore(const Snapshot &snapshot)
  {
    for (unsigned int i = 0; i < parts_.size(); ++i)
      {
        auto &part = *parts_[i]->part;
        Vector d = part.make_vector(), U = part.make_vector();
        d        = snapshot.displacements[i];
        U        = snapshot.velocities[i];
        part.set_displacement(d);
        part.set_velocity(U);
        parts_[i]->have_previous = snapshot.have_previous[i];
        if (parts_[i]->have_previous)
          {
            parts_[i]->d_previous = part.make_vector();
            parts_[i]->d_previous = snapshot.previous_displacements[i];
          }
        measure(*parts_[i]);
      }
  }

  template class ImmersedStructures<2>;
  template class ImmersedStructures<3>;
} // namespace valsalva
