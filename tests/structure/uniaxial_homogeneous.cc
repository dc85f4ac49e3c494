// The homogeneous uniaxial response of the Driessen law (stress-free form, beta 1 MPa) computed
// two independent ways, for the three parameter sets, along and across the mean fibre:
//  1. the shipped finite-element scenes prm/structure/uniaxial_{along,across}_fibres.prm (a Q1
//     block on symmetry planes, a prescribed displacement on the far face, traction-free
//     lateral faces; the nominal stress is the reaction on the far face per reference area);
//  2. a direct solve of the homogeneous problem: F = diag with the given stretch along the load
//     axis, and the two lateral stretches found by Newton's method from P_ll = 0 at one point.
// Expected: the two agree within 1% (the criterion) at every load step; the FE block
// represents the homogeneous field exactly, so the difference is the solvers' tolerance.
// The along-fibre case is repeated in 2d (plane strain: F_33 = 1, one lateral stretch), which
// checks the 2d embedding of the 3d laws.
// Also Newton's quadratic convergence in the FE scenes: in the asymptotic range
// (r_k / r_0 < 1e-4, r_{k+1} / r_0 above round-off at 1e-13), r_{k+1} / r_0 <= C (r_k / r_0)^2
// with C <= 1000; a merely linear rate q would give C = q / (r_k / r_0) > 1e4 q.
#include <valsalva/base/units.h>
#include <valsalva/scene/scene.h>
#include <valsalva/scene/structure_simulation.h>
#include <valsalva/structure/material_laws.h>

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include "../tests.h"

using namespace dealii;
using namespace valsalva;
using namespace valsalva::structure;
using testing::check_range;
using testing::out;

namespace
{
  /// P_aa of the homogeneous uniaxial state with stretch lambda along axis a and P = 0 in the
  /// @p lateral directions (two in 3d; one in plane strain, where F_33 = 1).
  double direct_nominal_stress(const MaterialLaw &law, const VolumetricPenalty &penalty, const unsigned int axis,
                               const double lambda, const std::vector<unsigned int> &lateral)
  {
    const FibreFrame frame = FibreFrame::standard(); // v1 = x, v2 = y, as the scenes set
    Tensor<2, 3>     F     = unit_symmetric_tensor<3>();
    F[axis][axis]          = lambda;
    for (const unsigned int l : lateral)
      F[l][l] = 1 / std::sqrt(lambda);
    Tensor<2, 3> P, P_vol;
    Tensor<4, 3> A, A_vol;
    for (unsigned int it = 0; it < 50; ++it)
      {
        law.stress_and_tangent(F, frame, P, A);
        penalty.stress_and_tangent(F, frame, P_vol, A_vol);
        P += P_vol;
        A += A_vol;
        // Newton on g_m = P_{l_m l_m} for the lateral stretches F_{l_m l_m}.
        const unsigned int n = lateral.size();
        FullMatrix<double> J(n, n);
        Vector<double>     g(n), step(n);
        double             size = 0;
        for (unsigned int m = 0; m < n; ++m)
          {
            g(m) = P[lateral[m]][lateral[m]];
            size += std::abs(g(m));
            for (unsigned int k = 0; k < n; ++k)
              J(m, k) = A[lateral[m]][lateral[m]][lateral[k]][lateral[k]];
          }
        if (size < 1e-9 * std::abs(P[axis][axis]) + 1e-12)
          break;
        J.gauss_jordan();
        J.vmult(step, g);
        for (unsigned int m = 0; m < n; ++m)
          F[lateral[m]][lateral[m]] -= step(m);
      }
    return P[axis][axis];
  }

  double quadratic_constant(const std::vector<double> &r)
  {
    double worst = 0;
    for (unsigned int k = 0; k + 1 < r.size(); ++k)
      if (r[k] / r[0] < 1e-4 && r[k + 1] / r[0] > 1e-13)
        worst = std::max(worst, (r[k + 1] / r[0]) / std::pow(r[k] / r[0], 2));
    return worst;
  }
} // namespace

