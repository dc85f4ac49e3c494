#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/structure/structure_parameters.h>

#include <regex>

namespace valsalva::structure
{
  using namespace dealii;

  namespace
  {
    std::vector<types::material_id> parse_material_ids(const std::string &entry, const std::string &value)
    {
      std::vector<types::material_id> ids;
      for (const auto id : parse_boundary_ids(entry, value)) // the same syntax: "0, 2, 3"
        ids.push_back(static_cast<types::material_id>(id));
      return ids;
    }

    std::vector<std::string> parse_part_names(const std::string &value)
    {
      const auto names = split_and_trim(value, ',');
      for (const auto &name : names)
        AssertThrow(std::regex_match(name, std::regex("[A-Za-z0-9_-]+")),
                    ExcInvalidEntry("Structure/Parts", value,
                                    "a part name is used in file names: letters, digits, '_' and '-' only"));
      return names;
    }
  } // namespace

  void StructureParameters::declare_parameters(ParameterHandler &prm, const StructureKeys &keys)
  {
    prm.enter_subsection("Structure");
    prm.declare_entry("Parts", "", Patterns::Anything(),
                      "Names of the Lagrangian parts (comma-separated); each needs a subsection Part NAME.");
    prm.enter_subsection("Quasi-static solver");
    QuasiStaticParameters::declare_parameters(prm);
    prm.leave_subsection();
    for (const auto &[name, part] : keys)
      {
        prm.enter_subsection("Part " + name);
        PartDiscretisation::declare_parameters(prm);
        prm.declare_entry("Initial displacement", "", Patterns::Anything(),
                          "Coupled scenes: the displacement d = chi - X at the start (cm), one expression in x, y "
                          "(and z) per component separated by ';'; empty: the part starts in its reference "
                          "configuration. A prestretched or perturbed part relaxes from here.");
        prm.declare_entry("Material ids", "0", Patterns::Anything(),
                          "Material ids of the part's mesh; each needs a subsection Material N.");
        for (const auto id : part.material_ids)
          {
            prm.enter_subsection("Material " + std::to_string(id));
            MaterialParameters::declare_parameters(prm);
            prm.leave_subsection();
          }
        prm.enter_subsection("Fibres");
        FibreParameters::declare_parameters(prm);
        prm.leave_subsection();
        prm.enter_subsection("Boundary conditions");
        PartBoundaryConditions::declare_parameters(prm, part.boundary_ids);
        prm.leave_subsection();
        prm.leave_subsection();
      }
    prm.leave_subsection();
  }

  StructureKeys StructureParameters::read_keys(ParameterHandler &prm, const StructureKeys &declared)
  {
    StructureKeys keys;
    prm.enter_subsection("Structure");
    for (const auto &name : parse_part_names(prm.get("Parts")))
      {
        PartKeys part;
        if (std::any_of(declared.begin(), declared.end(), [&](const auto &k) { return k.first == name; }))
          {
            prm.enter_subsection("Part " + name);
            part.material_ids = parse_material_ids("Structure/Part " + name + "/Material ids", prm.get("Material ids"));
            prm.enter_subsection("Boundary conditions");
            part.boundary_ids = PartBoundaryConditions::read_ids(prm);
            prm.leave_subsection();
            prm.leave_subsection();
          }
        keys.emplace_back(name, part);
      }
    prm.leave_subsection();
    return keys;
  }

  void StructureParameters::parse_parameters(ParameterHandler &prm)
  {
    parts.clear();
    prm.enter_subsection("Structure");
    prm.enter_subsection("Quasi-static solver");
    solver.parse_parameters(prm, "Structure/Quasi-static solver");
    prm.leave_subsection();
    for (const auto &name : parse_part_names(prm.get("Parts")))
      {
        const std::string path = "Structure/Part " + name;
        PartParameters    part;
        part.name = name;
        prm.enter_subsection("Part " + name);
        part.discretisation.parse_parameters(prm, path);
        part.initial_displacement = prm.get("Initial displacement");
        for (const auto id : parse_material_ids(path + "/Material ids", prm.get("Material ids")))
          {
            prm.enter_subsection("Material " + std::to_string(id));
            part.materials[id].parse_parameters(prm, path + "/Material " + std::to_string(id));
            prm.leave_subsection();
          }
        AssertThrow(!part.materials.empty(), ExcInvalidEntry(path + "/Material ids", "", "name the mesh's material ids"));
        prm.enter_subsection("Fibres");
        part.fibres.parse_parameters(prm, path + "/Fibres");
        prm.leave_subsection();
        prm.enter_subsection("Boundary conditions");
        part.conditions.parse_parameters(prm, path + "/Boundary conditions");
        prm.leave_subsection();
        prm.leave_subsection();
        parts.push_back(std::move(part));
      }
    prm.leave_subsection();
    n_runs(); // validates the sweep
  }

  unsigned int PartParameters::n_parameter_sets() const
  {
    unsigned int n = 1;
    for (const auto &[id, m] : materials)
      if (m.law == "Driessen" && m.parameter_sets.size() > 1)
        {
          AssertThrow(n == 1 || n == m.parameter_sets.size(),
                      ExcSceneError("Structure/Part " + name +
                                    ": the Driessen materials list different numbers of parameter sets; a sweep "
                                    "runs set k of every material in run k, so give each material the same "
                                    "number of sets (or one)."));
          n = m.parameter_sets.size();
        }
    return n;
  }

  MaterialMap PartParameters::build_materials(const unsigned int run) const
  {
    MaterialMap map;
    for (const auto &[id, m] : materials)
      map.emplace(id, Material::build(m, m.parameter_sets[std::min<std::size_t>(run, m.parameter_sets.size() - 1)]));
    return map;
  }

  std::string PartParameters::parameter_set_name(const unsigned int run) const
  {
    std::vector<std::string> names;
    for (const auto &[id, m] : materials)
      if (m.law == "Driessen")
        {
          const std::string set = m.parameter_sets[std::min<std::size_t>(run, m.parameter_sets.size() - 1)];
          if (std::find(names.begin(), names.end(), set) == names.end())
            names.push_back(set);
        }
    return names.empty() ? "default" : join(names, "+");
  }

  unsigned int StructureParameters::n_runs() const
  {
    unsigned int n = 1;
    for (const auto &part : parts)
      {
        const unsigned int k = part.n_parameter_sets();
        AssertThrow(n == 1 || k == 1 || k == n,
                    ExcSceneError("Structure: the parts sweep over different numbers of parameter sets (" +
                                  std::to_string(n) + " and " + std::to_string(k) + " in part " + part.name + ")."));
        n = std::max(n, k);
      }
    return n;
  }
} // namespace valsalva::structure
