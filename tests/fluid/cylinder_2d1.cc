// Schäfer & Turek (1996), benchmark 2D-1 (steady flow around a cylinder, Re 20), run from the
// shipped scene prm/benchmarks/cylinder_2d1.prm. Expected values: the published reference
// intervals (c_D 5.57-5.59, c_L 0.0104-0.0110, Δp 0.1172-0.1176; ../shared/reference/benchmarks.md).
// The rounded coefficients on the last line are printed so that a change in the discretisation
// shows up; they lie inside the published intervals checked above. The .mpirun=2 variant runs
// the steady Newton solve on two ranks and must give the same rounded numbers (the same
// discrete problem, solved to 1e-10; a steady solve on two ranks used to fail, doc/fluid.md).
#include "../tests.h"

int main(int argc, char **argv)
{
  using namespace valsalva::testing;
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  run_scene_reporting_status(shipped_scene("prm/benchmarks/cylinder_2d1.prm", "cylinder_2d1_output"), "cylinder_2d1.prm");
  const std::string summary = "cylinder_2d1_output/summary.json";
  const double      drag    = summary_value(summary, "drag_coefficient");
  const double      lift    = summary_value(summary, "lift_coefficient");
  const double      dp      = summary_value(summary, "pressure_difference");
  check_range("c_D", drag, 5.57, 5.59);
  check_range("c_L", lift, 0.0104, 0.0110);
  check_range("delta p", dp, 0.1172, 0.1176);
  out() << std::setprecision(5) << "c_D = " << drag << ", c_L = " << lift << ", delta p = " << dp << std::endl;
}
