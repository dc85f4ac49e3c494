#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/io/checkpoints.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <vector>

namespace valsalva::io
{
  using namespace dealii;
  namespace fs = std::filesystem;

  namespace
  {
    // deal.II opens a checkpoint's fluid.mesh_fixed.data and fluid.mesh_variable.data with
    // MPI_File_open, and Open MPI 4.1 (Debian 12's) writes each such name as given plus
    // ".locktest.<rank>" into a 256-character buffer (its sharedfp/lockedfile component,
    // open-mpi/ompi#13565, fixed upstream in December 2025) and aborts past it. 240 leaves room for 5-digit ranks.
    constexpr std::size_t longest_mpi_io_name = 240;
    const std::string     longest_mesh_file   = "/fluid.mesh_variable.data";

    /// Why a checkpoint folder's path is too long for Open MPI, and how long the entry may be
    /// (@p fixed: the characters the code adds after it); empty if it is not.
    std::string too_long_for_mpi_io(const std::string &entry_value, const std::string &folder, const std::size_t fixed)
    {
      const std::string name = folder + longest_mesh_file;
      if (name.size() <= longest_mpi_io_name)
        return "";
      return "the checkpoint's files would be named by " + std::to_string(name.size()) + " characters (" + name +
             "), and Open MPI 4.1 aborts on MPI-IO file names past " + std::to_string(longest_mpi_io_name) +
             " (a fixed buffer in its sharedfp/lockedfile component, open-mpi/ompi#13565): give a path of at most " +
             std::to_string(longest_mpi_io_name - fixed - longest_mesh_file.size()) + " characters (this one has " +
             std::to_string(entry_value.size()) + ")";
    }
  } // namespace

