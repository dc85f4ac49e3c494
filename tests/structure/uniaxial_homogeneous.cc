// The homogeneous uniaxial response of the Driessen law (stress-free form, beta 1 MPa) computed
// two independent ways, for the three parameter sets, along and across the mean fibre:
//  1. the shipped finite-element scenes prm/structure/uniaxial_{along,across}_fibres.prm (a Q1
//     block on symmetry planes, a prescribed displacement on the far face, traction-free
//     lateral faces; the nominal stress is the reaction on the far face per reference area);
//  2. a direct solve of the homogeneous problem: F = diag with the given stretch along the load
//     axis, and the two lateral stretches found by Newton's method from P_ll = 0 at one point.
// Expected: the two agree within 1% (the criterion) at every load step; the FE block
// represents the homogeneous field exactly, so the difference is the solvers' tolerance.
// Also Newton's quadratic convergence in the FE scenes: in the asymptotic range
// (r_k / r_0 < 1e-4, r_{k+1} / r_0 above round-off at 1e-13), r_{k+1} / r_0 <= C (r_k / r_0)^2
// with C <= 1000; a merely linear rate q would give C = q / (r_k / r_0) > 1e4 q.
#include <valsalva/base/units.h>
#include <valsalva/scene/scene.h>
#include <valsalva/scene/structure_simulation.h>
#include <valsalva/structure/material_laws.h>

#include "../tests.h"

using namespace dealii;
using namespace valsalva;
using namespace valsalva::structure;
using testing::check_range;
using testing::out;

namespace
{
  /// P_aa of the homogeneous uniaxial state with stretch lambda along axis a (lateral P = 0).
  double direct_nominal_stress(const MaterialLaw &law, const VolumetricPenalty &penalty, const unsigned int axis,
                               const double lambda)
  {
    const FibreFrame   frame = FibreFrame::standard(); // v1 = x, v2 = y, as the scenes set
    const unsigned int l[2]  = {(axis + 1) % 3, (axis + 2) % 3};
    Tensor<2, 3>       F;
    F[axis][axis] = lambda;
    F[l[0]][l[0]] = F[l[1]][l[1]] = 1 / std::sqrt(lambda);
    Tensor<2, 3> P, P_vol;
    Tensor<4, 3> A, A_vol;
    for (unsigned int it = 0; it < 50; ++it)
      {
        law.stress_and_tangent(F, frame, P, A);
        penalty.stress_and_tangent(F, frame, P_vol, A_vol);
        P += P_vol;
        A += A_vol;
        const double g0 = P[l[0]][l[0]], g1 = P[l[1]][l[1]];
        if (std::abs(g0) + std::abs(g1) < 1e-9 * std::abs(P[axis][axis]) + 1e-12)
          break;
        const double a = A[l[0]][l[0]][l[0]][l[0]], b = A[l[0]][l[0]][l[1]][l[1]];
        const double c = A[l[1]][l[1]][l[0]][l[0]], d = A[l[1]][l[1]][l[1]][l[1]];
        const double det = a * d - b * c;
        F[l[0]][l[0]] -= (d * g0 - b * g1) / det;
        F[l[1]][l[1]] -= (-c * g0 + a * g1) / det;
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

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  struct Case
  {
    std::string  name;
    unsigned int axis;
    unsigned int far_face;
  };
  double worst_newton = 0;
  for (const Case &c : {Case{"along", 0, 1}, Case{"across", 1, 3}})
    {
      const std::string file = "uniaxial_" + c.name + ".prm";
      if (testing::is_root())
        std::ofstream(file) << testing::shipped_scene("prm/structure/uniaxial_" + c.name + "_fibres.prm", "output_" + c.name);
      MPI_Barrier(MPI_COMM_WORLD);
      Scene                  scene(file);
      std::ostringstream     log;
      StructureSimulation<3> simulation(scene, MPI_COMM_WORLD, log);
      simulation.run();
      for (unsigned int r = 0; r < simulation.run_names().size(); ++r)
        {
          const std::string       &set = simulation.run_names()[r];
          const DriessenLeaflet    law(DriessenParameters::named(set), MatrixSubtraction::stress_free);
          const VolumetricPenalty  penalty(1000 * units::kPa);
          double                   worst = 0;
          const auto              &steps = simulation.results()[r][0];
          for (const auto &s : steps)
            {
              const auto  &b       = s.record.boundaries.at(c.far_face);
              const double stretch = 1 + b.mean_displacement[c.axis] / b.mean_position[c.axis];
              const double fe      = b.force[c.axis] / b.area;
              const double direct  = direct_nominal_stress(law, penalty, c.axis, stretch);
              worst                = std::max(worst, std::abs(fe - direct) / std::abs(direct));
              worst_newton         = std::max(worst_newton, quadratic_constant(s.record.residual_norms));
              if (s.record.step == steps.size())
                std::cerr << c.name << " " << set << ": stretch " << stretch << " FE " << fe / units::kPa
                          << " kPa, direct " << direct / units::kPa << " kPa" << std::endl;
            }
          out() << c.name << " fibres, " << set << ": " << steps.size() << " load steps to stretch 1.3" << std::endl;
          check_range("  max relative difference FE vs direct", worst, 0, 0.01);
        }
    }
  std::cerr << "worst Newton constant " << worst_newton << std::endl;
  check_range("Newton: r_{k+1}/r_0 <= C (r_k/r_0)^2 with C", worst_newton, 0, 1000);
}
