// The paper's wall model: Poiseuille flow between two immersed tethered walls
// (prm/benchmarks/tethered_channel_2d.prm) at the shipped h = 1/64, to t = 0.05 s. Exact: no fluid leaks
// into the pockets behind the walls and the walls do not move. Checked (tolerances from the
// resolution study in doc/tethered-channel.md, with margin):
//  - leak flux_4 / inflow below 1 %, and wall slip (largest wall velocity) below 1 % of U_max
//    (measured 0.19 % and 0.26 %; at h = 1/32 they are 4x larger);
//  - the tether holds the walls within half an Eulerian spacing (measured 0.29);
//  - the fluid conserves mass: inflow + outflows = 0 within 1e-3 of the inflow (measured 1.1e-4; Taylor-Hood with
//    grad-div conserves mass only approximately).
#include "coupled_rings.h"

using namespace valsalva::testing;

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::string scene = shipped_scene("prm/benchmarks/tethered_channel_2d.prm", "output_tethered_channel");
  scene = replace(scene, "set End time  = 0.1", "set End time  = 0.05");
  if (run_scene_reporting_status(scene, "tethered_channel.prm").status != 0)
    return 0;
  auto         c       = read_csv_columns("output_tethered_channel/timeseries.csv");
  const double inflow  = -c["flux_0"].back();
  const double spacing = summary_value("output_tethered_channel/summary.json", "eulerian_spacing");
  check_range("leak / inflow", c["flux_4"].back() / inflow, -0.01, 0.01);
  check_range("wall slip / U_max", std::max(c["lower_max_velocity"].back(), c["upper_max_velocity"].back()) / 10, 0, 0.01);
  check_range("wall displacement / spacing", std::max(max_of(c["lower_max_displacement"]), max_of(c["upper_max_displacement"])) / spacing, 0, 0.5);
  check_range("flux balance / inflow", (c["flux_0"].back() + c["flux_1"].back() + c["flux_4"].back()) / inflow, -1e-3, 1e-3);
}
