// The idealised leaflet under the full diastolic load (80 mmHg on its aortic face; attachment,
// commissures and free edge held), the shipped prm/structure/leaflet_pressure.prm on a coarse
// P2 mesh (6 x 4 x 1 hexahedra split into tetrahedra), for the three parameter sets.
// Expected, and why:
//  - every set reaches the full load (no inverted element, Newton converges after cut-backs):
//    a hard case that must stay stable;
//  - the paper's result (Figs. of leaflet displacement and fibre strain in diastole): the
//    leaflets fixed at 4 mmHg deform least and the fresh leaflets most (max displacement
//    ordered fixed 4 < fixed 0 < fresh), and the fixed-4 leaflets have the smallest fibre
//    stretch (doc/structure.md discusses fresh against fixed-0 fibre stretch).
#include <valsalva/scene/scene.h>
#include <valsalva/scene/structure_simulation.h>

#include "../tests.h"

using namespace dealii;
using namespace valsalva;
using testing::check_range;
using testing::out;

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string                file = "leaflet.prm";
  if (testing::is_root())
    std::ofstream(file) << testing::replace(testing::shipped_scene("prm/structure/leaflet_pressure.prm", "output_leaflet"),
                                            "57 : 12, 8, 1", "57 : 6, 4, 1");
  MPI_Barrier(MPI_COMM_WORLD);
  Scene                  scene(file);
  std::ostringstream     log;
  StructureSimulation<3> simulation(scene, MPI_COMM_WORLD, log);
  simulation.run();
  std::map<std::string, StructureSimulation<3>::StepSummary> last;
  for (unsigned int r = 0; r < simulation.run_names().size(); ++r)
    {
      const auto &steps = simulation.results()[r][0];
      last[simulation.run_names()[r]] = steps.back();
      out() << simulation.run_names()[r] << ": reached full load: " << (steps.back().record.load_factor == 1.0 ? "yes" : "NO")
            << std::endl;
      std::cerr << simulation.run_names()[r] << ": " << steps.size() << " steps, max |d| " << steps.back().max_displacement
                << " cm, mean fibre stretch " << steps.back().mean_fibre_stretch << ", max "
                << steps.back().max_fibre_stretch << ", mean J " << steps.back().mean_jacobian << ", max von Mises " << steps.back().max_von_mises_kPa << " kPa"
                << std::endl;
    }
  const auto &fresh = last.at("fresh"), &fixed0 = last.at("fixed 0 mmHg"), &fixed4 = last.at("fixed 4 mmHg");
  out() << "max displacement: fixed 4 mmHg < fixed 0 mmHg < fresh: "
        << (fixed4.max_displacement < fixed0.max_displacement && fixed0.max_displacement < fresh.max_displacement ? "yes" : "NO")
        << std::endl;
  out() << "mean fibre stretch smallest for fixed 4 mmHg: "
        << (fixed4.mean_fibre_stretch < std::min(fixed0.mean_fibre_stretch, fresh.mean_fibre_stretch) ? "yes" : "NO")
        << std::endl;
}
