#pragma once
// Helpers shared by Valsalva's tests: run a scene from .prm text, read summary.json, and
// print checks as lines that do not depend on round-off ("<what> in [a, b]: yes").
#include <valsalva/scene/command_line.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <vector>
#include <regex>
#include <sstream>
#include <string>

namespace valsalva::testing
{
  inline bool is_root()
  {
    return dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  }

  /// The file "output" that the test driver compares (written on rank 0 only); anything
  /// else a test prints (std::cout, std::cerr) is for a human reading the log.
  inline std::ostream &out()
  {
    static std::ofstream      file(is_root() ? "output" : "/dev/null");
    return file;
  }

  inline std::string read_file(const std::string &name)
  {
    std::ifstream      in(name);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  /// The text of a scene shipped in prm/, with the output folder redirected to @p output and
  /// the data files it names (data/...) found in the source tree.
  inline std::string shipped_scene(const std::string &relative_path, const std::string &output)
  {
    std::string text = read_file(std::string(VALSALVA_SOURCE_DIR) + "/" + relative_path);
    text = std::regex_replace(text, std::regex("(set [A-Za-z ]*file *= *)data/"), "$1" + std::string(VALSALVA_SOURCE_DIR) + "/data/");
    return std::regex_replace(text, std::regex("set Output directory *= *[^\n]*"), "set Output directory = " + output);
  }

  /// The columns of a CSV file with a header line, by name.
  inline std::map<std::string, std::vector<double>> read_csv_columns(const std::string &file_name)
  {
    std::istringstream                         lines(read_file(file_name));
    std::string                                line;
    std::getline(lines, line);
    const auto                                 names = dealii::Utilities::split_string_list(line, ',');
    std::map<std::string, std::vector<double>> columns;
    while (std::getline(lines, line))
      {
        const auto values = dealii::Utilities::split_string_list(line, ',');
        for (unsigned int i = 0; i < names.size() && i < values.size(); ++i)
          columns[names[i]].push_back(std::stod(values[i]));
      }
    return columns;
  }

  struct RunResult
  {
    int         status = 0;
    std::string errors;
    std::string log;
  };

  /// Writes @p prm_text to @p file_name and runs it with valsalva's command line.
  inline RunResult run_scene(const std::string &prm_text, const std::string &file_name,
                             const std::vector<std::string> &options = {})
  {
    if (is_root())
      std::ofstream(file_name) << prm_text;
    MPI_Barrier(MPI_COMM_WORLD);
    std::vector<std::string> arguments = options;
    arguments.push_back(file_name);
    std::ostringstream log, errors;
    RunResult          r;
    r.status = run_arguments(arguments, log, errors);
    r.errors = errors.str();
    r.log    = log.str();
    return r;
  }

  /// Runs @p prm_text (see run_scene) and writes its exit status to the output file; a failure's
  /// message goes to std::cerr for the log.
  inline RunResult run_scene_reporting_status(const std::string &prm_text, const std::string &file_name)
  {
    const RunResult result = run_scene(prm_text, file_name);
    out() << "exit status " << result.status << std::endl;
    if (result.status != 0 && is_root())
      std::cerr << result.errors << std::endl;
    return result;
  }

  /// A number from a flat key of summary.json (NaN if absent).
  inline double summary_value(const std::string &summary_file, const std::string &key)
  {
    const std::string text = read_file(summary_file);
    std::smatch       m;
    if (std::regex_search(text, m, std::regex("\"" + key + "\": *([-+0-9.eE]+)")))
      return std::stod(m[1]);
    return std::nan("");
  }

  inline const char *yes_no(const bool b) { return b ? "yes" : "NO"; }

  inline void check_range(const std::string &what, const double value, const double low, const double high)
  {
    out() << what << " in [" << low << ", " << high << "]: " << (value >= low && value <= high ? "yes" : "NO")
          << std::endl;
    if (!(value >= low && value <= high) && is_root())
      std::cerr << what << " = " << std::setprecision(10) << value << std::endl;
  }

  /// A small valid fluid scene (Poiseuille inflow into a unit square, 2 steps) that bad-input
  /// tests alter in one place each.
  inline const std::string small_channel_scene = R"(
subsection Scene
  set Output directory = bad_input_output
end
subsection Time stepping
  set Time step = 0.1
  set End time  = 0.2
end
subsection Fluid
  set Viscosity = 1
  subsection Mesh
    set Generator           = hyper_rectangle
    set Generator arguments = 0, 0 : 1, 1 : true
  end
  subsection Boundary conditions
    set Boundary ids = 0, 1, 2, 3
    subsection Boundary 0
      set Type     = velocity
      set Velocity = y*(1-y); 0
    end
    subsection Boundary 1
      set Type = do-nothing
    end
    subsection Boundary 2
      set Type = no-slip
    end
    subsection Boundary 3
      set Type = no-slip
    end
  end
end
)";

  /// Whether @p action throws a deal.II exception whose message contains every one of @p words.
  template <typename Action>
  bool fails_naming(const Action &action, const std::vector<std::string> &words)
  {
    try
      {
        action();
      }
    catch (dealii::ExceptionBase &e)
      {
        std::ostringstream message;
        e.print_info(message);
        for (const auto &w : words)
          if (message.str().find(w) == std::string::npos)
            return false;
        return true;
      }
    return false;
  }

  // Bad-input checks: a scene text altered in one place must fail with a message naming words.
  inline std::string join_words(const std::vector<std::string> &words)
  {
    std::string s;
    for (const auto &w : words)
      s += (s.empty() ? "<" : ", <") + w + ">";
    return s;
  }

  inline std::string replace(const std::string &text, const std::string &from, const std::string &to)
  {
    const auto position = text.find(from);
    if (position == std::string::npos)
      throw std::runtime_error("test set-up: <" + from + "> not found");
    return text.substr(0, position) + to + text.substr(position + from.size());
  }

  inline void expect_failure(const std::string &what, const std::string &scene, const std::vector<std::string> &words,
                      const std::vector<std::string> &options = {})
  {
    const auto result = run_scene(scene, "bad_input.prm", options);
    bool       named  = true;
    for (const auto &w : words)
      named = named && result.errors.find(w) != std::string::npos;
    out() << what << ": exit status " << result.status << ", message names " << join_words(words) << ": "
          << (named ? "yes" : "NO") << std::endl;
    if (!named && is_root())
      std::cerr << result.errors << std::endl;
  }
} // namespace valsalva::testing
