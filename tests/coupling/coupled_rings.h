#pragma once
// Helpers of the coupled-ring tests: the shipped ring scenes with edits, and their time series.
#include "../tests.h"

#include <regex>

namespace valsalva::testing
{
  /// The shipped ring scene @p relative_path writing to @p output, ending at @p end_time.
  inline std::string ring_scene(const std::string &relative_path, const std::string &output, const std::string &end_time)
  {
    std::string text = shipped_scene(relative_path, output);
    return std::regex_replace(text, std::regex("set End time  = [0-9.]+"), "set End time  = " + end_time);
  }

  /// Replaces the (two-line) Initial displacement entry of a ring scene.
  inline std::string with_initial_displacement(const std::string &scene, const std::string &expression)
  {
    return std::regex_replace(scene, std::regex("set Initial displacement = [^\n]*\\\\\n[^\n]*\n"),
                              "set Initial displacement = " + expression + "\n");
  }

  /// Tethers the whole ring part (Boundary conditions/Tether/Stiffness, kPa/cm^2).
  inline std::string with_tether(const std::string &scene, const std::string &stiffness)
  {
    return replace(scene, "    set Material ids = 0",
                   "    subsection Boundary conditions\n      subsection Tether\n        set Stiffness = " + stiffness +
                     "\n      end\n    end\n    set Material ids = 0");
  }

  inline double max_of(const std::vector<double> &v) { return *std::max_element(v.begin(), v.end()); }
} // namespace valsalva::testing
