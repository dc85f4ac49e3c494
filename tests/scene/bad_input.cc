// Bad input stops the run with a clear message and a non-zero exit status, and never crashes.
// Expected: for each case, exit status 1 and a message that names the entry (or file) and the
// offending value; the checks below look for those names in the message.
#include "../tests.h"

using namespace valsalva::testing;

namespace
{
  const std::string good_scene = small_channel_scene;
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  {
    const auto result = run_scene(good_scene, "bad_input.prm", {"--dry-run"});
    out() << "the unmodified scene: exit status " << result.status << std::endl;
  }
  expect_failure("misspelled entry", replace(good_scene, "set Viscosity = 1", "set Viscosty = 1"), {"Viscosty", "Fluid", "Did you mean <Viscosity>"});
  expect_failure("out-of-range value", replace(good_scene, "set Viscosity = 1", "set Viscosity = -1"), {"Viscosity", "-1"});
  expect_failure("value of the wrong kind", replace(good_scene, "set End time  = 0.2", "set End time  = soon"), {"End time", "soon"});
  expect_failure("unknown selection", replace(good_scene, "set Type = do-nothing", "set Type = outflow"), {"Type", "outflow"});
  expect_failure("missing mesh file",
                 replace(good_scene, "set Generator           = hyper_rectangle", "set Source = file\n    set File = no_such_mesh.msh"),
                 {"no_such_mesh.msh", "Fluid/Mesh/File"});
  expect_failure("boundary id the mesh lacks", replace(good_scene, "set Boundary ids = 0, 1, 2, 3", "set Boundary ids = 0, 1, 2, 3, 7") +
                                                 "subsection Fluid\n subsection Boundary conditions\n  subsection Boundary 7\n   set Type = no-slip\n  end\n end\nend\n",
                 {"Boundary ids", "no boundary id 7"});
  expect_failure("mesh boundary id without a condition",
                 replace(replace(good_scene, "set Boundary ids = 0, 1, 2, 3", "set Boundary ids = 0, 1, 2"),
                         "    subsection Boundary 3\n      set Type = no-slip\n    end\n", ""),
                 {"Boundary ids", "boundary id 3 has no condition"});
  expect_failure("condition for an unlisted boundary id", replace(good_scene, "set Boundary ids = 0, 1, 2, 3", "set Boundary ids = 0, 1, 2"),
                 {"Boundary 3", "Boundary ids"});
  expect_failure("invalid expression", replace(good_scene, "y*(1-y); 0", "y*(1-q); 0"), {"Velocity", "y*(1-q)"});
  expect_failure("wrong number of components", replace(good_scene, "y*(1-y); 0", "y*(1-y)"), {"Velocity", "expected 3"});
  expect_failure("end before start", replace(good_scene, "set End time  = 0.2", "set End time  = -1"), {"End time", "Start time"});
  expect_failure("unknown generator", replace(good_scene, "hyper_rectangle", "hyper_rectangel"), {"Generator", "hyper_rectangel"});
  expect_failure("effect not available", replace(good_scene, "set Output directory", "set Effects = fluid, structure\n  set Output directory"),
                 {"Effects", "structure"});
  // Fluid/Excluded region: the part and its surface must exist.
  const auto excluded = [&](const std::string &part, const std::string &ids) {
    return good_scene + "subsection Fluid\n  subsection Excluded region\n    set Part = " + part +
           "\n    set Surface boundary ids = " + ids + "\n  end\nend\n"
           "subsection Structure\n  set Parts = tissue\n  subsection Part tissue\n    set Element = Q1\n"
           "    subsection Mesh\n      set Generator           = hyper_rectangle\n"
           "      set Generator arguments = 0, 0.5 : 1, 1 : true\n    end\n  end\nend\n";
  };
  expect_failure("excluded region beyond an unknown part", excluded("tisue", "2"), {"Excluded region/Part", "tisue", "Structure/Parts"});
  expect_failure("excluded region beyond a surface the part lacks", excluded("tissue", "7"),
                 {"Excluded region/Surface boundary ids", "7", "0, 1, 2, 3"});
  expect_failure("excluded region without its surface", excluded("tissue", ""), {"Excluded region/Surface boundary ids"});
  // Circulation: boundary 1 of the good scene becomes an outlet with a Windkessel.
  const std::string circulation_boundary = replace(good_scene, "set Type = do-nothing", "set Type = circulation");
  const std::string circulation_scene =
    replace(circulation_boundary, "set Output directory", "set Effects = fluid, circulation\n  set Output directory") +
    "subsection Circulation\n  set Boundary ids = 1\n  subsection Boundary 1\n    set Model = windkessel\n  end\nend\n";
  {
    const auto result = run_scene(circulation_scene, "bad_input.prm", {"--dry-run"});
    out() << "the circulation scene: exit status " << result.status << std::endl;
  }
  expect_failure("circulation boundary without the effect", circulation_boundary, {"Boundary 1/Type", "circulation", "Effects"});
  expect_failure("circulation model on a boundary of another type",
                 replace(circulation_scene, "set Boundary ids = 1", "set Boundary ids = 1, 0") +
                   "subsection Circulation\n  subsection Boundary 0\n    set Model = windkessel\n  end\nend\n",
                 {"Circulation/Boundary ids", "0, 1", "Type = circulation (1)"});
  expect_failure("missing waveform file",
                 replace(circulation_scene, "set Model = windkessel", "set Model = source\n    set Waveform file = no_such_waveform.csv"),
                 {"Circulation/Boundary 1/Waveform file", "no_such_waveform.csv"});
  if (is_root())
    std::ofstream("bad_waveform.csv") << "time, p\n0, 1\n0.5 two\n";
  expect_failure("unreadable waveform line",
                 replace(circulation_scene, "set Model = windkessel", "set Model = source\n    set Waveform file = bad_waveform.csv"),
                 {"bad_waveform.csv", "line 3", "time, value"});
  expect_failure("negative compliance", replace(circulation_scene, "set Model = windkessel", "set Model = windkessel\n    set Compliance = -1"),
                 {"Compliance", "-1"});
  {
    std::ostringstream log, errors;
    const int          status = valsalva::run_arguments({"--dry-run", "no_such_scene.prm"}, log, errors);
    out() << "missing scene file: exit status " << status << ", message names <no_such_scene.prm>: "
          << (errors.str().find("no_such_scene.prm") != std::string::npos ? "yes" : "NO") << std::endl;
  }
}
