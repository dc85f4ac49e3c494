// Bad input in the Structure section stops the run with a clear message and exit status 1, never
// a crash or a hang. Expected: for each case the message names the entry (with its section) and
// the offending value, or says what is wrong; the checks look for those words.
// The base scene is the shipped prm/structure/uniaxial_along_fibres.prm with one parameter set.
#include "../tests.h"

using namespace valsalva::testing;

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string good = replace(shipped_scene("prm/structure/uniaxial_along_fibres.prm", "bad_structure_output"),
                                   "fresh, fixed 0 mmHg, fixed 4 mmHg", "fresh");
  {
    const auto result = run_scene(good, "bad_input.prm", {"--dry-run"});
    out() << "the unmodified scene: exit status " << result.status << std::endl;
  }
  expect_failure("part subsection not in Parts", replace(good, "subsection Part block", "subsection Part blok"),
                 {"Part blok", "Structure/Parts"});
  expect_failure("part name unusable in file names", replace(good, "set Parts = block", "set Parts = my/block"),
                 {"Structure/Parts", "my/block"});
  expect_failure("mesh material id without a material", replace(good, "set Material ids = 0\n    subsection Material 0", "set Material ids = 3\n    subsection Material 3"),
                 {"material id 0", "Material ids"});
  expect_failure("unknown parameter set", replace(good, "set Parameter set           = fresh", "set Parameter set = fresh, fixed 2 mmHg"),
                 {"Structure/Part block/Material 0/Parameter set", "fixed 2 mmHg", "fixed 4 mmHg"});
  expect_failure("fibre law without fibres", replace(good, "set Source               = constant", "set Source = none"),
                 {"Driessen", "needs fibres", "Fibres/Source"});
  expect_failure("boundary id the mesh lacks", replace(replace(good, "set Boundary ids        = 0, 1, 2, 4", "set Boundary ids = 0, 1, 2, 4, 9"),
                                                       "      subsection Boundary 4", "      subsection Boundary 9\n        set Type = fixed\n      end\n      subsection Boundary 4"),
                 {"Boundary conditions/Boundary ids", "no boundary id 9", "0, 1, 2, 3, 4, 5"});
  expect_failure("displacement component neither number nor free", replace(good, "0.3, free, free", "0.3, loose, free"),
                 {"Boundary 1/Displacement", "loose", "free"});
  expect_failure("negative volumetric penalty", replace(good, "set Volumetric penalty beta = 1000", "set Volumetric penalty beta = -1"),
                 {"Volumetric penalty beta", "-1"});
  // A block with its x = 0 face set free and a pressure on x = 1 is free to move along x: no
  // equilibrium; Newton's cut-backs end in an error, not a hang.
  expect_failure("part free to move rigidly",
                 replace(replace(replace(good, "set Type         = displacement", "set Type = pressure\n        set Pressure = 10"),
                                 "subsection Boundary 0\n        set Type = symmetry", "subsection Boundary 0\n        set Type = free"),
                         "set Load steps = 10", "set Load steps = 1\n    set Max cut-backs = 2"),
                 {"Newton", "free to move rigidly"});
  expect_failure("fluid with structure but no coupling", replace(good, "set Effects          = structure", "set Effects = fluid, structure"),
                 {"Effects", "coupling"});
}
