// The one-sided tether (Boundary conditions/Stop), the 2D valve's stand-in for a closed
// leaflet's circumferential tension: a point that moves against the direction n past its
// reference position is pushed back by kappa_s max(0, -d.n) n per reference volume, and moves
// freely otherwise. On the unit square (4 x 4 Q2 cells, area V = 1) with n = (3, 4)/5 a rigid
// translation a gives the exact total force -kappa_s V min(0, a.n) n and energy
// kappa_s V min(0, a.n)^2 / 2 (the elastic force and energy of a rigid translation are zero):
//   a = (0.01, -0.02): a.n = -0.01, force (600, 800) dyn, energy 5 erg (kappa_s = 1e5);
//   a = (0.02, 0.01): a.n = 0.02 (downstream), no force; a = (-0.04, 0.03): a.n = 0, no force.
// With an offset delta = 0.004 cm the stop engages only past -delta: a = (0.01, -0.02) then gives
// the force -kappa_s V (a.n + delta) n = (360, 480) dyn and energy 1.8 erg. An offset that
// varies with the reference point, delta(X) = 0.004 x (read from "set Offset = 0.004*x"), keeps
// s = a.n + delta = -0.01 + 0.004 x < 0 on the whole square: force -kappa_s int s dX n =
// kappa_s 0.008 n = (480, 640) dyn, energy kappa_s/2 int s^2 dX = kappa_s/2 (1e-4 - 4e-5 +
// 1.6e-5/3) = 3.266667 erg (the quadrature integrates the quadratic exactly).
// Exact up to round-off (Q2 reproduces the constant displacement). The tangent's consistency
// with these forces is checked in elastic_forces_consistency. A zero Direction is an error that
// names the entry, as does an Offset that is not an expression.
#include <valsalva/structure/elastic_forces.h>

#include <sstream>

#include "../part_helpers.h"
#include "../tests.h"

using namespace dealii;
using namespace valsalva;
using namespace valsalva::structure;
using namespace valsalva::testing;

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const auto          square = unit_square_q2();
  auto               &part   = *square;
  const FibreField<2> fibres(part, FibreParameters());
  const MaterialMap   materials = neo_hookean_10_kPa();
  PartBoundaryConditions conditions;
  conditions.stop_stiffness = 1e5;
  conditions.stop_direction = {{0.6, 0.8, 0}};

  // A rigid translation a under these conditions: the exact total force and energy.
  const auto check_translation = [&](const std::string &label, const PartBoundaryConditions &with, const Tensor<1, 2> &a,
                                     const Tensor<1, 2> &expected_force, const double expected_energy) {
    const ElasticForces<2> forces(part, materials, fibres, with);
    part.set_displacement(rigid_translation<2>(part, a));
    auto         f      = part.make_vector();
    const double energy = forces.nodal_forces(part.displacement(), part.velocity(), f);
    out() << label << ": ";
    check_range("|force - expected| (dyn)", (total_force<2>(part, f) - expected_force).norm(), 0, 1e-9);
    out() << label << ": ";
    check_range("|energy - expected| (erg)", std::abs(energy - expected_energy), 0, 1e-9);
  };
  for (const auto &[a, expected_force, expected_energy] :
       std::vector<std::tuple<Tensor<1, 2>, Tensor<1, 2>, double>>{{Tensor<1, 2>({0.01, -0.02}), Tensor<1, 2>({600, 800}), 5},
                                                                   {Tensor<1, 2>({0.02, 0.01}), Tensor<1, 2>(), 0},
                                                                   {Tensor<1, 2>({-0.04, 0.03}), Tensor<1, 2>(), 0}})
    {
      std::ostringstream label;
      label << "a = (" << a[0] << ", " << a[1] << ")";
      check_translation(label.str(), conditions, a, expected_force, expected_energy);
    }

  const Tensor<1, 2> against({0.01, -0.02});
  conditions.stop_offset = [](double, double, double) { return 0.004; };
  check_translation("offset 0.004", conditions, against, Tensor<1, 2>({360, 480}), 1.8);

  {
    ParameterHandler prm;
    PartBoundaryConditions::declare_parameters(prm, {});
    prm.parse_input_from_string("subsection Stop\n set Stiffness = 10\n set Direction = 0.6, 0.8\n set Offset = 0.004*x\nend\n");
    PartBoundaryConditions linear;
    linear.parse_parameters(prm, "Structure/Part square/Boundary conditions");
    check_translation("offset 0.004 x", linear, against, Tensor<1, 2>({480, 640}), 0.5e5 * (1e-4 - 4e-5 + 1.6e-5 / 3));
  }

  // Bad Stop input: the error names the entry and the value.
  const auto named = [](const std::string &label, const std::string &stop_section, const std::string &entry,
                        const std::string &value) {
    ParameterHandler prm;
    PartBoundaryConditions::declare_parameters(prm, {});
    prm.parse_input_from_string("subsection Stop\n" + stop_section + "end\n");
    PartBoundaryConditions parsed;
    out() << label << " named: "
          << yes_no(fails_naming([&] { parsed.parse_parameters(prm, "Structure/Part leaflet/Boundary conditions"); },
                                 {"Structure/Part leaflet/Boundary conditions/Stop/" + entry, value}))
          << std::endl;
  };
  named("bad offset", " set Offset = 0.004*q\n", "Offset", "0.004*q");
  named("zero direction", " set Stiffness = 10\n set Direction = 0, 0\n", "Direction", "0, 0");
}
