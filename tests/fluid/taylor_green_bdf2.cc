// Second order in time: the decaying Taylor-Green vortex u = (-cos x sin y, sin x cos y) F(t),
// p = -(cos 2x + cos 2y) F(t)^2 / 4, F = exp(-2 nu t), an exact solution of the Navier-Stokes
// equations (Taylor & Green 1937), on [0, 2 pi]^2 with the exact velocity on the boundary.
// Q3/Q2 on a mesh fine enough that the spatial error is far below the temporal one; halving dt
// must divide the velocity error at t = 1 by about 4 (BDF2; the first step is BDF1, which
// does not lower the global order).
#include "../tests.h"

using namespace valsalva::testing;

namespace
{
  std::string scene(const double dt)
  {
    const std::string F = "exp(-2*0.5*t)";
    std::ostringstream s;
    s << "subsection Scene\n  set Output directory = taylor_green_output\nend\n"
      << "subsection Time stepping\n  set Time step = " << dt << "\n  set End time = 1\nend\n"
      << "subsection Output\n  set Field output interval = 0\n  set Progress interval = 1000\nend\n"
      << "subsection Fluid\n  set Viscosity = 0.5\n  set Velocity degree = 3\n"
      << "  set Initial velocity = -cos(x)*sin(y); sin(x)*cos(y)\n"
      << "  subsection Linear solver\n    set Tolerance = 1e-12\n  end\n"
      << "  subsection Mesh\n    set Generator = hyper_cube\n    set Generator arguments = 0 : 6.283185307179586 : false\n"
      << "    set Global refinements = 4\n  end\n"
      << "  subsection Boundary conditions\n    set Boundary ids = 0\n    subsection Boundary 0\n"
      << "      set Type = velocity\n      set Velocity = -cos(x)*sin(y)*" << F << "; sin(x)*cos(y)*" << F
      << "\n    end\n  end\nend\n"
      << "subsection Diagnostics\n  set Exact solution = -cos(x)*sin(y)*" << F << "; sin(x)*cos(y)*" << F
      << "; -0.25*(cos(2*x)+cos(2*y))*" << F << "^2\nend\n";
    return s.str();
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::vector<double> errors;
  for (const double dt : {0.1, 0.05, 0.025})
    {
      const auto result = run_scene(scene(dt), "taylor_green.prm");
      if (result.status != 0)
        out() << "run failed: " << result.errors << std::endl;
      errors.push_back(summary_value("taylor_green_output/summary.json", "velocity_l2_error"));
      if (is_root())
        std::cerr << "dt " << dt << ": velocity error " << errors.back() << std::endl;
    }
  for (unsigned int i = 1; i < errors.size(); ++i)
    check_range("velocity error rate in dt, step " + std::to_string(i), std::log2(errors[i - 1] / errors[i]), 1.8, 2.3);
}
