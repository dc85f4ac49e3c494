// The two position updates of the explicit coupling (Coupling/Position update) on a tethered
// oscillator: a disk of radius 0.2 cm (the pressurized-ring scene's box, fluid and kernel)
// shifted by 0.02 cm and tethered with kappa = 25 kPa/cm^2, dt = 5e-4 s, for 0.1 s (5 periods).
//
// Expected values: the linear analysis of the two schemes with the fluid's BDF2 (doc/coupling.md,
// "Position update"). For an oscillator of frequency omega the amplitude grows by
// exp((omega dt)^2 / 4) per step with the midpoint positions and by exp(-(omega dt)^4 / 4) with
// BDF2 ones (to 2 % for omega dt <= 0.3), on top of the fluid's viscous damping, which both share.
//  1. At nu = 0.2 cm^2/s, where viscosity damps both: the two oscillate at the same period
//     (within 2 %), and the midpoint run's amplitude decays more slowly, by omega^2 dt / 4 per
//     second with omega from the measured period. The rates come from the peaks of the largest
//     nodal displacement, which holds the disk's deformation too: within 50 %.
//  2. At nu = 0.04 cm^2/s (blood's), the hard case: BDF2 runs its 200 steps with a decaying
//     amplitude; the midpoint rule grows until the stability guard stops it (the guard's message
//     names the part and the time step), as the analysis predicts once the viscous damping is
//     below (omega dt)^2 / 4 per step for some mode.
#include "coupled_rings.h"

#include <cmath>

using namespace valsalva::testing;

namespace
{
  std::string tethered_disk(const std::string &position_update, const std::string &viscosity)
  {
    std::string scene = ring_scene("prm/benchmarks/pressurized_ring_2d.prm", "output_position_update", "0.1");
    scene = with_initial_displacement(scene, "0.02; 0");
    scene = replace(scene, "set Generator           = hyper_shell", "set Generator           = hyper_ball");
    scene = replace(scene, "set Generator arguments = 0.5, 0.5 : 0.15 : 0.2 : 16 : true", "set Generator arguments = 0.5, 0.5 : 0.2 : true");
    scene = replace(scene, "set Viscosity = 0.2", "set Viscosity = " + viscosity);
    scene = replace(scene, "set Field output interval = 50", "set Field output interval = 0");
    scene = replace(scene, "subsection Coupling\n", "subsection Coupling\n  set Position update = " + position_update + "\n");
    return with_tether(scene, "25");
  }

  struct Oscillation
  {
    double growth_rate = 0; ///< 1/s, of the amplitude
    double period      = 0; ///< s
  };

  /// From the local maxima of the largest displacement after 0.01 s (one per half period): the
  /// least-squares slope of their logarithm against time, and twice their mean spacing.
  Oscillation measure(const std::vector<double> &t, const std::vector<double> &d)
  {
    std::vector<double> tp, lp;
    for (std::size_t i = 1; i + 1 < d.size(); ++i)
      if (d[i] > d[i - 1] && d[i] >= d[i + 1] && t[i] > 0.01)
        {
          tp.push_back(t[i]);
          lp.push_back(std::log(d[i]));
        }
    Oscillation o;
    if (tp.size() < 4)
      return o;
    const double n = tp.size();
    double       st = 0, sl = 0, stt = 0, stl = 0;
    for (std::size_t k = 0; k < tp.size(); ++k)
      {
        st += tp[k];
        sl += lp[k];
        stt += tp[k] * tp[k];
        stl += tp[k] * lp[k];
      }
    o.growth_rate = (n * stl - st * sl) / (n * stt - st * st);
    o.period      = 2 * (tp.back() - tp.front()) / (n - 1);
    return o;
  }

  /// Runs the scene and measures its oscillation (none if the run failed).
  Oscillation run(const std::string &position_update, const std::string &viscosity)
  {
    out() << position_update << ", nu = " << viscosity << ": ";
    if (run_scene_reporting_status(tethered_disk(position_update, viscosity), "position_update.prm").status != 0)
      return {};
    auto c = read_csv_columns("output_position_update/timeseries.csv");
    out() << "steps: " << c["step"].size() - 1 << std::endl;
    return measure(c["time"], c["ring_max_displacement"]);
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const double dt = 5e-4;

  const Oscillation mid = run("midpoint", "0.2"), bdf2 = run("BDF2", "0.2");
  const double      omega     = 2 * M_PI / bdf2.period;
  const double      predicted = omega * omega * dt / 4;
  if (is_root()) // the measured figures (not compared)
    std::cerr << "omega dt " << omega * dt << ", growth rates (1/s): midpoint " << mid.growth_rate << ", BDF2 "
              << bdf2.growth_rate << ", predicted difference " << predicted << ", periods " << mid.period << " "
              << bdf2.period << std::endl;
  out() << "omega dt in [0.1, 0.3] (the analysis' range): " << yes_no(omega * dt > 0.1 && omega * dt < 0.3) << std::endl;
  check_range("period ratio, midpoint / BDF2", mid.period / bdf2.period, 0.98, 1.02);
  check_range("growth rate difference / (omega^2 dt / 4)", (mid.growth_rate - bdf2.growth_rate) / predicted, 0.5, 1.5);

  const Oscillation blood = run("BDF2", "0.04");
  check_range("BDF2 at nu = 0.04: growth rate (1/s)", blood.growth_rate, -1e3, -1);
  expect_failure("midpoint at nu = 0.04", tethered_disk("midpoint", "0.04"), {"Stability guard", "part ring", "Time stepping/Time step"});
}
