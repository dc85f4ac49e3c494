#pragma once
/**
 * Where and when a run keeps its checkpoints. Each checkpoint is a folder
 * <output>/checkpoints/step-NNNNNN/ that is first written as step-NNNNNN.partial/ and renamed
 * only when complete, so a run killed while writing leaves the previous checkpoints intact;
 * the last Keep folders are kept.
 *
 *   subsection Checkpoints
 *     set Interval (steps)   = 0      # 0: not by steps
 *     set Interval (minutes) = 30     # of wall time; 0: not by time
 *     set Keep               = 2
 *     set Restart from       =        # a checkpoint folder or an output folder; empty: start
 *   end
 */
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <string>

namespace valsalva::io
{
  struct CheckpointParameters
  {
    unsigned int interval_steps   = 0;
    double       interval_minutes = 30;
    unsigned int keep             = 2;
    std::string  restart_from;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);
  };

  class CheckpointStore
  {
  public:
    CheckpointStore(const std::string &output_directory, const CheckpointParameters &parameters, MPI_Comm comm);

    /// Whether a checkpoint is due after @p step, @p wall_seconds into the run (the same
    /// answer on every rank: rank 0 decides).
    bool due(const unsigned int step, const double wall_seconds) const;
    /// Creates the folder step-NNNNNN.partial/ (removing what a killed run left there) and
    /// returns its path with a trailing slash.
    std::string begin(const unsigned int step, const double wall_seconds);
    /// Renames the partial folder of @p step to its final name, removes checkpoints beyond
    /// Keep, and returns the final path.
    std::string commit(const unsigned int step);
    /// Removes the checkpoints after @p step (all with -1): a fresh run's folder may hold an
    /// earlier run's, a restarted run's those of the branch it abandons. Returns how many.
    unsigned int discard_after(const int step);
    /// Whether the checkpoint of @p step exists (complete).
    bool has(const unsigned int step) const;
    /// The last complete checkpoint of this run (or the one it restarted from); empty if none.
    const std::string &latest() const { return latest_; }
    void               set_latest(const std::string &folder) { latest_ = folder; }

    /// The checkpoint folder a restart argument means: a folder with state.txt, or an output
    /// folder whose checkpoints/ holds complete step-NNNNNN folders (the newest is taken).
    static std::string resolve(const std::string &argument);
    /// The checkpoint's file names inside its folder.
    static std::string state_file(const std::string &folder) { return folder + "/state.txt"; }
    static std::string mesh_file(const std::string &folder) { return folder + "/fluid.mesh"; }

    /// For the tests: with the environment variable VALSALVA_KILL_WHILE_CHECKPOINTING=N, the
    /// process kills itself (SIGKILL) here while writing the checkpoint of step N.
    static void kill_point(const unsigned int step);

  private:
    std::string          folder_of(const unsigned int step) const;
    CheckpointParameters parameters_;
    std::string          directory_;
    MPI_Comm             comm_;
    bool                 root_;
    double               last_wall_seconds_ = 0;
    std::string          latest_;
  };
} // namespace valsalva::io
