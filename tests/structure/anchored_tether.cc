// A tether restricted to boundary ids (an anchor: a leaflet held by the wall along its
// attachment in a coupled scene) acts only in the elements with a face on those ids. On the unit
// square of 4 x 4 Q1 cells (ids 0: x = 0, 2: y = 0), a rigid translation a gives the total
// tether force -kappa V_t a, where V_t is the area of the tethered elements: 1 (no ids, the
// whole part), 1/4 (id 0: one column), 7/16 (ids 0 and 2: a column and a row sharing a cell).
// Exact (Q1 reproduces the constant displacement), so the tolerance is round-off. The elastic
// force of a rigid translation is zero, so the total force is the tether's alone. A tether id
// that the mesh lacks stops with a message naming the entry.
#include <valsalva/base/units.h>
#include <valsalva/structure/elastic_forces.h>

#include "../part_helpers.h"
#include "../tests.h"

using namespace dealii;
using namespace valsalva;
using namespace valsalva::structure;
using namespace valsalva::testing;

namespace
{
  double relative_force_error(Part<2> &part, const FibreField<2> &fibres, const std::set<types::boundary_id> &ids,
                              const double tethered_area)
  {
    MaterialMap materials; // colorize also numbers the quadrants' material ids 0 to 3
    for (const types::material_id id : {0, 1, 2, 3})
      {
        Material m;
        m.isochoric = std::make_unique<IsochoricNeoHookean>(10 * units::kPa);
        materials.emplace(id, std::move(m));
      }
    PartBoundaryConditions conditions;
    conditions.tether_stiffness = 1e5;
    conditions.tether_ids       = ids;
    const ElasticForces<2> forces(part, materials, fibres, conditions);
    const Tensor<1, 2>     a({0.01, -0.02});
    part.set_displacement(rigid_translation<2>(part, a));
    auto f = part.make_vector();
    forces.nodal_forces(part.displacement(), part.velocity(), f);
    const Tensor<1, 2> expected = -conditions.tether_stiffness * tethered_area * a;
    return (total_force<2>(part, f) - expected).norm() / expected.norm();
  }
} // namespace

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  Part<2> part("square", PartDiscretisation::generated("Q1", "subdivided_hyper_rectangle", "4, 4 : 0, 0 : 1, 1 : true"),
               MPI_COMM_WORLD);
  const FibreField<2> fibres(part, FibreParameters());
  check_range("tether everywhere: |F + kappa a| / |kappa a|", relative_force_error(part, fibres, {}, 1.0), 0, 1e-12);
  check_range("anchor on id 0: |F + kappa a / 4| / |kappa a / 4|", relative_force_error(part, fibres, {0}, 0.25), 0, 1e-12);
  check_range("anchor on ids 0, 2: |F + 7 kappa a / 16| / |7 kappa a / 16|",
              relative_force_error(part, fibres, {0, 2}, 7.0 / 16), 0, 1e-12);

  PartBoundaryConditions missing;
  missing.tether_ids = {7};
  out() << "missing anchor id named: "
        << yes_no(fails_naming([&] { missing.check_against_mesh({0, 1, 2, 3}, "Structure/Part square/Boundary conditions"); },
                               {"Tether/Boundary ids", "7", "0, 1, 2, 3"}))
        << std::endl;
}
