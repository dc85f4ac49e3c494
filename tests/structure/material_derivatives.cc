// Every material law: P = dW/dF and A = dP/dF against central finite differences at random
// deformation gradients (relative error below 1e-6), objectivity P(QF) = Q P(F) for random
// rotations, and the stress and the energy at F = I. Expected values: for the derivatives and objectivity,
// properties any hyperelastic law must have; at F = I, zero for the stress-free laws and, for
// the paper's Driessen form, the analytic P(I) = -c1 sum_i phi_i (e_i (x) e_i - I/3) derived in
// doc/structure.md (the -c1/2 (I4bar - 1) term has the derivative -c1/2 at I4bar = 1); W(I) = 0
// for every law (each term is written to vanish at rest; to round-off, below 1e-9 kPa).
#include <valsalva/base/units.h>
#include <valsalva/structure/material_laws.h>

#include <deal.II/base/numbers.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/physics/transformations.h>

#include "../tests.h"

#include <memory>
#include <random>

using namespace dealii;
using namespace valsalva::structure;
using valsalva::testing::out;

namespace
{
  std::mt19937 generator(2026);

  Tensor<2, 3> random_F(const double amplitude)
  {
    std::uniform_real_distribution<double> u(-amplitude, amplitude);
    for (;;)
      {
        Tensor<2, 3> F = unit_symmetric_tensor<3>();
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            F[i][j] += u(generator);
        if (determinant(F) > 0.5)
          return F;
      }
  }

  Tensor<2, 3> random_rotation()
  {
    std::uniform_real_distribution<double> u(-1, 1);
    Tensor<1, 3>                           axis({u(generator), u(generator), 1.0});
    return Physics::Transformations::Rotations::rotation_matrix_3d(axis / axis.norm(), numbers::PI * u(generator));
  }

  FibreFrame random_frame()
  {
    const Tensor<2, 3> Q = random_rotation();
    const FibreFrame   s = FibreFrame::standard();
    return {Q * s.v1, Q * s.v2, Q * s.v3};
  }

