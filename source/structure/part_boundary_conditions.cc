#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/base/units.h>
#include <valsalva/fluid/boundary_conditions.h>
#include <valsalva/structure/part_boundary_conditions.h>

namespace valsalva::structure
{
  using namespace dealii;

  void PartBoundaryConditions::declare_parameters(ParameterHandler &prm, const std::vector<types::boundary_id> &ids)
  {
    prm.declare_entry("Boundary ids", "", Patterns::Anything(),
                      "Boundary ids with a condition; each needs a subsection Boundary N. Other ids "
                      "are traction-free.");
    prm.declare_entry("Report boundary ids", "", Patterns::Anything(),
                      "Boundary ids whose reaction force, area and mean displacement are reported "
                      "per load step in summary.json.");
    prm.enter_subsection("Tether");
    prm.declare_entry("Stiffness", "0", Patterns::Double(),
                      "kappa of the tether force kappa (X - chi) per reference volume, kPa/cm^2 "
                      "(0: no tether).");
    prm.declare_entry("Damping", "0", Patterns::Double(), "eta of the tether term -eta U per reference volume, kPa s/cm^2.");
    prm.declare_entry("Boundary ids", "", Patterns::Anything(),
                      "Empty: the tether acts in the whole part (the vessel wall). Otherwise only in the "
                      "elements with a face on these boundary ids: an anchor, e.g. a leaflet's attachment "
                      "and commissure ends held by the wall in a coupled scene.");
    prm.leave_subsection();
    prm.enter_subsection("Stop");
    prm.declare_entry("Stiffness", "0", Patterns::Double(),
                      "kappa_s of a one-sided tether, kPa/cm^2 (0: none): a point that moves against "
                      "Direction past its reference position is pushed back by kappa_s max(0, -(chi - X).n) n "
                      "per reference volume; it moves freely along n. A 2D valve's stand-in for the "
                      "circumferential tension that carries a closed 3D leaflet's load: the leaflets are "
                      "meshed closed and cannot be pushed back through their closed position.");
    prm.declare_entry("Damping", "0", Patterns::Double(),
                      "eta_s of the stop's damping -eta_s (U.n) n while in contact, kPa s/cm^2: it takes "
                      "out the ringing of a leaflet that the diastolic load slams onto its stop.");
    prm.declare_entry("Offset", "0", Patterns::Anything(),
                      "delta(X), cm: how far a point may move against n before the stop engages (force "
                      "kappa_s max(0, -(chi - X).n - delta) n); a number, or an expression of the reference "
                      "coordinates x, y (, z). The stop sits on the plane through X - delta(X) n: for a "
                      "leaflet meshed open and stopped in its closed position, delta(X) = (X - X_closed(X)).n, "
                      "which is linear in X when the closed position is a rotation of the open one.");
    prm.declare_entry("Direction", "1, 0, 0", Patterns::Anything(),
                      "n, the direction the part may move in freely (normalised; dim components), e.g. "
                      "the forward flow direction for a valve's leaflets.");
    prm.leave_subsection();
    for (const auto id : ids)
      {
        prm.enter_subsection("Boundary " + std::to_string(id));
        prm.declare_entry("Type", "free", Patterns::Selection("fixed|symmetry|displacement|pressure|free"),
                          "fixed, symmetry (zero normal displacement), displacement, pressure (follower) or free.");
        prm.declare_entry("Displacement", "0, 0, 0", Patterns::Anything(),
                          "Type displacement: the components of d in cm at full load, 'free' for an "
                          "unconstrained component (e.g. 0.3, free, free).");
        prm.declare_entry("Pressure", "0", Patterns::Double(), "Type pressure: mmHg at full load, pushing into the part.");
        prm.leave_subsection();
      }
  }

  std::vector<types::boundary_id> PartBoundaryConditions::read_ids(ParameterHandler &prm)
  {
    return parse_boundary_ids("Boundary ids", prm.get("Boundary ids"));
  }

  namespace
  {
    /// The Stop/Offset entry as a function of the reference point, parsed like every scene
    /// expression (fluid::make_expression; in 3D variables, z = 0 in 2D, evaluated at t = 0).
    std::function<double(double, double, double)> parse_offset(const std::string &expression, const std::string &entry)
    {
      const auto function = fluid::make_expression<3>(entry, expression, 1);
      return [function](double x, double y, double z) { return function->value(Point<3>(x, y, z)); };
    }
  } // namespace

