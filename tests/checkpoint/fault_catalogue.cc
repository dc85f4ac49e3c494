// A catalogue of bad inputs and faults: each stops the valsalva program with a message that
// names what is wrong (the entry, file or value, and what would be valid) and exit status 1,
// and none crashes (no signal, no abort). The program runs as a separate process, as a user
// runs it. Expected, per case: exit status 1 and the listed words in the message (they are
// the names the message must contain, chosen from the entry names and the value given).
// Faults in a run (a diverged solve, the stability guard) must also write a checkpoint of the
// last good step and name it; a restart from it with a smaller time step must then finish.
// Paths too long for Open MPI 4.1's MPI-IO (its 256-character buffer, open-mpi/ompi#13565:
// a checkpoint's file names past 240 characters abort it) stop with the entry and the limit.
#include "checkpoint_scene.h"
#include "../coupling/coupled_rings.h"

#include <filesystem>

using namespace valsalva::testing;

namespace
{
  std::ofstream out_file("output");
  unsigned int  n_cases = 0;

  /// Runs @p arguments with @p scene written to case.prm; checks exit status 1 and @p words.
  void expect_stop(const std::string &what, const std::string &scene, const std::vector<std::string> &words,
                   const std::string &arguments = "case.prm")
  {
    ++n_cases;
    std::ofstream("case.prm") << scene;
    const int         status  = run_program(arguments, "case.log");
    const std::string message = read_file("case.log");
    bool              named   = true;
    for (const auto &w : words)
      named = named && message.find(w) != std::string::npos;
    out_file << n_cases << ". " << what << ": stopped with status 1 (no crash): " << yes_no(reported_error(status))
             << ", message names " << join_words(words) << ": " << yes_no(named) << std::endl;
    if (!named || !reported_error(status))
      std::cerr << what << ": status " << status << "\n" << message << std::endl;
  }

  std::string with_checkpoints(const std::string &scene, const std::string &interval)
  {
    return scene + "subsection Checkpoints\n  set Interval (steps) = " + interval + "\nend\n";
  }
} // namespace

