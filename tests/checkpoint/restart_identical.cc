// A run of 2N steps and a run of N steps plus a restart to 2N give identical results.
// Expected values come from what a restart must be, not from a recorded run:
//  - same number of ranks: bit for bit. Every number of the time series (all columns but the
//    wall time) and of the final checkpoint's state (parts' positions and velocities, the
//    circulation states, the fluid fields' norms, all with 17 digits) must be equal, and the
//    restarted series must hold each step 0..2N exactly once.
//  - other number of ranks (the 2-rank variant: a 1-rank checkpoint continued on 2 ranks, and a
//    2-rank checkpoint continued on 1): to the solver's tolerance. The linear solves stop at a
//    relative residual of 1e-8, and a different partition sums in another order, so the
//    kinetic energy must agree to 1e-6 and the walls' largest displacement (a small difference
//    of positions) to 1e-5, relative.
// An earlier run's checkpoints in the output folder must not disturb a fresh run.
// The same holds with Coupling/Position update = BDF2, whose step needs the parts' positions one
// step back (chi^{n-1}): a checkpoint that lost them would restart with a first-order step and
// the restarted series would differ from step 4 on. A restart with a new time step must not use
// chi^{n-1} (taken with the old step; the fluid's first step is BDF1 then too): it must equal,
// bit for bit, a restart from the same checkpoint with chi^{n-1} removed. Its fields must fall
// every Field output interval (2) of the new steps counted from the restart (0.75 ms): at 1, 1.25
// and 1.5 ms, not at the steps' numbers counted from the start (0.875, 1.125, 1.375 ms).
// The scene (checkpoint_scene.h) has a refined mesh, immersed tethered parts and circulation
// models; N = 3 steps of 0.25 ms, with a checkpoint every 3 steps: the checkpoint step is also a
// refinement step, and the last step of the short run refines too.
#include "checkpoint_scene.h"

#include <algorithm>
#include <cmath>

using namespace valsalva::testing;

namespace
{
  /// Runs a scene on the ranks of @p comm only (rank 0 of MPI_COMM_WORLD writes the file).
  int run_on(const MPI_Comm comm, const std::string &prm_text, const std::string &file_name,
             const std::vector<std::string> &options)
  {
    std::ofstream(file_name) << prm_text;
    std::vector<std::string> arguments = options;
    arguments.push_back(file_name);
    std::ostringstream log, errors;
    const int          status = valsalva::run_arguments(arguments, log, errors, comm);
    if (status != 0)
      std::cerr << errors.str() << std::endl;
    return status;
  }

