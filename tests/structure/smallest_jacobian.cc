// ElasticForces::smallest_jacobian(), the column <part>_smallest_J of coupled runs: the smallest
// det F at the part's quadrature points (the Gauss points and the volumetric penalty's reduced
// points) in the last force evaluation, over all ranks. On the unit
// square (4 x 4 Q2 cells, QGauss(3), neo-Hookean), with displacements that Q2 reproduces
// exactly, the expected values are the closed forms of det F at the Gauss points:
//  - uniform stretch d = (0.2 x, -0.1 y): J = 1.2 * 0.9 = 1.08 everywhere;
//  - d = (-0.4 x^2, 0): J = 1 - 0.8 x, smallest at the largest Gauss abscissa,
//    x = 0.75 + 0.25 (1 + sqrt(3/5)) / 2, so J = 0.2225403 (not the field's 0.2 at x = 1: the
//    value is where the forces are evaluated);
//  - an inverted state d = (-1.5 x, 0): J = -0.5; the force evaluation stops with an error
//    that names an inverted element (the run's guard reports it), and the smallest J is still
//    that of the state;
//  - with a volumetric penalty, whose reduced rule QGauss(2) has points of its own:
//    d = (0, e (x - x1)^2 y) gives J = 1 + e (x - x1)^2, smallest at x = x1. With x1 the first
//    cell's reduced abscissa 0.25 (1 - 1/sqrt(3)) / 2 the smallest J is 1 exactly, there; the
//    Gauss points alone would give 1 + e (x1 - 0.25 (1 - sqrt(3/5)) / 2)^2 = 1.00608 (e = 10).
#include <valsalva/structure/elastic_forces.h>
#include <valsalva/structure/material_laws.h>

#include <iomanip>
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
  const auto                   square = unit_square_q2();
  auto                        &part   = *square;
  const FibreField<2>          fibres(part, FibreParameters());
  const PartBoundaryConditions free;
  const MaterialMap            materials = neo_hookean_10_kPa();
  const ElasticForces<2>       forces(part, materials, fibres, free);

  std::string error;
  const auto  smallest_J_of = [&](const ElasticForces<2> &of, const std::string &expressions) {
    part.set_displacement(interpolated(part, expressions));
    auto force = part.make_vector();
    try
      {
        of.nodal_forces(part.displacement(), part.velocity(), force);
      }
    catch (const ExceptionBase &e)
      {
        error = e.what();
      }
    return of.smallest_jacobian();
  };
  const auto smallest_J = [&](const std::string &expressions) { return smallest_J_of(forces, expressions); };
  out() << "uniform stretch: ";
  check_range("|J - 1.08|", std::abs(smallest_J("0.2 * x; -0.1 * y") - 1.08), 0, 1e-12);
  const double x_last = 0.75 + 0.25 * (1 + std::sqrt(0.6)) / 2;
  out() << "J = 1 - 0.8 x: ";
  check_range("|J - (1 - 0.8 x) at the last Gauss point|", std::abs(smallest_J("-0.4 * x * x; 0") - (1 - 0.8 * x_last)), 0, 1e-12);
  out() << "inverted: ";
  check_range("|J + 0.5|", std::abs(smallest_J("-1.5 * x; 0") + 0.5), 0, 1e-12);
  out() << "inverted: the force evaluation names an inverted element: "
        << (error.find("inverted") != std::string::npos ? "yes" : "no") << "\n";

  MaterialMap penalised = neo_hookean_10_kPa();
  penalised.at(0).volumetric = std::make_unique<VolumetricPenalty>(1000 * units::kPa);
  const ElasticForces<2> penalised_forces(part, penalised, fibres, free);
  const double           x1 = 0.25 * (1 - 1 / std::sqrt(3.0)) / 2;
  std::ostringstream x_minus_x1;
  x_minus_x1 << std::setprecision(17) << "(x - " << x1 << ")";
  const double J = smallest_J_of(penalised_forces, "0; 10 * " + x_minus_x1.str() + " * " + x_minus_x1.str() + " * y");
  out() << "J = 1 + 10 (x - x1)^2, x1 a reduced point: ";
  check_range("|J - 1|", std::abs(J - 1), 0, 1e-12);
}