int main()
{
  remove_folders({"bad_input_output", "case_output", "guard_output", "good_output", "empty_folder", "corrupt_state",
                  "corrupt_fields", "long_checkpoint"});
  const std::string good = small_channel_scene;
  // Input errors.
  expect_stop("misspelled entry", replace(good, "set Viscosity = 1", "set Viscosty = 1"), {"Viscosty", "Did you mean <Viscosity>"});
  expect_stop("out-of-range value", replace(good, "set Viscosity = 1", "set Viscosity = -1"), {"Viscosity", "-1"});
  expect_stop("value of the wrong kind", replace(good, "set End time  = 0.2", "set End time  = soon"), {"End time", "soon"});
  expect_stop("unknown selection", replace(good, "set Type = do-nothing", "set Type = outflow"), {"Type", "outflow"});
  expect_stop("unknown generator", replace(good, "hyper_rectangle", "hyper_rectangel"), {"Generator", "hyper_rectangel"});
  expect_stop("missing mesh file",
              replace(good, "set Generator           = hyper_rectangle", "set Source = file\n    set File = no_such_mesh.msh"),
              {"no_such_mesh.msh", "Fluid/Mesh/File"});
  std::ofstream("corrupt.msh") << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0\n2 zero\n";
  expect_stop("corrupt mesh file",
              replace(good, "set Generator           = hyper_rectangle", "set Source = file\n    set File = corrupt.msh"),
              {"corrupt.msh"});
  expect_stop("boundary id the mesh lacks",
              replace(good, "set Boundary ids = 0, 1, 2, 3", "set Boundary ids = 0, 1, 2, 3, 7") +
                "subsection Fluid\n subsection Boundary conditions\n  subsection Boundary 7\n   set Type = no-slip\n  end\n end\nend\n",
              {"Boundary ids", "no boundary id 7"});
  expect_stop("invalid expression", replace(good, "y*(1-y); 0", "y*(1-q); 0"), {"Velocity", "y*(1-q)"});
  expect_stop("inconsistent units (SI density in a CGS scene)", replace(good, "set Viscosity = 1", "set Viscosity = 1\n  set Density = 1060"),
              {"Fluid/Density", "1060", "CGS", "kg/m^3"});
  const std::string channel = shipped_scene("prm/benchmarks/tethered_channel_2d.prm", "case_output");
  expect_stop("negative tether stiffness", replace(channel, "set Stiffness = 100", "set Stiffness = -100"),
              {"Tether/Stiffness", "-100"});
  expect_stop("negative shear modulus", replace(channel, "set Shear modulus c = 0.1", "set Shear modulus c = -0.1"),
              {"Shear modulus c", "-0.1"});
  expect_stop("missing waveform file",
              replace(checkpoint_scene("case_output", 2, 0), "set Waveform type       = expression",
                      "set Waveform type       = table\n    set Waveform file       = no_such_waveform.csv"),
              {"Waveform file", "no_such_waveform.csv"});
  expect_stop("negative checkpoint interval", with_checkpoints(good, "-1"), {"Interval (steps)", "-1"});
  expect_stop("missing scene file", "", {"no_such_scene.prm"}, "no_such_scene.prm");
  expect_stop("unknown command-line option", good, {"Unexpected arguments", "--restart DIR"}, "--frobnicate case.prm");

  // Faults during a run: the message says what happened and where, and names the checkpoint
  // of the last good step.
  expect_stop("diverged linear solve",
              replace(good, "set Viscosity = 1",
                      "set Viscosity = 1\n  subsection Linear solver\n    set Maximum iterations = 1\n  end"),
              {"linear solver diverged", "step 1", "checkpoints/step-000000", "valsalva --restart"});
  const std::string tethered_ring = replace(
    replace(with_initial_displacement(ring_scene("prm/benchmarks/pressurized_ring_2d.prm", "guard_output", "0.025"), "0.02; 0"),
            "    set Material ids = 0",
            "    subsection Boundary conditions\n      subsection Tether\n        set Stiffness = 100\n      end\n    end\n"
            "    set Material ids = 0"),
    "set Time step = 0.0005", "set Time step = 0.0015");
  expect_stop("time step too large for the tether", tethered_ring,
              {"Stability guard", "part ring", "Time stepping/Time step", "last good state", "valsalva --restart"});
  {
    // The guard's checkpoint continues with the smaller time step it suggests.
    ++n_cases;
    std::ofstream("smaller_step.prm") << replace(tethered_ring, "set Time step = 0.0015", "set Time step = 0.0005");
    const bool finished = run_program("--restart guard_output smaller_step.prm", "case.log") == 0;
    auto       c        = read_csv_columns("guard_output/timeseries.csv");
    out_file << n_cases << ". restart from the guard's checkpoint with dt / 3: finished: " << yes_no(finished)
             << ", reached the end time 0.025 s: " << yes_no(std::abs(c["time"].back() - 0.025) < 1e-9)
             << ", largest step within the guard's 0.5 spacings after the restart: "
             << yes_no(c["ring_step_fraction"].back() <= 0.5) << std::endl;
  }

  // Restart errors: a good run with checkpoints to start from.
  std::ofstream("good.prm") << with_checkpoints(replace(good, "bad_input_output", "good_output"), "1");
  out_file << "a good run with checkpoints: exited normally: " << yes_no(run_program("good.prm", "case.log") == 0)
           << std::endl;
  const std::string good_restartable = with_checkpoints(replace(good, "bad_input_output", "good_output"), "1");
  expect_stop("restart from a missing folder", good_restartable, {"Restart from", "no_such_folder", "does not exist"},
              "--restart no_such_folder case.prm");
  std::filesystem::create_directories("empty_folder");
  expect_stop("restart from a folder without checkpoints", good_restartable, {"empty_folder", "no complete checkpoint"},
              "--restart empty_folder case.prm");
  expect_stop("restart at the end time", good_restartable, {"End time", "raise End time"}, "--restart good_output case.prm");
  const std::string longer = replace(good_restartable, "set End time  = 0.2", "set End time  = 0.4");
  expect_stop("restart with other effects",
              replace(longer, "set Type = do-nothing", "set Type = circulation") +
                "subsection Circulation\n  set Boundary ids = 1\n  subsection Boundary 1\n    set Model = windkessel\n"
                "  end\nend\nsubsection Scene\n  set Effects = fluid, circulation\nend\n",
              {"cannot continue this scene", "Scene/Effects"}, "--restart good_output case.prm");
  expect_stop("restart of a steady scene",
              replace(longer, "set Time step = 0.1", "set Mode = steady\n  set Time step = 0.1"), {"steady"},
              "--restart good_output case.prm");
  {
    std::filesystem::copy("good_output/checkpoints/step-000002", "corrupt_state", std::filesystem::copy_options::recursive);
    const std::string state = read_file("corrupt_state/state.txt");
    std::ofstream("corrupt_state/state.txt") << state.substr(0, state.size() / 2);
    expect_stop("restart from a truncated state file", longer, {"corrupt_state/state.txt", "corrupt", "cut off"},
                "--restart corrupt_state case.prm");
  }
  {
    // Flip bytes in the middle of the fluid data: the fields no longer match their recorded norms.
    std::filesystem::copy("good_output/checkpoints/step-000002", "corrupt_fields", std::filesystem::copy_options::recursive);
    std::string data = read_file("corrupt_fields/fluid.mesh_fixed.data");
    for (std::size_t i = data.size() / 2; i < data.size() / 2 + 16; ++i)
      data[i] = static_cast<char>(~data[i]);
    std::ofstream("corrupt_fields/fluid.mesh_fixed.data", std::ios::binary) << data;
    expect_stop("restart from corrupt fluid data", longer, {"corrupt_fields", "corrupt", "earlier checkpoint"},
                "--restart corrupt_fields case.prm");
  }
  expect_stop("restart of a structure-only scene",
              replace(shipped_scene("prm/structure/uniaxial_along_fibres.prm", "case_output"), "subsection Scene",
                      "subsection Checkpoints\n  set Restart from = good_output\nend\nsubsection Scene"),
              {"Restart from", "structure-only"});
  // Paths MPI-IO cannot open: an output folder of 217 characters (at most 183 leave the
  // checkpoints' 57 within 240), and a checkpoint moved into a folder of 230.
  expect_stop("output folder too long for the checkpoints' MPI-IO",
              replace(good, "bad_input_output", "bad_input_output/" + std::string(200, 'x')),
              {"Scene/Output directory", "Open MPI", "240", "at most 183 characters"});
  {
    const std::string deep = "long_checkpoint/" + std::string(230, 'y');
    std::filesystem::create_directories(deep);
    std::filesystem::copy("good_output/checkpoints/step-000002", deep + "/step-000002",
                          std::filesystem::copy_options::recursive);
    expect_stop("restart from a checkpoint path too long for MPI-IO", longer, {"Restart from", "Open MPI", "240"},
                "--restart " + deep + "/step-000002 case.prm");
  }
  out_file << "cases: " << n_cases << std::endl;
}
