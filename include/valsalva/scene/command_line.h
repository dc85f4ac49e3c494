#pragma once
/**
 * The valsalva command line:
 *   valsalva SCENE.prm                    run a scene (also under mpirun)
 *   valsalva --print-parameters [SCENE]   the complete documented parameter file
 *   valsalva --dry-run SCENE.prm          validate and report what would be built
 */
#include <iosfwd>
#include <string>
#include <vector>

namespace valsalva
{
  /// Initialises MPI, runs, and returns the exit status (0 on success).
  int run_command_line(int argc, char **argv);

  /// The same with MPI already initialised: messages go to @p out, errors to @p err.
  int run_arguments(const std::vector<std::string> &arguments, std::ostream &out, std::ostream &err);
} // namespace valsalva
