// Hard case: the closed 2D valve (prm/valve_2d.prm, as shipped) slammed by the full diastolic load
// at t = 0 (aortic 80 mmHg against LV 8 mmHg), for 0.01 s (400 steps), with the paper's source
// resistance and with R_src = 0 (the LV pressure imposed directly: the water hammer). Each must
// run its steps (no blow-up: the stability guard stops a run that moves a part more than half a
// spacing per step; no inverted element) and obey three bounds that hold for any sound run:
//  - mass: the fluid is incompressible and its box rigid, so the inflow equals the outflow:
//    max |Q_in - Q_out| below 1e-3 of max |Q_in|;
//  - energy: the leaflets cannot store more than the pressure's work, at most
//    dp_max x (swept area <= 2 L d_max), L = 1.3 cm the leaflet length, d_max its max displacement;
//  - leak: the closed leaflets let through less than free jets through their geometric gaps
//    (0.15 cm between the tips, at most 0.07 cm at each hinge: g = 0.3 cm in all) under the
//    largest pressure difference: max backflow < g sqrt(2 dp_max / rho) (Bernoulli).
#include "coupled_rings.h"

#include <cmath>

using namespace valsalva::testing;

namespace
{
  void closed_valve(const std::string &name, const std::string &scene)
  {
    out() << name << ": ";
    if (run_scene_reporting_status(scene, "valve_closure.prm").status != 0)
      return;
    auto         c      = read_csv_columns("output_valve_closure/timeseries.csv");
    const double mmHg   = 1333.22;
    double       max_q = 0, mass_defect = 0, backflow = 0, dp_max = 0, energy_ratio = 0;
    for (unsigned int k = 1; k < c["time"].size(); ++k)
      {
        max_q       = std::max(max_q, std::abs(c["Q_in"][k]));
        mass_defect = std::max(mass_defect, std::abs(c["Q_in"][k] - c["Q_out"][k]));
        backflow    = std::max(backflow, -c["Q_in"][k]);
        dp_max      = std::max(dp_max, (c["P_out"][k] - c["P_in"][k]) * mmHg);
      }
    for (unsigned int k = 1; k < c["time"].size(); ++k)
      {
        const double energy = c["leaflet-upper_elastic_energy"][k] + c["leaflet-lower_elastic_energy"][k];
        const double swept  = 2 * 1.3 * std::max(c["leaflet-upper_max_displacement"][k], c["leaflet-lower_max_displacement"][k]);
        if (swept > 0)
          energy_ratio = std::max(energy_ratio, energy / (dp_max * swept));
      }
    out() << "steps: " << c["step"].size() - 1 << std::endl;
    check_range(name + ": max |Q_in - Q_out| / max |Q_in|", mass_defect / max_q, 0, 1e-3);
    check_range(name + ": leaflet energy / (dp_max x swept area)", energy_ratio, 0, 1);
    check_range(name + ": max backflow / Bernoulli jet through the gaps", backflow / (0.3 * std::sqrt(2 * dp_max)), 0, 1);
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string valve = ring_scene("prm/valve_2d.prm", "output_valve_closure", "0.01");
  closed_valve("with R_src", valve);
  closed_valve("R_src = 0", std::regex_replace(valve, std::regex("set Source resistance = [0-9.]+"), "set Source resistance = 0"));
}
