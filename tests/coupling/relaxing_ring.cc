// The relaxing elastic ring (prm/benchmarks/relaxing_ring_2d.prm, run to 0.15 s): a prestretched
// neo-Hookean ring released from an elliptical shape in a closed box. Expected, from physics:
//  - the fluid trapped inside is incompressible, so the enclosed area keeps its initial value
//    (exact: 0 drift; tolerance 0.5 % over 0.15 s, measured -0.15 % at h = 1/64 with IB_4);
//  - the equilibrium is the circle of that area: the spread of the inner boundary's radius
//    about its centroid falls below 10 % of its initial value (0.069 cm), and the mean radius
//    is sqrt(A / pi) within 2 %;
//  - the elastic energy falls to that of the prestretched circle, int mu_s/2 (l^2 + l^-2 - 2) dA
//    with hoop stretch l = sqrt(1 + c/R^2), = 3.4071 dyn cm/cm (quadrature of the analytic
//    integrand), within 3 % (the slow leak lowers it a little);
//  - every step, spreading keeps the total force (relative defect < 1e-10) and is the adjoint of
//    interpolation (relative defect < 1e-12): properties of the discrete operators.
#include "coupled_rings.h"

using namespace valsalva::testing;

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const auto result = run_scene_reporting_status(
    ring_scene("prm/benchmarks/relaxing_ring_2d.prm", "output_relaxing_ring", "0.15"), "relaxing_ring.prm");
  if (result.status != 0)
    return 0;
  auto         c   = read_csv_columns("output_relaxing_ring/timeseries.csv");
  const double a0  = c["ring_enclosed_volume"].front(), a = c["ring_enclosed_volume"].back();
  const double lo0 = c["ring_enclosing_min_radius"].front(), hi0 = c["ring_enclosing_max_radius"].front();
  const double lo  = c["ring_enclosing_min_radius"].back(), hi = c["ring_enclosing_max_radius"].back();
  out() << "steps: " << c["step"].size() - 1 << std::endl;
  check_range("relative drift of the enclosed area over 0.15 s", (a - a0) / a0, -0.005, 0.005);
  check_range("radius spread (max - min) relative to the initial spread", (hi - lo) / (hi0 - lo0), 0, 0.1);
  check_range("mean radius / sqrt(A / pi)", 0.5 * (lo + hi) / std::sqrt(a / M_PI), 0.98, 1.02);
  check_range("elastic energy at the end / that of the prestretched circle", c["ring_elastic_energy"].back() / 3.4071, 0.97, 1.03);
  check_range("largest spread-force defect", max_of(c["ring_spread_force_defect"]), 0, 1e-10);
  check_range("largest adjointness defect", max_of(c["ring_adjoint_defect"]), 0, 1e-12);
}