  void CheckpointParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Checkpoints");
    prm.declare_entry("Interval (steps)", "0", Patterns::Integer(0),
                      "Write a checkpoint of the whole state every this many time steps (0: not by steps).");
    prm.declare_entry("Interval (minutes)", "30", Patterns::Double(0),
                      "Write a checkpoint every this many minutes of wall time (0: not by time).");
    prm.declare_entry("Keep", "2", Patterns::Integer(1), "How many of the newest checkpoints to keep.");
    prm.declare_entry("Restart from", "", Patterns::Anything(),
                      "Continue the run from a checkpoint: its folder (output/checkpoints/step-NNNNNN), or an "
                      "output folder (its newest checkpoint). Empty: start at Start time. The command line "
                      "option --restart DIR does the same.");
    prm.leave_subsection();
  }

  void CheckpointParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Checkpoints");
    interval_steps   = prm.get_integer("Interval (steps)");
    interval_minutes = prm.get_double("Interval (minutes)");
    keep             = prm.get_integer("Keep");
    restart_from     = prm.get("Restart from");
    prm.leave_subsection();
  }

  CheckpointStore::CheckpointStore(const std::string &output_directory, const CheckpointParameters &parameters,
                                   MPI_Comm comm)
    : parameters_(parameters)
    , directory_(output_directory + "/checkpoints")
    , comm_(comm)
    , root_(Utilities::MPI::this_mpi_process(comm) == 0)
  {
    // The longest folder a checkpoint is written in: step-NNNNNN.partial.
    const std::string longest_folder = folder_of(0) + ".partial";
    const std::string problem = too_long_for_mpi_io(output_directory, longest_folder, longest_folder.size() - output_directory.size());
    AssertThrow(problem.empty(), ExcInvalidEntry("Scene/Output directory", output_directory, problem));
  }

  std::string CheckpointStore::folder_of(const unsigned int step) const
  {
    std::ostringstream name;
    name << directory_ << "/step-" << std::setw(6) << std::setfill('0') << step;
    return name.str();
  }

  bool CheckpointStore::due(const unsigned int step, const double wall_seconds) const
  {
    bool due = parameters_.interval_steps > 0 && step % parameters_.interval_steps == 0;
    if (parameters_.interval_minutes > 0)
      {
        // Wall clocks differ between ranks: rank 0's decides.
        const bool late = root_ && wall_seconds - last_wall_seconds_ >= 60 * parameters_.interval_minutes;
        due             = Utilities::MPI::broadcast(comm_, late, 0) || due;
      }
    return due;
  }

  std::string CheckpointStore::begin(const unsigned int step, const double wall_seconds)
  {
    last_wall_seconds_        = wall_seconds;
    const std::string partial = folder_of(step) + ".partial";
    std::string       error;
    if (root_)
      {
        std::error_code code;
        fs::remove_all(partial, code);
        fs::create_directories(partial, code);
        if (code)
          error = code.message();
      }
    error = Utilities::MPI::broadcast(comm_, error, 0);
    AssertThrow(error.empty(), ExcSceneError("Cannot create the checkpoint folder <" + partial + ">: " + error));
    return partial + "/";
  }

  std::string CheckpointStore::commit(const unsigned int step)
  {
    MPI_Barrier(comm_); // every rank has written its share
    const std::string final_name = folder_of(step);
    std::string       error;
    if (root_)
      {
        std::error_code code;
        fs::remove_all(final_name, code);
        fs::rename(final_name + ".partial", final_name, code);
        if (code)
          error = code.message();
        // Keep the newest complete checkpoints; partial folders of killed runs go too.
        std::vector<fs::path> complete;
        for (const auto &entry : fs::directory_iterator(directory_, code))
          {
            const std::string name = entry.path().filename().string();
            if (name.rfind("step-", 0) != 0)
              continue;
            if (name.size() > 8 && name.substr(name.size() - 8) == ".partial")
              fs::remove_all(entry.path(), code);
            else
              complete.push_back(entry.path());
          }
        std::sort(complete.begin(), complete.end());
        for (std::size_t i = 0; i + parameters_.keep < complete.size(); ++i)
          fs::remove_all(complete[i], code);
      }
    error = Utilities::MPI::broadcast(comm_, error, 0);
    AssertThrow(error.empty(), ExcSceneError("Cannot complete the checkpoint <" + final_name + ">: " + error));
    MPI_Barrier(comm_);
    latest_ = final_name;
    return final_name;
  }

  unsigned int CheckpointStore::discard_after(const int step)
  {
    unsigned int removed = 0;
    if (root_ && fs::is_directory(directory_))
      {
        std::error_code code;
        for (const auto &entry : fs::directory_iterator(directory_, code))
          {
            const std::string name = entry.path().filename().string();
            if (name.rfind("step-", 0) == 0 && std::atoi(name.c_str() + 5) > step)
              {
                removed += name.find(".partial") == std::string::npos ? 1 : 0;
                fs::remove_all(entry.path(), code);
              }
          }
      }
    MPI_Barrier(comm_);
    return Utilities::MPI::broadcast(comm_, removed, 0);
  }

  bool CheckpointStore::has(const unsigned int step) const
  {
    return fs::exists(state_file(folder_of(step)));
  }

  std::string CheckpointStore::resolve(const std::string &argument)
  {
    const std::string hint = "give a checkpoint folder (output/checkpoints/step-NNNNNN, with state.txt) or an "
                             "output folder whose checkpoints/ holds one";
    std::string folder = argument;
    while (folder.size() > 1 && folder.back() == '/')
      folder.pop_back();
    // Both ways out name a folder MPI-IO will open: check its length once, here.
    const auto openable = [&argument](const std::string &checkpoint) {
      const std::size_t added   = checkpoint.size() > argument.size() ? checkpoint.size() - argument.size() : 0;
      const std::string problem = too_long_for_mpi_io(argument, checkpoint, added);
      AssertThrow(problem.empty(), ExcInvalidEntry("Checkpoints/Restart from (or --restart)", argument, problem));
      return checkpoint;
    };
    if (fs::exists(state_file(folder)))
      return openable(folder);
    AssertThrow(fs::is_directory(folder),
                ExcInvalidEntry("Checkpoints/Restart from (or --restart)", argument, "the folder does not exist; " + hint));
    std::vector<std::string> complete;
    std::error_code          code;
    if (fs::is_directory(folder + "/checkpoints"))
      for (const auto &entry : fs::directory_iterator(folder + "/checkpoints", code))
        {
          const std::string name = entry.path().filename().string();
          if (name.rfind("step-", 0) == 0 && name.find(".partial") == std::string::npos &&
              fs::exists(state_file(entry.path().string())))
            complete.push_back(entry.path().string());
        }
    AssertThrow(!complete.empty(),
                ExcInvalidEntry("Checkpoints/Restart from (or --restart)", argument,
                                "it holds no complete checkpoint; " + hint));
    return openable(*std::max_element(complete.begin(), complete.end()));
  }

  void CheckpointStore::kill_point(const unsigned int step)
  {
    if (const char *value = std::getenv("VALSALVA_KILL_WHILE_CHECKPOINTING"))
      if (std::atoi(value) == static_cast<int>(step))
        std::raise(SIGKILL);
  }
} // namespace valsalva::io
