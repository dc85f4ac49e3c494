// Hard cases of the explicit coupling stay stable, and the guard stops a run that is not.
//  1. A stiff tether near the stability limit: the pressurized-ring scene's ring without
//     prestretch, shifted by 0.02 cm and tethered with kappa = 100 kPa/cm^2 at dt = 5e-4 s, i.e.
//     0.63 of IBAMR's rule of thumb kappa_max = 25 rho dx / dt^2 = 160 kPa/cm^2 (measured: 200 kPa/cm^2
//     grows unstably, 100 runs). It must run its 50 steps, never move more than half a spacing
//     per step, and be pulled back (final displacement below the initial 0.02 cm).
//  2. The same with dt three times larger: the guard must stop the run with a message that names
//     the part, the step and the time-step entry.
//  3. A strongly stretched part: the ring prestretched to twice its inner radius (hoop stretch 2)
//     runs 50 steps without inversion, its adaptive Lagrangian rule has more points per direction
//     than the unstretched ring's (the rule follows the stretch), and the enclosed area holds
//     (drift < 1 %).
#include "coupled_rings.h"

using namespace valsalva::testing;

namespace
{
  std::string tethered_ring(const std::string &time_step)
  {
    std::string scene = ring_scene("prm/benchmarks/pressurized_ring_2d.prm", "output_stability", "0.025");
    scene = with_initial_displacement(scene, "0.02; 0");
    scene = replace(scene, "set Time step = 0.0005", "set Time step = " + time_step);
    return with_tether(scene, "100");
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);

  out() << "stiff tether: ";
  if (run_scene_reporting_status(tethered_ring("0.0005"), "stability.prm").status == 0)
    {
      auto c = read_csv_columns("output_stability/timeseries.csv");
      out() << "steps: " << c["step"].size() - 1 << std::endl;
      check_range("largest step / spacing", max_of(c["ring_step_fraction"]), 0, 0.5);
      check_range("final displacement (cm)", c["ring_max_displacement"].back(), 0, 0.015);
      const double unstretched_rule = max_of(c["ring_max_points_per_direction"]);

      expect_failure("dt three times larger", tethered_ring("0.0015"),
                     {"Stability guard", "part ring", "step", "Time stepping/Time step"});

      // Hoop stretch 2 at the inner radius: r^2 = R^2 + 3 R_i^2.
      std::string stretched = ring_scene("prm/benchmarks/pressurized_ring_2d.prm", "output_stability", "0.025");
      stretched = with_initial_displacement(stretched, "(x-0.5)*(sqrt(1 + 0.0675/((x-0.5)^2+(y-0.5)^2)) - 1); "
                                                       "(y-0.5)*(sqrt(1 + 0.0675/((x-0.5)^2+(y-0.5)^2)) - 1)");
      out() << "ring stretched twice: ";
      if (run_scene_reporting_status(stretched, "stability.prm").status == 0)
        {
          auto s = read_csv_columns("output_stability/timeseries.csv");
          out() << "steps: " << s["step"].size() - 1 << std::endl;
          out() << "more Lagrangian points per direction than unstretched: "
                << (max_of(s["ring_max_points_per_direction"]) > unstretched_rule ? "yes" : "NO") << std::endl;
          check_range("relative drift of the enclosed area",
                      s["ring_enclosed_volume"].back() / s["ring_enclosed_volume"].front() - 1, -0.01, 0.01);
          check_range("largest step / spacing", max_of(s["ring_step_fraction"]), 0, 0.5);
        }
    }
}
