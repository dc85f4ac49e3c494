#include <valsalva/base/exceptions.h>
#include <valsalva/circulation/circulation.h>
#include <valsalva/base/parameters.h>
#include <valsalva/fluid/adaptive_refinement.h>
#include <valsalva/fluid/boundary_conditions.h>
#include <valsalva/base/mesh.h>
#include <valsalva/fluid/navier_stokes.h>
#include <valsalva/io/checkpoints.h>
#include <valsalva/scene/fluid_diagnostics.h>
#include <valsalva/scene/immersed_structures.h>
#include <valsalva/scene/scene.h>

#include <fstream>
#include <map>
#include <ostream>
#include <regex>
#include <sstream>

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
    static const std::vector<std::string> effects = {"fluid", "structure", "coupling", "circulation"};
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
    prm.declare_entry("Model",
                      "",
                      Patterns::Anything(),
                      "A valsalva-model parameter file (e.g. prm/model/aortic_root_ct.prm) whose meshes the "
                      "parts read: the scene builds the model first (a few seconds) when its output folder "
                      "has no summary.json. Empty: the scene reads no model.");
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
                      "Write fluid fields every this many steps (0: only the first and last), counted from Start "
                      "time, or from the restart that changed Time stepping/Time step.");
    prm.declare_entry("Progress interval", "10", Patterns::Integer(1), "Print a progress line every this many steps.");
    prm.leave_subsection();
  }

  void SceneParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Scene");
    dimension        = prm.get_integer("Dimension");
    output_directory = prm.get("Output directory");
    description      = prm.get("Description");
    model_file       = prm.get("Model");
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
    AssertThrow(!(has("fluid") && has("structure")) || has("coupling"),
                ExcInvalidEntry("Scene/Effects", effects_text,
                                "fluid and structure together need the coupling effect (add coupling), or run the "
                                "structure alone (quasi-static) or the fluid alone"));
    AssertThrow(!has("coupling") || (has("fluid") && has("structure")),
                ExcInvalidEntry("Scene/Effects", effects_text,
                                "the coupling effect immerses the structure's parts in the fluid: it needs both "
                                "fluid and structure"));
    AssertThrow(!has("circulation") || has("fluid"),
                ExcInvalidEntry("Scene/Effects", effects_text, "circulation models are boundary conditions of the fluid: add fluid"));
    AssertThrow(!output_directory.empty(),
                ExcInvalidEntry("Scene/Output directory", output_directory, "it must name a folder"));

    prm.enter_subsection("Time stepping");
    steady     = prm.get("Mode") == "steady";
    time_step  = prm.get_double("Time step");
    start_time = prm.get_double("Start time");
    end_time   = prm.get_double("End time");
    prm.leave_subsection();
    AssertThrow(!(steady && has("coupling")),
                ExcInvalidEntry("Time stepping/Mode", "steady",
                                "the coupling effect steps the parts in time with the fluid: use Mode = unsteady"));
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

  void Scene::declare_parameters(ParameterHandler &prm, const SceneKeys &keys)
  {
    SceneParameters::declare_parameters(prm);
    fluid::FluidParameters::declare_parameters(prm);
    prm.enter_subsection("Fluid");
    prm.enter_subsection("Mesh");
    MeshParameters::declare_parameters(prm);
    prm.leave_subsection();
    // Dimension-independent declarations: the 2d versions declare the same entries.
    fluid::BoundaryConditions<2>::declare_parameters(prm, keys.fluid_boundary_ids);
    prm.leave_subsection();
    fluid::RefinementParameters<2>::declare_parameters(prm);
    DiagnosticsParameters<2>::declare_parameters(prm);
    circulation::CirculationParameters::declare_parameters(prm, keys.circulation_ids);
    io::CheckpointParameters::declare_parameters(prm);
    structure::StructureParameters::declare_parameters(prm, keys.structure);
    std::vector<std::string> part_names;
    for (const auto &[name, part] : keys.structure)
      part_names.push_back(name);
    CouplingSceneParameters::declare_parameters(prm, part_names);
  }

  namespace
  {
    std::string trim(const std::string &s)
    {
      const auto first = s.find_first_not_of(" \t\r");
      const auto last  = s.find_last_not_of(" \t\r");
      return first == std::string::npos ? "" : s.substr(first, last - first + 1);
    }

    /// Entries and subsections declared under each subsection path ("" is the top level).
    struct Declarations
    {
      std::map<std::string, std::vector<std::string>> entries, subsections;
    };

    Declarations read_declarations(const ParameterHandler &prm)
    {
      std::ostringstream text;
      prm.print_parameters(text, ParameterHandler::ShortPRM);
      std::istringstream       lines(text.str());
      std::vector<std::string> path;
      Declarations             d;
      std::string              line;
      auto                     current = [&]() { return join(path, "/"); };
      while (std::getline(lines, line))
        {
          line = trim(line);
          if (line.rfind("subsection ", 0) == 0)
            {
              d.subsections[current()].push_back(trim(line.substr(11)));
              path.push_back(trim(line.substr(11)));
            }
          else if (line == "end" && !path.empty())
            path.pop_back();
          else if (line.rfind("set ", 0) == 0)
            d.entries[current()].push_back(trim(line.substr(4, line.find('=') - 4)));
        }
      return d;
    }

    unsigned int edit_distance(const std::string &a, const std::string &b)
    {
      std::vector<unsigned int> row(b.size() + 1);
      for (unsigned int j = 0; j <= b.size(); ++j)
        row[j] = j;
      for (unsigned int i = 1; i <= a.size(); ++i)
        {
          unsigned int diagonal = row[0];
          row[0]                = i;
          for (unsigned int j = 1; j <= b.size(); ++j)
            {
              const unsigned int above = row[j];
              row[j] = std::min({row[j] + 1, row[j - 1] + 1,
                                 diagonal + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0u : 1u)});
              diagonal = above;
            }
        }
      return row[b.size()];
    }

    std::string suggestion(const std::string &name, const std::vector<std::string> &candidates)
    {
      std::string  best;
      unsigned int best_distance = 4; // suggest only close matches
      for (const auto &c : candidates)
        if (const auto d = edit_distance(name, c); d < best_distance)
          {
            best          = c;
            best_distance = d;
          }
      return best.empty() ? "" : " Did you mean <" + best + ">?";
    }
  } // namespace

  std::string explain_parse_error(const ParameterHandler &prm, const std::string &filename, const std::string &message)
  {
    std::smatch m;
    if (!std::regex_search(message, m, std::regex("Line <([0-9]+)>")))
      return message;
    const unsigned int line_number = std::stoul(m[1]);
    std::ifstream      in(filename);
    std::vector<std::string> path;
    std::string              line;
    for (unsigned int n = 1; n <= line_number && std::getline(in, line); ++n)
      {
        line = trim(line.substr(0, line.find('#')));
        if (n == line_number)
          break;
        if (line.rfind("subsection ", 0) == 0)
          path.push_back(trim(line.substr(11)));
        else if (line == "end" && !path.empty())
          path.pop_back();
      }
    const Declarations d     = read_declarations(prm);
    const std::string  where = path.empty() ? std::string("at the top level") : "in subsection <" + join(path, "/") + ">";
    const std::string  at    = " (line " + std::to_string(line_number) + " of " + filename + ")";
    if (line.rfind("set ", 0) == 0 && line.find('=') != std::string::npos)
      {
        const std::string name  = trim(line.substr(4, line.find('=') - 4));
        const auto       &valid = d.entries.count(join(path, "/")) ? d.entries.at(join(path, "/")) : std::vector<std::string>();
        if (std::find(valid.begin(), valid.end(), name) == valid.end())
          return "There is no entry <" + name + "> " + where + at + "." + suggestion(name, valid) +
                 "\nValid entries there: " + (valid.empty() ? std::string("none") : join(valid, ", ")) + ".";
      }
    if (line.rfind("subsection ", 0) == 0)
      {
        const std::string name  = trim(line.substr(11));
        const auto       &valid = d.subsections.count(join(path, "/")) ? d.subsections.at(join(path, "/")) : std::vector<std::string>();
        std::string       hint;
        if (name.rfind("Boundary ", 0) == 0)
          hint = "\nA subsection <Boundary N> needs N listed in the Boundary ids entry of its section "
                 "(Fluid/Boundary conditions, Circulation, or a part's Boundary conditions).";
        if (name.rfind("Part ", 0) == 0)
          hint = "\nA subsection <Part NAME> needs NAME listed in Structure/Parts.";
        if (name.rfind("Material ", 0) == 0)
          hint = "\nA subsection <Material N> needs N listed in the part's Material ids.";
        return "There is no subsection <" + name + "> " + where + at + "." + suggestion(name, valid) +
               "\nValid subsections there: " + (valid.empty() ? std::string("none") : join(valid, ", ")) + "." + hint;
      }
    return message;
  }

  Scene::Scene()
    : prm_(std::make_unique<ParameterHandler>())
  {
    declare_parameters(*prm_, SceneKeys());
    parameters_.parse_parameters(*prm_);
    structure_.parse_parameters(*prm_);
  }

  Scene::Scene(const std::string &filename)
    : filename_(filename)
  {
    check_readable_file("scene file", filename);
    // Passes with undefined subsections skipped, until the entries that decide which
    // subsections exist (boundary ids, part names, material ids) settle.
    SceneKeys keys;
    for (unsigned int pass = 0; pass < 4; ++pass)
      {
        ParameterHandler first_pass;
        declare_parameters(first_pass, keys);
        first_pass.parse_input(filename, "", /*skip_undefined=*/true);
        SceneKeys found;
        first_pass.enter_subsection("Fluid");
        found.fluid_boundary_ids = fluid::BoundaryConditions<2>::read_ids(first_pass);
        first_pass.leave_subsection();
        found.circulation_ids = circulation::CirculationParameters::read_ids(first_pass);
        found.structure       = structure::StructureParameters::read_keys(first_pass, keys.structure);
        if (found == keys)
          break;
        keys = found;
      }
    // Pass 2: everything, strictly.
    prm_ = std::make_unique<ParameterHandler>();
    declare_parameters(*prm_, keys);
    try
      {
        prm_->parse_input(filename);
      }
    catch (ExceptionBase &e)
      {
        std::ostringstream message;
        e.print_info(message);
        AssertThrow(false, ExcSceneError(explain_parse_error(*prm_, filename, message.str())));
      }
    parameters_.parse_parameters(*prm_);
    structure_.parse_parameters(*prm_);
    AssertThrow(!parameters_.has("structure") || !structure_.parts.empty(),
                ExcInvalidEntry("Structure/Parts", "", "the structure effect needs at least one part"));
  }

  void Scene::print_parameters(std::ostream &out) const
  {
    prm_->print_parameters(out, ParameterHandler::PRM);
  }
} // namespace valsalva
