// A run killed (SIGKILL) in the middle of writing a checkpoint restarts from the previous one,
// and the continued run loses nothing and duplicates nothing.
// The program runs as a separate process, as a user runs it. With the test hook
// VALSALVA_KILL_WHILE_CHECKPOINTING=4 it kills itself after writing the fluid mesh of the
// step-4 checkpoint and before its state.txt: the worst moment. Expected, from what atomic
// checkpoints must guarantee:
//  - the process died of SIGKILL; checkpoints/ holds the complete step-2 checkpoint and the
//    unfinished step-000004.partial, which is never taken for a checkpoint;
//  - "valsalva --restart OUTPUT" takes step 2, runs to step 8, and its time series holds each
//    step 0..8 once and equals, bit for bit (all columns but the wall time), that of an
//    uninterrupted run with the same checkpoints (the reference run below); so do fluid.pvd
//    and the final state.
#include "checkpoint_scene.h"

#include <csignal>
#include <filesystem>

using namespace valsalva::testing;

int main()
{
  remove_folders({"reference", "killed"});
  std::ofstream out("output");
  std::ofstream("reference.prm") << checkpoint_scene("reference", 8, 2);
  std::ofstream("killed.prm") << checkpoint_scene("killed", 8, 2);

  out << "reference run: exited normally: " << yes_no(run_program("reference.prm", "reference.log") == 0) << std::endl;
  const int killed = run_program("killed.prm", "killed.log", "VALSALVA_KILL_WHILE_CHECKPOINTING=4");
  // system() runs the command through sh, which reports a signal as 128 + signal number.
  const bool by_sigkill = (WIFSIGNALED(killed) && WTERMSIG(killed) == SIGKILL) ||
                          (WIFEXITED(killed) && WEXITSTATUS(killed) == 128 + SIGKILL);
  out << "run killed by SIGKILL while writing checkpoint 4: " << yes_no(by_sigkill) << std::endl;
  out << "checkpoint 2 complete: " << yes_no(std::filesystem::exists("killed/checkpoints/step-000002/state.txt"))
      << std::endl;
  out << "checkpoint 4 left unfinished (partial, no state): "
      << yes_no(std::filesystem::exists("killed/checkpoints/step-000004.partial/fluid.mesh") &&
                !std::filesystem::exists("killed/checkpoints/step-000004.partial/state.txt") &&
                !std::filesystem::exists("killed/checkpoints/step-000004"))
      << std::endl;

  out << "restart exited normally: " << yes_no(run_program("--restart killed killed.prm", "restart.log") == 0)
      << std::endl;
  out << "restart took checkpoint 2: "
      << yes_no(read_file("restart.log").find("Restarted from killed/checkpoints/step-000002: step 2") != std::string::npos)
      << std::endl;
  const auto steps = series_steps("killed/timeseries.csv");
  bool       once  = steps.size() == 9;
  for (unsigned int i = 0; once && i < steps.size(); ++i)
    once = steps[i] == i;
  out << "time series holds steps 0..8 once each: " << yes_no(once) << std::endl;
  out << "time series identical to the uninterrupted run's: "
      << yes_no(series_without_wall_time("killed/timeseries.csv") == series_without_wall_time("reference/timeseries.csv"))
      << std::endl;
  out << "fluid.pvd identical: " << yes_no(read_file("killed/fluid.pvd") == read_file("reference/fluid.pvd")) << std::endl;
  out << "final state identical: "
      << yes_no(state_lines("killed/checkpoints/step-000008/state.txt") ==
                state_lines("reference/checkpoints/step-000008/state.txt"))
      << std::endl;
  out << "unfinished checkpoint removed: "
      << yes_no(!std::filesystem::exists("killed/checkpoints/step-000004.partial")) << std::endl;
}
