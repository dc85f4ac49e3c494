// Cost of the Lagrangian force assembly (ElasticForces::nodal_forces: -int P : grad phi with the
// Driessen law, fibres, volumetric penalty at reduced quadrature) per DoF, for the idealised
// leaflet as Q1 hexahedra and as P2 tetrahedra at two quadrature orders, at a deformed state.
// Reference in the same run: deal.II's VectorTools::create_right_hand_side on the same mesh,
// element and quadrature (the floor of one pass over the quadrature points).
//
//   make bench_force_assembly && bench/cpp/bench_force_assembly   (from build/)
#include <valsalva/base/units.h>
#include <valsalva/structure/elastic_forces.h>

#include <deal.II/base/function.h>
#include <deal.II/base/function_parser.h>
#include <deal.II/base/timer.h>
#include <deal.II/numerics/vector_tools.h>

#include <iomanip>
#include <iostream>

using namespace dealii;
using namespace valsalva::structure;

namespace
{
  template <typename F>
  double best_of(const unsigned int repeats, F &&f)
  {
    double best = 1e300;
    for (unsigned int i = 0; i < repeats; ++i)
      {
        Timer timer;
        f();
        best = std::min(best, timer.wall_time());
      }
    return best;
  }
} // namespace

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::cout << "| element | quadrature points per direction | cells | DoFs | force assembly (ms) | per DoF (us) | "
               "deal.II create_right_hand_side (ms) | ratio |\n|---|---|---|---|---|---|---|---|\n";
  struct Case
  {
    std::string  element, cells;
    unsigned int points;
  };
  for (const Case &c : {Case{"Q1", "24, 16, 2", 2}, Case{"Q1", "24, 16, 2", 3}, Case{"P2", "12, 8, 1", 3},
                        Case{"P2", "12, 8, 1", 4}})
    {
      PartDiscretisation d =
        PartDiscretisation::generated(c.element, "idealised_leaflet", "1.2 : 1.4 : 0.25 : 0.05 : 57 : " + c.cells);
      d.quadrature_points = c.points;
      Part<3>         part("leaflet", d, MPI_COMM_WORLD);
      const FibreParameters fp = FibreParameters::idealised_leaflet();
      const FibreField<3> fibres(part, fp);
      MaterialMap         materials;
      Material            m;
      m.isochoric  = std::make_unique<DriessenLeaflet>(DriessenParameters::named("fresh"), MatrixSubtraction::stress_free);
      m.volumetric = std::make_unique<VolumetricPenalty>(1000 * valsalva::units::kPa);
      materials.emplace(0, std::move(m));
      const PartBoundaryConditions conditions;
      const ElasticForces<3>       forces(part, materials, fibres, conditions);

      // A smooth deformed state (about 10% strain) so that the fibres are in tension.
      auto d_vector = part.make_vector();
      FunctionParser<3> deformation(3);
      deformation.initialize("x,y,z", "0.1*x + 0.02*y*y; 0.1*y; -0.05*z + 0.03*x*y", {});
      VectorTools::interpolate(part.mapping(), part.dof_handler(), deformation, d_vector);
      part.set_displacement(d_vector);
      auto         f      = part.make_vector();
      const double t_force = best_of(3, [&] { forces.nodal_forces(part.displacement(), part.velocity(), f); });

      Vector<double>                 rhs(part.n_dofs());
      Functions::ConstantFunction<3> one(1.0, 3);
      const double t_rhs = best_of(3, [&] {
        VectorTools::create_right_hand_side(part.mapping(), part.dof_handler(), part.quadrature(), one, rhs);
      });
      std::cout << "| " << c.element << " | " << c.points << " | " << part.triangulation().n_active_cells() << " | "
                << part.n_dofs() << " | " << std::fixed << std::setprecision(1) << 1e3 * t_force << " | "
                << std::setprecision(2) << 1e6 * t_force / part.n_dofs() << " | " << std::setprecision(1) << 1e3 * t_rhs
                << " | " << std::setprecision(1) << t_force / t_rhs << " |" << std::endl;
    }
}