  /// The timestep attributes of a .pvd file, in order.
  std::vector<std::string> pvd_times(const std::string &file_name)
  {
    const std::string        text = read_file(file_name);
    const std::regex         timestep("timestep=\"([^\"]*)\"");
    std::vector<std::string> times;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), timestep); it != std::sregex_iterator(); ++it)
      times.push_back((*it)[1]);
    return times;
  }

  /// The checkpoint scene with the parts moved by BDF2 positions.
  std::string with_bdf2_positions(const std::string &scene)
  {
    return replace(scene, "subsection Coupling\n", "subsection Coupling\n  set Position update = BDF2\n");
  }

  /// A straight run of 6 steps against 3 steps plus a restart to 6, in folders straight<suffix>
  /// and restarted<suffix>; @p scene makes the scene text from (output folder, steps).
  template <typename Scene>
  void check_restart_identical(const std::string &suffix, const Scene &scene)
  {
    const std::string straight = "straight" + suffix, restarted = "restarted" + suffix;
    out() << "straight run of 6 steps: exit status " << run_scene(scene(straight, 6), straight + ".prm").status
          << std::endl;
    out() << "run of 3 steps: exit status " << run_scene(scene(restarted, 3), restarted + ".prm").status << std::endl;
    out() << "restart to 6 steps: exit status "
          << run_scene(scene(restarted, 6), restarted + ".prm", {"--restart", restarted}).status << std::endl;

    const auto steps = series_steps(restarted + "/timeseries.csv");
    bool       once  = steps.size() == 7;
    for (unsigned int i = 0; once && i < steps.size(); ++i)
      once = steps[i] == i;
    out() << "restarted series holds steps 0..6 once each: " << yes_no(once) << std::endl;
    out() << "time series identical bit for bit: "
          << yes_no(series_without_wall_time(straight + "/timeseries.csv") ==
                    series_without_wall_time(restarted + "/timeseries.csv"))
          << std::endl;
    out() << "state at step 6 identical bit for bit: "
          << yes_no(state_lines(straight + "/checkpoints/step-000006/state.txt", false) ==
                    state_lines(restarted + "/checkpoints/step-000006/state.txt", false))
          << std::endl;
  }

  /// A copy of checkpoint folder @p from without the parts' chi^{n-1} (state.txt's "previous
  /// displacement" lines), as a midpoint run writes it; on rank 0 of MPI_COMM_WORLD.
  void copy_without_previous_displacements(const std::string &from, const std::string &to)
  {
    if (is_root())
      {
        std::filesystem::remove_all(to);
        std::filesystem::copy(from, to, std::filesystem::copy_options::recursive);
        std::istringstream lines(read_file(from + "/state.txt"));
        std::ofstream      state(to + "/state.txt");
        for (std::string line; std::getline(lines, line);)
          if (line.find("previous displacement") == std::string::npos)
            state << line << '\n';
      }
    MPI_Barrier(MPI_COMM_WORLD);
  }

  double relative_difference(const double a, const double b)
  {
    return std::abs(a - b) / std::max(std::abs(a), std::abs(b));
  }

  void compare_to_tolerance(const std::string &what, const std::string &series, const std::string &reference)
  {
    auto c = read_csv_columns(series), r = read_csv_columns(reference);
    out() << what << ": steps " << c["step"].front() << ".." << c["step"].back() << std::endl;
    out() << "  kinetic energy at step 6 within 1e-6: "
          << yes_no(relative_difference(c["kinetic_energy"].back(), r["kinetic_energy"].back()) < 1e-6) << std::endl;
    out() << "  walls' largest displacement within 1e-5: "
          << yes_no(relative_difference(c["lower_max_displacement"].back(), r["lower_max_displacement"].back()) < 1e-5 &&
                    relative_difference(c["upper_max_displacement"].back(), r["upper_max_displacement"].back()) < 1e-5)
          << std::endl;
    out() << "  Windkessel pressure within 1e-6: "
          << yes_no(relative_difference(c["P_wk"].back(), r["P_wk"].back()) < 1e-6) << std::endl;
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  remove_folders({"straight", "restarted", "straight_bdf2", "restarted_bdf2", "without_previous_bdf2", "halved_bdf2",
                  "halved_without_previous_bdf2", "one_to_two", "two_to_one"});

  // An earlier, longer run in the same folder leaves newer checkpoints (9 and 12): the straight run
  // must not mistake them for its own.
  out() << "earlier run of 12 steps in the same folder: exit status "
        << run_scene(checkpoint_scene("straight", 12, 3), "straight.prm").status << std::endl;
  check_restart_identical("", [](const std::string &folder, const unsigned int n) {
    return checkpoint_scene(folder, n, 3);
  });
  // The short run also wrote the fields of its last step (3); otherwise the records are the same.
  const auto straight_times = pvd_times("straight/fluid.pvd"), restarted_times = pvd_times("restarted/fluid.pvd");
  auto       expected_times = straight_times;
  expected_times.insert(expected_times.begin() + 2, "0.00075");
  out() << "fluid.pvd: the straight run's outputs and step 3's, each once, in order: "
        << yes_no(restarted_times == expected_times) << std::endl;

  out() << "BDF2 positions:" << std::endl;
  check_restart_identical("_bdf2", [](const std::string &folder, const unsigned int n) {
    return with_bdf2_positions(checkpoint_scene(folder, n, 3));
  });
  // Else the entry was not taken and the check above only repeats the first.
  out() << "its series differs from the midpoint run's: "
        << yes_no(series_without_wall_time("straight_bdf2/timeseries.csv") != series_without_wall_time("straight/timeseries.csv"))
        << std::endl;
  const auto halved = [](const std::string &folder) {
    return replace(with_bdf2_positions(checkpoint_scene(folder, 6, 3)), "set Time step = 0.00025", "set Time step = 0.000125");
  };
  copy_without_previous_displacements("restarted_bdf2/checkpoints/step-000003", "without_previous_bdf2");
  out() << "restarts at step 3 with half the time step: exit status "
        << run_scene(halved("halved_bdf2"), "halved_bdf2.prm", {"--restart", "restarted_bdf2/checkpoints/step-000003"}).status
        << ", without chi^{n-1}: exit status "
        << run_scene(halved("halved_without_previous_bdf2"), "halved_without_previous_bdf2.prm",
                     {"--restart", "without_previous_bdf2"})
             .status
        << std::endl;
  out() << "  the two identical bit for bit (chi^{n-1} of the old step not used): "
        << yes_no(series_without_wall_time("halved_bdf2/timeseries.csv") ==
                  series_without_wall_time("halved_without_previous_bdf2/timeseries.csv"))
        << std::endl;
  std::vector<double> halved_times;
  for (const auto &time : pvd_times("halved_bdf2/fluid.pvd"))
    if (std::stod(time) > 0.00075 + 1e-12)
      halved_times.push_back(std::stod(time));
  const std::vector<double> every_two_new_steps = {0.001, 0.00125, 0.0015};
  out() << "  its fields every 2 new steps from the restart (1, 1.25, 1.5 ms): "
        << yes_no(halved_times.size() == every_two_new_steps.size() &&
                  std::equal(halved_times.begin(), halved_times.end(), every_two_new_steps.begin(),
                             [](const double a, const double b) { return std::abs(a - b) < 1e-12; }))
        << std::endl;

  if (n_ranks == 2)
    {
      // 1 rank -> 2 ranks: rank 0 alone writes a checkpoint at step 4, both ranks continue.
      if (is_root())
        out() << "run of 3 steps on 1 rank: exit status "
              << run_on(MPI_COMM_SELF, checkpoint_scene("one_to_two", 3, 3), "one_to_two_start.prm", {}) << std::endl;
      MPI_Barrier(MPI_COMM_WORLD);
      out() << "its restart on 2 ranks: exit status "
            << run_scene(checkpoint_scene("one_to_two", 6, 3), "one_to_two.prm", {"--restart", "one_to_two"}).status
            << std::endl;
      compare_to_tolerance("1 rank -> 2 ranks", "one_to_two/timeseries.csv", "straight/timeseries.csv");
      // 2 ranks -> 1 rank: the 2-rank checkpoint of step 4, continued by rank 0 alone.
      if (is_root())
        {
          out() << "restart of the 2-rank checkpoint on 1 rank: exit status "
                << run_on(MPI_COMM_SELF, checkpoint_scene("two_to_one", 6, 3), "two_to_one.prm",
                          {"--restart", "restarted/checkpoints/step-000003"})
                << std::endl;
          compare_to_tolerance("2 ranks -> 1 rank", "two_to_one/timeseries.csv", "straight/timeseries.csv");
        }
      MPI_Barrier(MPI_COMM_WORLD);
    }
}