struct Case
{
  std::string               name;
  unsigned int              axis;
  unsigned int              far_face;
  std::vector<unsigned int> lateral;
  bool                      plane_strain;
};

/// Runs the scene of @p c and compares every step with the direct solve; returns the worst
/// Newton constant of its steps.
template <int dim>
double check_case(const Case &c, const std::string &file)
{
  Scene                    scene(file);
  std::ostringstream       log;
  StructureSimulation<dim> simulation(scene, MPI_COMM_WORLD, log);
  simulation.run();
  double worst_newton = 0;
  for (unsigned int r = 0; r < simulation.run_names().size(); ++r)
    {
      const std::string      &set = simulation.run_names()[r];
      const DriessenLeaflet   law(DriessenParameters::named(set), MatrixSubtraction::stress_free);
      const VolumetricPenalty penalty(1000 * units::kPa);
      double                  worst = 0;
      const auto             &steps = simulation.results()[r][0];
      for (const auto &s : steps)
        {
          const auto  &b       = s.record.boundaries.at(c.far_face);
          const double stretch = 1 + b.mean_displacement[c.axis] / b.mean_position[c.axis];
          // In 2d the reaction is per unit depth and the area a length: the same nominal stress.
          const double fe     = b.force[c.axis] / b.area;
          const double direct = direct_nominal_stress(law, penalty, c.axis, stretch, c.lateral);
          worst               = std::max(worst, std::abs(fe - direct) / std::abs(direct));
          worst_newton        = std::max(worst_newton, quadratic_constant(s.record.residual_norms));
          if (s.record.step == steps.size())
            std::cerr << file << " " << set << ": stretch " << stretch << " FE " << fe / units::kPa << " kPa, direct "
                      << direct / units::kPa << " kPa" << std::endl;
        }
      out() << c.name << " fibres" << (c.plane_strain ? " (2d, plane strain)" : "") << ", " << set << ": "
            << steps.size() << " load steps to stretch 1.3" << std::endl;
      check_range("  max relative difference FE vs direct", worst, 0, 0.01);
    }
  return worst_newton;
}

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  double                           worst_newton = 0;
  for (const Case &c : {Case{"along", 0, 1, {1, 2}, false}, Case{"across", 1, 3, {0, 2}, false},
                        Case{"along", 0, 1, {1}, true}})
    {
      const std::string name = c.name + (c.plane_strain ? "_plane_strain" : "");
      const std::string file = "uniaxial_" + name + ".prm";
      std::string text = testing::shipped_scene("prm/structure/uniaxial_" + c.name + "_fibres.prm", "output_" + name);
      if (c.plane_strain)
        {
          // The same block in 2d (plane strain, F_33 = 1): a square on the symmetry lines x = 0, y = 0.
          text = testing::replace(text, "set Dimension        = 3", "set Dimension = 2");
          text = testing::replace(text, "0, 0, 0 : 1, 1, 1 : true", "0, 0 : 1, 1 : true");
          text = testing::replace(text, "set Boundary ids        = 0, 1, 2, 4", "set Boundary ids = 0, 1, 2");
          text = testing::replace(text, "      subsection Boundary 4\n        set Type = symmetry\n      end\n", "");
          text = testing::replace(text, "0.3, free, free", "0.3, free");
        }
      if (testing::is_root())
        std::ofstream(file) << text;
      MPI_Barrier(MPI_COMM_WORLD);
      worst_newton = std::max(worst_newton, c.plane_strain ? check_case<2>(c, file) : check_case<3>(c, file));
    }
  std::cerr << "worst Newton constant " << worst_newton << std::endl;
  check_range("Newton: r_{k+1}/r_0 <= C (r_k/r_0)^2 with C", worst_newton, 0, 1000);
}
