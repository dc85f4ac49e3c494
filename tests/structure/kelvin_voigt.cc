// The Kelvin-Voigt viscosity of a material (Material N/Viscosity): the viscous Cauchy stress
// sigma = 2 eta sym(l), l = dF/dt F^-1, pulled back to P = J sigma F^-T. Its nodal forces f_v
// (forces with viscosity minus forces without) satisfy, on the unit square (4 x 4 Q2 cells,
// V = 1, eta = 2 P), with fields that Q2 reproduces exactly (so the values are exact to
// round-off, the quadrature integrating the constant integrands exactly):
//  - simple shear U = (3 y, 0) at rest (F = I): the dissipated power -f_v . U = int P : dF/dt dX
//    = 2 eta |sym l|^2 V = eta 3^2 = 18 erg/s, and the total force is zero (uniform stress);
//  - the stretched state F = diag(1.2, 0.9) (J = 1.08) stretching further, U = (0.6 x, -0.3 y):
//    l = diag(0.5, -1/3), power 2 eta J (0.25 + 1/9) = 1.56 erg/s;
//  - the same state spinning rigidly, U = W (X + d) with W = [0 -5; 5 0]: l = W is skew, so
//    f_v = 0 (a viscous law must not resist rigid rotation);
//  - at zero velocity the forces are the elastic ones (quasi-static solves are unchanged).
// A negative Viscosity stops with an error that names the entry.
#include <valsalva/structure/elastic_forces.h>

#include "../part_helpers.h"
#include "../tests.h"

using namespace dealii;
using namespace valsalva;
using namespace valsalva::structure;
using namespace valsalva::testing;

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const auto                   square = unit_square_q2();
  auto                        &part   = *square;
  const FibreField<2>          fibres(part, FibreParameters());
  const PartBoundaryConditions free;
  const MaterialMap            elastic = neo_hookean_10_kPa(0), viscous = neo_hookean_10_kPa(2.0);
  const ElasticForces<2>       elastic_forces(part, elastic, fibres, free), viscous_forces(part, viscous, fibres, free);

  // The viscous nodal forces f_v in state (d, U), and the power -f_v . U they dissipate.
  const auto viscous_part = [&](const std::string &d, const std::string &U) {
    part.set_displacement(interpolated(part, d));
    part.set_velocity(interpolated(part, U));
    auto f_e = part.make_vector(), f_v = part.make_vector();
    elastic_forces.nodal_forces(part.displacement(), part.velocity(), f_e);
    viscous_forces.nodal_forces(part.displacement(), part.velocity(), f_v);
    f_v -= f_e;
    auto U_owned = part.make_vector();
    U_owned      = part.velocity();
    return std::make_pair(f_v, -(f_v * U_owned));
  };

  {
    const auto [f_v, power] = viscous_part("0; 0", "3 * y; 0");
    out() << "simple shear: ";
    check_range("|power - 18| (erg/s)", std::abs(power - 18), 0, 1e-9);
    out() << "simple shear: ";
    check_range("|total force| (dyn)", total_force<2>(part, f_v).norm(), 0, 1e-9);
  }
  {
    const auto [f_v, power] = viscous_part("0.2 * x; -0.1 * y", "0.6 * x; -0.3 * y");
    out() << "stretching: ";
    check_range("|power - 1.56| (erg/s)", std::abs(power - 1.56), 0, 1e-9);
  }
  {
    const auto [f_v, power] = viscous_part("0.2 * x; -0.1 * y", "-5 * 0.9 * y; 5 * 1.2 * x");
    out() << "rigid spin: ";
    check_range("|f_v| (dyn)", f_v.l2_norm(), 0, 1e-7);
  }
  {
    const auto [f_v, power] = viscous_part("0.2 * x; -0.1 * y", "0; 0");
    out() << "at rest: ";
    check_range("|f_v| (dyn)", f_v.l2_norm(), 0, 1e-7);
  }

  ParameterHandler prm;
  MaterialParameters::declare_parameters(prm);
  prm.parse_input_from_string("set Viscosity = -1\n");
  MaterialParameters parsed;
  out() << "negative viscosity named: "
        << yes_no(fails_naming([&] { parsed.parse_parameters(prm, "Structure/Part leaflet/Material 0"); },
                               {"Structure/Part leaflet/Material 0/Viscosity", "-1"}))
        << std::endl;
}
