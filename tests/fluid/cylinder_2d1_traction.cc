// Schäfer & Turek (1996), benchmark 2D-1 (steady, Re 20) with the forces from the surface
// traction (Diagnostics/Force evaluation = surface traction) instead of the volume form: the
// shipped scene prm/benchmarks/cylinder_2d1.prm with Q3/Q2 on 3 refinements. Expected values:
// the published reference intervals (c_D 5.57-5.59, c_L 0.0104-0.0110;
// ../shared/reference/benchmarks.md), and agreement with the volume form on the same solution
// (a second run): two independent evaluations of one force must agree to 1e-5 relative in c_D
// and 1e-4 relative in c_L (5e-5 and 1e-6), well inside the intervals' widths. Both are then
// within those bounds of the literature values 5.57953523 and 0.010618948 (John and Matthies
// 2001), which the volume form meets to 1e-6.
#include "../tests.h"

int main(int argc, char **argv)
{
  using namespace valsalva::testing;
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::string scene = shipped_scene("prm/benchmarks/cylinder_2d1.prm", "volume_output");
  scene             = replace(scene, "set Velocity degree = 2", "set Velocity degree = 3");
  scene             = replace(scene, "set Global refinements  = 4", "set Global refinements  = 3");
  run_scene_reporting_status(scene, "volume.prm");
  const std::string traction_scene =
    replace(replace(scene, "volume_output", "traction_output"), "subsection Diagnostics\n",
            "subsection Diagnostics\n  set Force evaluation = surface traction\n");
  run_scene_reporting_status(traction_scene, "traction.prm");

  const double drag        = summary_value("traction_output/summary.json", "drag_coefficient");
  const double lift        = summary_value("traction_output/summary.json", "lift_coefficient");
  const double volume_drag = summary_value("volume_output/summary.json", "drag_coefficient");
  const double volume_lift = summary_value("volume_output/summary.json", "lift_coefficient");
  check_range("traction c_D", drag, 5.57, 5.59);
  check_range("traction c_L", lift, 0.0104, 0.0110);
  check_range("traction c_D - volume c_D", drag - volume_drag, -5e-5, 5e-5);
  check_range("traction c_L - volume c_L", lift - volume_lift, -1e-6, 1e-6);
}