  void check(const std::string &name, const MaterialLaw &law)
  {
    double worst_stress = 0, worst_tangent = 0, worst_objectivity = 0;
    for (unsigned int sample = 0; sample < 20; ++sample)
      {
        const Tensor<2, 3> F     = random_F(sample < 10 ? 0.15 : 0.35);
        const FibreFrame   frame = random_frame();
        Tensor<2, 3>       P;
        Tensor<4, 3>       A;
        law.stress_and_tangent(F, frame, P, A);
        const double h = 1e-6;
        Tensor<2, 3> P_fd;
        Tensor<4, 3> A_fd;
        for (unsigned int k = 0; k < 3; ++k)
          for (unsigned int L = 0; L < 3; ++L)
            {
              Tensor<2, 3> Fp = F, Fm = F;
              Fp[k][L] += h;
              Fm[k][L] -= h;
              P_fd[k][L]               = (law.energy(Fp, frame) - law.energy(Fm, frame)) / (2 * h);
              const Tensor<2, 3> dP    = (law.stress(Fp, frame) - law.stress(Fm, frame)) / (2 * h);
              for (unsigned int i = 0; i < 3; ++i)
                for (unsigned int J = 0; J < 3; ++J)
                  A_fd[i][J][k][L] = dP[i][J];
            }
        worst_stress  = std::max(worst_stress, (P - P_fd).norm() / P.norm());
        worst_tangent = std::max(worst_tangent, (A - A_fd).norm() / A.norm());
        if ((P - law.stress(F, frame)).norm() > 1e-12 * P.norm())
          out() << name << ": stress() and stress_and_tangent() differ" << std::endl;
        const Tensor<2, 3> Q = random_rotation();
        worst_objectivity    = std::max(worst_objectivity, (law.stress(Q * F, frame) - Q * P).norm() / P.norm());
      }
    out() << name << ": P = dW/dF, relative error below 1e-6: " << (worst_stress < 1e-6 ? "yes" : "no") << std::endl;
    out() << name << ": A = dP/dF, relative error below 1e-6: " << (worst_tangent < 1e-6 ? "yes" : "no") << std::endl;
    out() << name << ": P(QF) = Q P(F) to 1e-12: " << (worst_objectivity < 1e-12 ? "yes" : "no") << std::endl;
    std::cout << name << ": errors " << worst_stress << " " << worst_tangent << " " << worst_objectivity << std::endl;
  }
} // namespace

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  using valsalva::units::kPa;
  check("neo-Hookean c = 100 kPa", IsochoricNeoHookean(100 * kPa));
  check("volumetric penalty beta = 1 MPa", VolumetricPenalty(1000 * kPa));
  for (const auto &set : DriessenParameters::set_names())
    for (const auto form : {MatrixSubtraction::paper, MatrixSubtraction::stress_free})
      check("Driessen " + set + (form == MatrixSubtraction::paper ? ", paper form" : ", stress-free form"),
            DriessenLeaflet(DriessenParameters::named(set), form));

  // The discrete fibre distribution: 41 angles, fractions summing to 0.5, symmetric.
  const DriessenLeaflet fresh(DriessenParameters::named("fresh"), MatrixSubtraction::paper);
  double                sum = 0;
  for (const double phi : fresh.volume_fractions())
    sum += phi;
  out() << "fibre angles: " << fresh.fibre_angles().size() << ", from "
        << std::lround(fresh.fibre_angles().front() * 180 / numbers::PI) << " to "
        << std::lround(fresh.fibre_angles().back() * 180 / numbers::PI) << " degrees; volume fractions sum to 0.5: "
        << (std::abs(sum - 0.5) < 1e-14 ? "yes" : "no") << std::endl;

  // Stress at F = I.
  const Tensor<2, 3> I     = unit_symmetric_tensor<3>();
  const FibreFrame   frame = FibreFrame::standard();
  for (const auto &set : DriessenParameters::set_names())
    {
      const DriessenParameters p = DriessenParameters::named(set);
      const DriessenLeaflet    paper(p, MatrixSubtraction::paper), stress_free(p, MatrixSubtraction::stress_free);
      Tensor<2, 3>             expected;
      for (unsigned int i = 0; i < paper.fibre_angles().size(); ++i)
        {
          const double       g = paper.fibre_angles()[i];
          const Tensor<1, 3> e({std::cos(g), std::sin(g), 0.0});
          expected -= p.c1 * paper.volume_fractions()[i] * (outer_product(e, e) - I / 3.0);
        }
      const Tensor<2, 3> P = paper.stress(I, frame);
      out() << std::fixed << std::setprecision(3) << set << ", paper form: P(I) = diag(" << P[0][0] / kPa << ", "
            << P[1][1] / kPa << ", " << P[2][2] / kPa << ") kPa; equals -c1 sum phi_i (e_i e_i - I/3) to 1e-12: "
            << ((P - expected).norm() < 1e-12 * expected.norm() ? "yes" : "no") << std::endl;
      out() << set << ", stress-free form: |P(I)| < 1e-9 kPa: "
            << (stress_free.stress(I, frame).norm() < 1e-9 * kPa ? "yes" : "no") << std::endl;
      // Every term of the energy vanishes at rest (the fibre term less its value at I4 = 1).
      out() << set << ", both forms: |W(I)| < 1e-9 kPa: "
            << (std::abs(paper.energy(I, frame)) < 1e-9 * kPa && std::abs(stress_free.energy(I, frame)) < 1e-9 * kPa ? "yes" :
                                                                                                                "no")
            << std::endl;
    }
  out() << "neo-Hookean and volumetric penalty: P(I) = 0: "
        << (IsochoricNeoHookean(1).stress(I, frame).norm() < 1e-14 && VolumetricPenalty(1).stress(I, frame).norm() < 1e-14 ?
              "yes" :
              "no")
        << std::endl;
}
