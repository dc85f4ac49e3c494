// Laplace's law for the prestretched ring (prm/benchmarks/pressurized_ring_2d.prm, run to
// 0.02 s), on 1 and 2 ranks: the pressure jump between the centre and a corner agrees with the
// thick-walled Laplace law dp = mu_s [ln(R/r) - c/(2 r^2)]_{r_i}^{r_o} = 145.51 dyn/cm^2 (derived
// in the scene's header) within 1.5 % at the shipped resolution and within 1 % with the ring's
// mesh refined once more (measured: -0.07 % and -0.31 %; the tolerance covers the slow leak of
// the enclosed fluid). The ring must also stay circular (radius spread < 1 % of the radius).
// The same bound of 1 % holds for the ring refined twice and coupled at its nodes (Coupling
// points = nodes, nodes up to 0.72 spacings apart; measured -0.29 %).
#include "coupled_rings.h"

using namespace valsalva::testing;

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const double exact = 145.5128;
  for (const auto &[refinements, nodal] : {std::pair{1u, false}, std::pair{2u, false}, std::pair{2u, true}})
    {
      std::string scene = ring_scene("prm/benchmarks/pressurized_ring_2d.prm", "output_pressurized_ring", "0.02");
      scene = replace(scene, "0.15 : 0.2 : 16 : true\n      set Global refinements  = 1",
                      "0.15 : 0.2 : 16 : true\n      set Global refinements  = " + std::to_string(refinements));
      if (nodal)
        scene = replace(scene, "set Kernel                 = IB_4", "set Kernel                 = IB_4\n    set Coupling points        = nodes");
      out() << "ring mesh refined " << refinements << " time(s)" << (nodal ? ", coupled at its nodes" : "") << ": ";
      if (run_scene_reporting_status(scene, "pressurized_ring.prm").status != 0)
        continue;
      auto         c  = read_csv_columns("output_pressurized_ring/timeseries.csv");
      const double dp = c["pressure_point_0"].back() - c["pressure_point_1"].back();
      check_range("  pressure jump / Laplace's law", dp / exact, refinements == 1 ? 0.985 : 0.99, refinements == 1 ? 1.015 : 1.01);
      check_range("  radius spread / mean radius",
                  2 * (c["ring_enclosing_max_radius"].back() - c["ring_enclosing_min_radius"].back()) /
                    (c["ring_enclosing_max_radius"].back() + c["ring_enclosing_min_radius"].back()),
                  0, 0.01);
    }
}
