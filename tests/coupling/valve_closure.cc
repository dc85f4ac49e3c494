// Hard case: valve closure under the full diastolic load. The 2D valve (prm/valve_2d.prm, as
// shipped: leaflets meshed half open) is slammed shut at t = 0 by aortic 80 mmHg against LV
// 8 mmHg and then holds the load, for 0.025 s (1000 steps), with the paper's source resistance
// and with R_src = 0 (the LV pressure imposed directly: the water hammer). Each must run its
// steps (no blow-up: the stability guard stops a run that moves a part more than half a
// spacing per step; no inverted element) and obey bounds that hold for any sound run:
//  - mass: the fluid is incompressible and its box rigid, so the inflow equals the outflow:
//    max |Q_in - Q_out| below 1e-3 of max |Q_in|;
//  - energy: the leaflets cannot store more than the pressure's work, at most
//    dp_max x (swept area <= 2 L d_max), L = 1.3 cm the leaflet length, d_max its max displacement;
//  - closing: the backflow is at most free jets through the open valve's gaps (0.66 cm between
//    the open tips, at most 0.07 cm at each hinge: g = 0.8 cm) under the largest pressure
//    difference, plus the fluid the two leaflets sweep: g sqrt(2 dp_max / rho) + 2 L v_max;
//  - sealed: once closed (0.015 s <= t <= 0.025 s; the tips meet at t = 0.012 s) the mean
//    backflow is below a tenth of the open valve's free jet g sqrt(2 dp_max / rho).
#include "coupled_rings.h"

#include <algorithm>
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
    double       max_q = 0, mass_defect = 0, backflow = 0, dp_max = 0, energy_ratio = 0, v_max = 0;
    double       closed_backflow = 0, closed_time = 0;
    for (unsigned int k = 1; k < c["time"].size(); ++k)
      {
        v_max = std::max({v_max, c["leaflet-upper_max_velocity"][k], c["leaflet-lower_max_velocity"][k]});
        if (c["time"][k] >= 0.015 - 1e-9)
          {
            closed_backflow -= c["Q_in"][k] * c["dt"][k];
            closed_time += c["dt"][k];
          }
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
    const double gap = 0.8, length = 1.3, open_jet = gap * std::sqrt(2 * dp_max);
    check_range(name + ": max backflow / (open jet + swept flow)", backflow / (open_jet + 2 * length * v_max), 0, 1);
    check_range(name + ": closed mean backflow / open jet", closed_backflow / closed_time / open_jet, -1, 0.1);
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string valve = ring_scene("prm/valve_2d.prm", "output_valve_closure", "0.025");
  closed_valve("with R_src", valve);
  closed_valve("R_src = 0", std::regex_replace(valve, std::regex("set Source resistance = [0-9.]+"), "set Source resistance = 0"));
}
