// Bad input to a coupled scene gets a clear error that names the entry (or the part) and what
// would be valid; each case alters the shipped pressurized-ring scene in one place.
#include "coupled_rings.h"

using namespace valsalva::testing;

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string scene = ring_scene("prm/benchmarks/pressurized_ring_2d.prm", "output_bad_coupling", "0.001");
  const std::string effects = "set Effects          = fluid, structure, coupling";
  expect_failure("fluid and structure without coupling", replace(scene, effects, "set Effects = fluid, structure"),
                 {"Scene/Effects", "coupling"});
  expect_failure("coupling without structure", replace(scene, effects, "set Effects = fluid, coupling"),
                 {"Scene/Effects", "needs both"});
  expect_failure("steady coupled scene", replace(scene, "set Mode      = unsteady", "set Mode      = steady"),
                 {"Time stepping/Mode", "unsteady"});
  expect_failure("unknown kernel", replace(scene, "set Kernel                 = IB_4", "set Kernel                 = IB_5"),
                 {"Kernel", "IB_5"});
  expect_failure("a constrained boundary in a coupled scene",
                 replace(scene, "    set Material ids = 0",
                         "    subsection Boundary conditions\n      set Boundary ids = 0\n      subsection Boundary 0\n"
                         "        set Type = fixed\n      end\n    end\n    set Material ids = 0"),
                 {"Structure/Part ring/Boundary conditions/Boundary 0/Type", "fixed", "Tether"});
  expect_failure("an enclosing id the part lacks", replace(scene, "set Enclosing boundary ids = 0", "set Enclosing boundary ids = 7"),
                 {"Coupling/Part ring/Enclosing boundary ids", "7", "0, 1"});
  expect_failure("a part outside the fluid", with_initial_displacement(scene, "2; 0"),
                 {"Part ring", "outside the fluid domain"});
  expect_failure("a non-positive point density",
                 replace(scene, "set Kernel                 = IB_4", "set Kernel                 = IB_4\n    set Point density = 0"),
                 {"Coupling/Part ring/Point density"});
}
