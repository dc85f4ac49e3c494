// The same unsteady scene on 1 and 2 MPI ranks gives the same numbers to solver tolerance:
// flow around the Schäfer-Turek cylinder at Re 20 started from rest, 20 BDF2 steps of 0.05 s.
// Expected values: the two variants of this test (.output, .mpirun=2.output) must print the same
// drag and lift coefficients to 6 significant digits (the linear solver tolerance is 1e-10
// relative); after 1 s the drag is within 2% of the steady value the same mesh gives
// (5.5902 at this resolution, steady solve), and the lift is small.
#include "../tests.h"

using namespace valsalva::testing;

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::string scene = shipped_scene("prm/benchmarks/cylinder_2d1.prm", "ranks_output");
  scene += R"(
subsection Time stepping
  set Mode      = unsteady
  set Time step = 0.05
  set End time  = 1
end
subsection Fluid
  set Grad-div stabilization = 0
  subsection Mesh
    set Global refinements = 1
  end
  subsection Linear solver
    set Tolerance = 1e-10
  end
end
subsection Output
  set Field output interval = 0
end
)";
  run_scene_reporting_status(scene, "ranks.prm");
  const double drag = summary_value("ranks_output/summary.json", "drag_coefficient");
  const double lift = summary_value("ranks_output/summary.json", "lift_coefficient");
  check_range("c_D after 1 s", drag, 5.5902 * 0.98, 5.5902 * 1.02);
  check_range("|c_L| after 1 s", std::abs(lift), 0, 0.05);
  out() << std::setprecision(6) << "c_D = " << drag << ", c_L = " << lift << std::endl;
}
