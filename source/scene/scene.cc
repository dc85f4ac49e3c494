#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/fluid/adaptive_refinement.h>
#include <valsalva/fluid/boundary_conditions.h>
#include <valsalva/fluid/mesh.h>
#include <valsalva/fluid/navier_stokes.h>
#include <valsalva/scene/fluid_diagnostics.h>
#include <valsalva/scene/scene.h>

#include <ostream>

namespace valsalva
{
  using namespace dealii;

  const std::vector<std::string> &known_effects()
  {
    static const std::vector<std::string> effects = {"fluid", "structure", "coupling", "circulation"};
    return effects;
  }

  const std::vector<std::string> &available_effects()
  {
    static const std::vector<std::string> effects = {"fluid"};
    return effects;
  }

  void SceneParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Scene");
    prm.declare_entry("Dimension", "2", Patterns::Integer(2, 3), "Space dimension of the Eulerian domain: 2 or 3.");
    prm.declare_entry("Effects",
                      "fluid",
                      Patterns::MultipleSelection(join(known_effects(), "|")),
                      "Comma-separated physical effects of the scene; only these are built and "
                      "assembled: fluid (incompressible flow), structure (Lagrangian parts), "
                      "coupling (immersed boundary), circulation (reduced-order boundary models).");
    prm.declare_entry("Output directory",
                      "output",
                      Patterns::Anything(),
                      "Folder for all results (created if needed), relative to the working directory.");
    prm.declare_entry("Description", "", Patterns::Anything(), "Free text, copied to summary.json.");
    prm.leave_subsection();

    prm.enter_subsection("Time stepping");
    prm.declare_entry("Mode",
                      "unsteady",
                      Patterns::Selection("unsteady|steady"),
                      "unsteady: BDF2 time steps from Start time to End time; steady: solve the "
                      "steady equations once.");
    prm.declare_entry("Time step", "0.01", Patterns::Double(0), "dt in s.");
    prm.declare_entry("Start time", "0", Patterns::Double(), "s.");
    prm.declare_entry("End time", "1", Patterns::Double(), "s.");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    prm.declare_entry("Field output interval",
                      "10",
                      Patterns::Integer(0),
                      "Write fluid fields every this many steps (0: only the first and last).");
    prm.declare_entry("Progress interval", "10", Patterns::Integer(1), "Print a progress line every this many steps.");
    prm.leave_subsection();
  }

  void SceneParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Scene");
    dimension        = prm.get_integer("Dimension");
    output_directory = prm.get("Output directory");
    description      = prm.get("Description");
    effects.clear();
    for (const auto &e : split_and_trim(prm.get("Effects"), ','))
      effects.insert(e);
    const std::string effects_text = prm.get("Effects");
    prm.leave_subsection();
    AssertThrow(!effects.empty(),
                ExcInvalidEntry("Scene/Effects", effects_text, "name at least one of: fluid"));
    for (const auto &e : effects)
      AssertThrow(std::find(available_effects().begin(), available_effects().end(), e) != available_effects().end(),
                  ExcInvalidEntry("Scene/Effects",
                                  effects_text,
                                  "the effect '" + e + "' is not available in this version; available: " +
                                    join(available_effects(), ", ")));
    AssertThrow(!output_directory.empty(),
                ExcInvalidEntry("Scene/Output directory", output_directory, "it must name a folder"));

    prm.enter_subsection("Time stepping");
    steady     = prm.get("Mode") == "steady";
    time_step  = prm.get_double("Time step");
    start_time = prm.get_double("Start time");
    end_time   = prm.get_double("End time");
    prm.leave_subsection();
    if (!steady)
      {
        check_positive("Time stepping/Time step", time_step);
        AssertThrow(end_time > start_time,
                    ExcInvalidEntry("Time stepping/End time",
                                    std::to_string(end_time),
                                    "it must be later than the Start time (" + std::to_string(start_time) + ")"));
      }

    prm.enter_subsection("Output");
    field_output_interval = prm.get_integer("Field output interval");
    progress_interval     = prm.get_integer("Progress interval");
    prm.leave_subsection();
  }

  void Scene::declare_parameters(ParameterHandler &prm, const std::vector<types::boundary_id> &boundary_ids)
  {
    SceneParameters::declare_parameters(prm);
    fluid::FluidParameters::declare_parameters(prm);
    prm.enter_subsection("Fluid");
    prm.enter_subsection("Mesh");
    fluid::MeshParameters::declare_parameters(prm);
    prm.leave_subsection();
    // Dimension-independent declarations: the 2d versions declare the same entries.
    fluid::BoundaryConditions<2>::declare_parameters(prm, boundary_ids);
    prm.leave_subsection();
    fluid::RefinementParameters<2>::declare_parameters(prm);
    DiagnosticsParameters<2>::declare_parameters(prm);
  }

  Scene::Scene()
    : prm_(std::make_unique<ParameterHandler>())
  {
    declare_parameters(*prm_, {});
    parameters_.parse_parameters(*prm_);
  }

  Scene::Scene(const std::string &filename)
    : filename_(filename)
  {
    check_readable_file("scene file", filename);
    // Pass 1: which boundary ids have conditions (undeclared subsections are skipped).
    std::vector<types::boundary_id> ids;
    {
      ParameterHandler first_pass;
      declare_parameters(first_pass, {});
      first_pass.parse_input(filename, "", /*skip_undefined=*/true);
      first_pass.enter_subsection("Fluid");
      ids = fluid::BoundaryConditions<2>::read_ids(first_pass);
      first_pass.leave_subsection();
    }
    // Pass 2: everything, strictly.
    prm_ = std::make_unique<ParameterHandler>();
    declare_parameters(*prm_, ids);
    prm_->parse_input(filename);
    parameters_.parse_parameters(*prm_);
  }

  void Scene::print_parameters(std::ostream &out) const
  {
    prm_->print_parameters(out, ParameterHandler::PRM);
  }
} // namespace valsalva
