#pragma once
/**
 * Loads and constraints of a part, one "Boundary N" subsection per boundary id:
 *  - fixed: d = 0;
 *  - symmetry: the normal component of d is zero (the face must be normal to a coordinate axis);
 *  - displacement: given components of d (cm; "free" leaves a component unconstrained);
 *  - pressure: a follower pressure (mmHg) on the face, -p J F^-T N per reference area;
 *  - free: traction-free (the default for ids without a subsection).
 * Prescribed displacements and pressures are multiplied by the load factor of the
 * quasi-static solver. Also the tether body force kappa (X - chi) - eta U of the wall.
 */
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/types.h>

#include <array>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace valsalva::structure
{
  struct PartBoundaryCondition
  {
    std::string                         type = "free";
    std::array<std::optional<double>, 3> displacement; ///< per component; empty: free
    double                              pressure = 0;  ///< CGS
  };

  struct PartBoundaryConditions
  {
    std::map<dealii::types::boundary_id, PartBoundaryCondition> conditions;
    std::vector<dealii::types::boundary_id>                    report_ids; ///< reaction forces reported
    double tether_stiffness = 0; ///< kappa, dyn/cm^4
    double tether_damping   = 0; ///< eta, dyn s/cm^4
    std::set<dealii::types::boundary_id> tether_ids; ///< empty: tether everywhere; else elements on these faces
    double                stop_stiffness = 0;         ///< kappa_s of the one-sided tether, dyn/cm^4
    double                stop_damping   = 0;         ///< eta_s, dyn s/cm^4, while in contact
    /// delta(X), cm: free travel against n at the reference point X = (x, y, z) (z = 0 in 2D)
    std::function<double(double, double, double)> stop_offset = [](double, double, double) { return 0.0; };
    std::array<double, 3> stop_direction = {{1, 0, 0}}; ///< n, unit: the direction the part moves freely

    static void declare_parameters(dealii::ParameterHandler &prm, const std::vector<dealii::types::boundary_id> &ids);
    /// Reads the "Boundary ids" entry only (first parse pass).
    static std::vector<dealii::types::boundary_id> read_ids(dealii::ParameterHandler &prm);
    void parse_parameters(dealii::ParameterHandler &prm, const std::string &path);
    /// Throws if a condition or report names an id the mesh lacks.
    void check_against_mesh(const std::set<dealii::types::boundary_id> &mesh_ids, const std::string &path) const;
    std::set<dealii::types::boundary_id> ids_of_type(const std::string &type) const;
  };
} // namespace valsalva::structure
