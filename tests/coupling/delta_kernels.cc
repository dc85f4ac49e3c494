// Lattice properties of the regularized delta kernels, which their authors built them to have:
//   sum_j phi(r - j) = 1, sum_j (r - j) phi(r - j) = 0 for every shift r (all three kernels);
//   sum_j phi(r - j)^2 = C independent of r: C = 1/2 for IB_3 (Roma, Peskin and Berger 1999),
//   3/8 for IB_4 (Peskin 2002), 0.325778 for IB_6 (Bao, Kaye and Peskin 2016);
//   even symmetry phi(-r) = phi(r), continuity at the breakpoints, support 3h / 4h / 6h;
//   and IB_6 as a function of distance agrees with its six lattice weights (left and right side).
// The expected values are those analytic constants; the tolerances are round-off.
#include <valsalva/coupling/delta_kernels.h>

#include "../tests.h"

#include <cmath>

using namespace valsalva::coupling;
using valsalva::testing::out;

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::vector<std::pair<Kernel, double>> kernels = {{Kernel::ib3, 0.5}, {Kernel::ib4, 3.0 / 8}, {Kernel::ib6, 0.325778}};
  for (const auto &[kernel, squares] : kernels)
    {
      double worst_sum = 0, worst_moment = 0, worst_square = 0, worst_symmetry = 0, worst_jump = 0;
      double square_constant = 0;
      for (unsigned int k = 0; k <= 1000; ++k)
        {
          const double r = k / 1000.0;
          double       sum = 0, moment = 0, square = 0;
          for (int j = -5; j <= 5; ++j)
            {
              const double p = phi(kernel, r - j);
              sum += p;
              moment += (r - j) * p;
              square += p * p;
            }
          if (k == 0)
            square_constant = square;
          worst_sum      = std::max(worst_sum, std::abs(sum - 1));
          worst_moment   = std::max(worst_moment, std::abs(moment));
          worst_square   = std::max(worst_square, std::abs(square - square_constant));
          worst_symmetry = std::max(worst_symmetry, std::abs(phi(kernel, r * 3.1) - phi(kernel, -r * 3.1)));
        }
      for (double b = 0.5; b <= half_support(kernel) + 1e-12; b += 0.5)
        worst_jump = std::max(worst_jump, std::abs(phi(kernel, b - 1e-9) - phi(kernel, b + 1e-9)));
      out() << kernel_name(kernel) << ":\n"
            << "  partition of unity, max |sum phi - 1| < 1e-13: " << (worst_sum < 1e-13 ? "yes" : "no") << "\n"
            << "  first moment, max |sum (r-j) phi| < 1e-13: " << (worst_moment < 1e-13 ? "yes" : "no") << "\n"
            << "  sum phi^2 constant in r (spread < 1e-12): " << (worst_square < 1e-12 ? "yes" : "no")
            << ", equal to " << squares << " within 1e-6: " << (std::abs(square_constant - squares) < 1e-6 ? "yes" : "no") << "\n"
            << "  even symmetry < 1e-15: " << (worst_symmetry < 1e-15 ? "yes" : "no") << "\n"
            << "  continuous at the breakpoints (jump < 1e-7): " << (worst_jump < 1e-7 ? "yes" : "no") << "\n"
            << "  zero outside the support: " << (phi(kernel, half_support(kernel)) == 0 && phi(kernel, -half_support(kernel) - 0.1) == 0 ? "yes" : "no")
            << ", positive inside near the edge: " << (phi(kernel, half_support(kernel) - 0.2) > 0 ? "yes" : "no") << "\n";
    }

  double worst = 0;
  for (unsigned int k = 0; k <= 100; ++k)
    {
      const double r = k / 100.0;
      const auto   w = ib6_weights(r);
      // Node j+1+i (i = -3..2) is at signed distance r + i from the point.
      for (int i = -3; i <= 2; ++i)
        worst = std::max(worst, std::abs(w[i + 3] - ib6(r + i)));
    }
  out() << "IB_6 weights equal phi at the node distances on both sides (< 1e-13): " << (worst < 1e-13 ? "yes" : "no") << "\n";

  const dealii::Tensor<1, 2> x({0.3, -0.7});
  out() << "delta_h in 2d is the product of phi(x/h)/h (< 1e-14): "
        << (std::abs(delta<2>(Kernel::ib4, x, 0.5) - ib4(0.6) * ib4(-1.4) / 0.25) < 1e-14 ? "yes" : "no") << "\n";
  try
    {
      parse_kernel("Coupling/Kernel", "IB_5");
    }
  catch (const dealii::ExceptionBase &e)
    {
      std::ostringstream s;
      e.print_info(s);
      out() << "an unknown kernel names the entry and the valid kernels: "
            << (s.str().find("Coupling/Kernel") != std::string::npos && s.str().find("IB_6") != std::string::npos ? "yes" : "no")
            << "\n";
    }
}
