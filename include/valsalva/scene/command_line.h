#pragma once
/**
 * The valsalva command line:
 *   valsalva SCENE.prm                    run a scene (also under mpirun)
 *   valsalva --print-parameters [SCENE]   the complete documented parameter file
 *   valsalva --dry-run SCENE.prm          validate and report what would be built
 *   valsalva --restart DIR SCENE.prm      continue a run from a checkpoint (DIR: a checkpoint
 *                                         folder, or an output folder: its newest checkpoint)
 */
#include <mpi.h>

#include <iosfwd>
#include <string>
#include <vector>

namespace valsalva
{
  /// Initialises MPI, runs, and returns the exit status (0 on success).
  int run_command_line(int argc, char **argv);

  /// The same with MPI already initialised: messages go to @p out, errors to @p err.
  int run_arguments(const std::vector<std::string> &arguments, std::ostream &out, std::ostream &err);
  /// The same on the ranks of @p comm (tests run a scene on fewer ranks than they have).
  int run_arguments(const std::vector<std::string> &arguments, std::ostream &out, std::ostream &err, MPI_Comm comm);
} // namespace valsalva
