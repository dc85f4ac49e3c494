// Convergence of the steady Navier-Stokes solver to Kovasznay's exact solution (Kovasznay 1948;
// ../shared/reference/benchmarks.md) at Re = 40 on [-0.5, 1.5] x [0, 2], in 2d, and in 3d as the
// same flow extruded in z (w = 0, an exact 3d solution too). Expected: Taylor-Hood Q(k+1)/Q(k)
// converges in L2 as h^(k+2) for the velocity and h^(k+1) for the pressure (for Q2/Q1: 3 and 2,
// deal.II step-56's table). The test prints whether each observed rate lies in a band around
// the theoretical one.
#include "../tests.h"

#include <deal.II/base/numbers.h>

#include <vector>

using namespace valsalva::testing;

namespace
{
  const double reynolds = 40;
  const double lambda   = reynolds / 2 - std::sqrt(reynolds * reynolds / 4 + 4 * dealii::numbers::PI * dealii::numbers::PI);

  std::string kovasznay_scene(const unsigned int dim, const unsigned int degree, const unsigned int refinements)
  {
    std::ostringstream l;
    l << std::setprecision(17) << lambda;
    const std::string L = l.str();
    const std::string u = "1 - exp(" + L + "*x)*cos(2*pi*y)";
    const std::string v = "(" + L + ")/(2*pi)*exp(" + L + "*x)*sin(2*pi*y)";
    const std::string p = "0.5*(1 - exp(2*" + L + "*x))";
    const std::string velocity = dim == 2 ? u + "; " + v : u + "; " + v + "; 0";
    std::ostringstream s;
    s << "subsection Scene\n  set Dimension = " << dim << "\n  set Output directory = kovasznay_output\nend\n"
      << "subsection Time stepping\n  set Mode = steady\nend\n"
      << "subsection Fluid\n  set Density = 1\n  set Viscosity = " << 1.0 / reynolds << "\n"
      << "  set Velocity degree = " << degree << "\n"
      << "  subsection Mesh\n    set Generator = subdivided_hyper_rectangle\n"
      << "    set Generator arguments = " << (dim == 2 ? "1, 1 : -0.5, 0 : 1.5, 2 : false" : "4, 4, 1 : -0.5, 0, 0 : 1.5, 2, 0.25 : false")
      << "\n    set Global refinements = " << refinements << "\n  end\n"
      << "  subsection Linear solver\n    set Velocity block solver = " << (dim == 2 ? "direct" : "amg") << "\n  end\n"
      << "  subsection Boundary conditions\n    set Boundary ids = 0\n    subsection Boundary 0\n"
      << "      set Type = velocity\n      set Velocity = " << velocity << "\n    end\n  end\nend\n"
      << "subsection Output\n  set Field output interval = 0\nend\n"
      << "subsection Diagnostics\n  set Exact solution = " << velocity << "; " << p << "\nend\n";
    return s.str();
  }

  void study(const unsigned int dim, const unsigned int degree, const std::vector<unsigned int> &refinements)
  {
    out() << dim << "d, Q" << degree << "/Q" << degree - 1 << ":" << std::endl;
    std::vector<double> u_errors, p_errors;
    for (const auto r : refinements)
      {
        const auto result = run_scene(kovasznay_scene(dim, degree, r), "kovasznay.prm");
        if (result.status != 0)
          out() << "run failed: " << result.errors << std::endl;
        u_errors.push_back(summary_value("kovasznay_output/summary.json", "velocity_l2_error"));
        p_errors.push_back(summary_value("kovasznay_output/summary.json", "pressure_l2_error"));
        if (is_root())
          std::cerr << dim << "d Q" << degree << " refinement " << r << ": velocity error " << u_errors.back()
                    << ", pressure error " << p_errors.back() << std::endl;
      }
    for (unsigned int i = 1; i < refinements.size(); ++i)
      {
        const std::string step = "refinement " + std::to_string(refinements[i - 1]) + "->" + std::to_string(refinements[i]);
        check_range("  velocity L2 rate, " + step, std::log2(u_errors[i - 1] / u_errors[i]), degree + 1 - 0.25, degree + 1 + 0.35);
        check_range("  pressure L2 rate, " + step, std::log2(p_errors[i - 1] / p_errors[i]), degree - 0.25, degree + 0.75);
      }
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  study(2, 2, {3, 4, 5});
  study(2, 3, {3, 4, 5});
  study(3, 2, {1, 2});
}
