#pragma once
/**
 * Regularized delta kernels of the immersed boundary method, as functions of the distance in
 * units of the kernel width h: delta_h(x) = prod_d phi(x_d / h) / h^dim.
 *  - IB_3: Roma, Peskin and Berger (1999), support 3h;
 *  - IB_4: Peskin (2002), support 4h;
 *  - IB_6: the C^3 six-point kernel of Bao, Kaye and Peskin (2016), support 6h.
 * On a lattice each satisfies sum_j phi(r - j) = 1, sum_j (r - j) phi(r - j) = 0 and
 * sum_j phi(r - j)^2 = const (tests/coupling/delta_kernels). "variational" is not a kernel
 * function: the coupling then uses the fluid's own shape functions.
 */
#include <deal.II/base/tensor.h>

#include <array>
#include <string>

namespace valsalva::coupling
{
  enum class Kernel
  {
    variational,
    ib3,
    ib4,
    ib6
  };

  /// "variational | IB_3 | IB_4 | IB_6" (for parameter patterns).
  std::string kernel_names();
  /// Throws naming @p entry if @p name is none of kernel_names().
  Kernel      parse_kernel(const std::string &entry, const std::string &name);
  std::string kernel_name(const Kernel kernel);

  /// Half the support of phi, in units of h (0 for the variational coupling).
  double half_support(const Kernel kernel);

  double ib3(const double r);
  double ib4(const double r);
  double ib6(const double r);
  /// The six lattice weights of IB_6 for a point with r = (x_{j+1} - x_p) / h in [0, 1]:
  /// the weights of nodes j-2 ... j+3.
  std::array<double, 6> ib6_weights(const double r);

  /// phi(r) of @p kernel (not for the variational coupling).
  double phi(const Kernel kernel, const double r);

  /// delta_h(x) = prod_d phi(x_d / h) / h^dim.
  template <int dim>
  double delta(const Kernel kernel, const dealii::Tensor<1, dim> &x, const double h);
} // namespace valsalva::coupling