  void PartBoundaryConditions::parse_parameters(ParameterHandler &prm, const std::string &path)
  {
    conditions.clear();
    report_ids = parse_boundary_ids(path + "/Report boundary ids", prm.get("Report boundary ids"));
    prm.enter_subsection("Tether");
    tether_stiffness = get_positive(prm, "Stiffness", path + "/Tether", true) * units::kPa;
    tether_damping   = get_positive(prm, "Damping", path + "/Tether", true) * units::kPa;
    for (const auto id : parse_boundary_ids(path + "/Tether/Boundary ids", prm.get("Boundary ids")))
      tether_ids.insert(id);
    prm.leave_subsection();
    prm.enter_subsection("Stop");
    stop_stiffness = get_positive(prm, "Stiffness", path + "/Stop", true) * units::kPa;
    stop_damping   = get_positive(prm, "Damping", path + "/Stop", true) * units::kPa;
    stop_offset    = parse_offset(prm.get("Offset"), path + "/Stop/Offset");
    const std::string direction = prm.get("Direction");
    const auto        pieces    = split_and_trim(direction, ',');
    stop_direction              = {{0, 0, 0}};
    double norm                 = 0;
    for (unsigned int d = 0; d < pieces.size() && d < 3; ++d)
      try
        {
          stop_direction[d] = std::stod(pieces[d]);
          norm += stop_direction[d] * stop_direction[d];
        }
      catch (std::logic_error &)
        {
          AssertThrow(false, ExcInvalidEntry(path + "/Stop/Direction", direction, "give the components of a vector, e.g. 1, 0"));
        }
    AssertThrow(pieces.size() <= 3 && norm > 0,
                ExcInvalidEntry(path + "/Stop/Direction", direction, "give a non-zero vector of 2 or 3 components"));
    for (auto &c : stop_direction)
      c /= std::sqrt(norm);
    prm.leave_subsection();
    for (const auto id : parse_boundary_ids(path + "/Boundary ids", prm.get("Boundary ids")))
      {
        const std::string section = "Boundary " + std::to_string(id);
        prm.enter_subsection(section);
        PartBoundaryCondition c;
        c.type = prm.get("Type");
        if (c.type == "displacement")
          {
            const std::string value = prm.get("Displacement");
            const auto        parts = split_and_trim(value, ',');
            AssertThrow(parts.size() >= 1 && parts.size() <= 3,
                        ExcInvalidEntry(path + "/" + section + "/Displacement", value, "give one value (or 'free') per component"));
            for (unsigned int d = 0; d < parts.size(); ++d)
              if (parts[d] != "free")
                try
                  {
                    c.displacement[d] = std::stod(parts[d]);
                  }
                catch (std::logic_error &)
                  {
                    AssertThrow(false, ExcInvalidEntry(path + "/" + section + "/Displacement", value,
                                                       "'" + parts[d] + "' is neither a number nor 'free'"));
                  }
          }
        if (c.type == "pressure")
          c.pressure = units::mmHg_to_cgs(prm.get_double("Pressure"));
        prm.leave_subsection();
        conditions[id] = c;
      }
  }

  void PartBoundaryConditions::check_against_mesh(const std::set<types::boundary_id> &mesh_ids, const std::string &path) const
  {
    const auto check = [&](const std::string &entry, const types::boundary_id id) {
      AssertThrow(mesh_ids.count(id),
                  ExcInvalidEntry(path + "/" + entry, std::to_string(id),
                                  "the part's mesh has no boundary id " + std::to_string(id) + "; its ids are " +
                                    format_boundary_ids(mesh_ids)));
    };
    for (const auto &[id, c] : conditions)
      check("Boundary ids", id);
    for (const auto id : report_ids)
      check("Report boundary ids", id);
    for (const auto id : tether_ids)
      check("Tether/Boundary ids", id);
  }

  std::set<types::boundary_id> PartBoundaryConditions::ids_of_type(const std::string &type) const
  {
    std::set<types::boundary_id> ids;
    for (const auto &[id, c] : conditions)
      if (c.type == type)
        ids.insert(id);
    return ids;
  }
} // namespace valsalva::structure
