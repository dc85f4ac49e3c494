#pragma once
// The scene of the checkpoint tests: the shipped tethered channel (two immersed walls, tethered)
// driven by a pressure source through a resistance at its inlet and loaded by a Windkessel at its
// outlet, with adaptive refinement every 3 steps and steps of 0.25 ms. Its state has every kind
// a checkpoint must carry: a refined mesh, the BDF2 history, the parts' positions and velocities,
// the circulation models and their cycle statistics, and the output records.
#include "../tests.h"

#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>

namespace valsalva::testing
{
  inline std::string checkpoint_scene(const std::string &output, const unsigned int n_steps,
                                      const unsigned int checkpoint_interval)
  {
    std::string s = shipped_scene("prm/benchmarks/tethered_channel_2d.prm", output);
    s = replace(s, "set Effects          = fluid, structure, coupling", "set Effects          = fluid, structure, coupling, circulation");
    s = replace(s, "set End time  = 0.1", "set End time  = " + std::to_string(0.00025 * n_steps));
    s = replace(s, "set Global refinements  = 3", "set Global refinements  = 2");
    s = replace(s, "set Field output interval = 50", "set Field output interval = 2");
    s = replace(s,
                "    subsection Boundary 0\n      set Type     = velocity\n"
                "      set Velocity = (y > 0.3 && y < 0.7) ? 10*4*(y-0.3)*(0.7-y)/0.16 : 0; 0\n    end\n"
                "    subsection Boundary 1\n      set Type = do-nothing\n    end",
                "    subsection Boundary 0\n      set Type = circulation\n    end\n"
                "    subsection Boundary 1\n      set Type = circulation\n    end");
    return s + R"(
subsection Circulation
  set Boundary ids = 0, 1
  subsection Boundary 0
    set Model               = source
    set Waveform type       = expression
    set Waveform expression = 400
    set Waveform unit       = dyn/cm^2
    set Source resistance   = 0.01
  end
  subsection Boundary 1
    set Model            = windkessel
    set Initial pressure = 0
  end
end
subsection Adaptive refinement
  set Enabled       = true
  set Interval      = 3
  set Maximum level = 3
end
subsection Checkpoints
  set Interval (steps) = )" + std::to_string(checkpoint_interval) + "\nend\n";
  }

  /// The lines of a time series without its wall-time column (the only one that may differ
  /// between two runs of the same steps).
  inline std::vector<std::string> series_without_wall_time(const std::string &file_name)
  {
    std::istringstream       lines(read_file(file_name));
    std::vector<std::string> result;
    std::string              line;
    int                      wall_column = -1;
    while (std::getline(lines, line))
      {
        const auto fields = dealii::Utilities::split_string_list(line, ',');
        if (wall_column < 0)
          wall_column = std::find(fields.begin(), fields.end(), "step_wall_time") - fields.begin();
        std::string kept;
        for (int i = 0; i < static_cast<int>(fields.size()); ++i)
          if (i != wall_column)
            kept += fields[i] + ",";
        result.push_back(kept);
      }
    return result;
  }

  /// The steps of a time series, in order.
  inline std::vector<double> series_steps(const std::string &file_name)
  {
    return read_csv_columns(file_name)["step"];
  }

  /// The lines of a checkpoint's state.txt, without the one that names the scene file (which
  /// differs between the runs compared) and, unless @p with_outputs, those of the output records.
  inline std::vector<std::string> state_lines(const std::string &file_name, const bool with_outputs = true)
  {
    std::istringstream       lines(read_file(file_name));
    std::vector<std::string> result;
    std::string              line;
    while (std::getline(lines, line))
      if (line.find("scene/file") == std::string::npos && (with_outputs || line.find("/pvd/") == std::string::npos))
        result.push_back(line);
    return result;
  }

  /// Removes what an earlier run of the test left (its output folders), on rank 0 of MPI_COMM_WORLD
  /// if MPI is running, so that a restart never finds an old checkpoint.
  inline void remove_folders(const std::vector<std::string> &folders)
  {
    int mpi_running = 0;
    MPI_Initialized(&mpi_running);
    if (!mpi_running || is_root())
      for (const auto &f : folders)
        std::filesystem::remove_all(f);
    if (mpi_running)
      MPI_Barrier(MPI_COMM_WORLD);
  }

  /// Runs the valsalva program (a separate process) with @p arguments, its output to @p log;
  /// returns the wait status of system().
  inline int run_program(const std::string &arguments, const std::string &log, const std::string &environment = "")
  {
    const std::string command = environment + " " + VALSALVA_EXECUTABLE + " " + arguments + " > " + log + " 2>&1";
    return std::system(command.c_str());
  }

  /// Whether a wait status means "exited with status 1" (an error reported), not a crash.
  inline bool reported_error(const int status)
  {
    return WIFEXITED(status) && WEXITSTATUS(status) == 1;
  }
} // namespace valsalva::testing
