// The three-element Windkessel integrator against its exact solution.
// C dP/dt = Q - P/R_p has, for constant Q, P(t) = Q R_p + (P0 - Q R_p) exp(-t/tau), and for
// Q = Q0 sin(w t), P(t) = A sin(w t) + B cos(w t) + (P0 - B) exp(-t/tau) with
// A = Q0 R_p / (1 + w^2 tau^2), B = -w tau A, tau = R_p C (solved by hand from the ODE).
// The trapezoidal rule is second order: the errors at t = 1 s must fall by 4 when dt halves
// (observed rate in [1.9, 2.1]). A property too: the implicit outlet-pressure law evaluated at
// the new flow equals P_wk + R_c Q after the step (the implicit coupling relies on it).
// Parameters: the "Type A" values in clinical units (mmHg, ml/s), which the class takes as is.
// Also the boundary models' start-up ramp, 1/2 (1 - cos(pi t / T_ramp)): the imposed pressure
// is 0, 1/2 and 1 of the unramped one at t = 0, T_ramp/2 and T_ramp (by its definition), and a
// source's implicit law evaluated at the last flux equals its explicit (lagged) law.
#include <valsalva/circulation/boundary_models.h>
#include <valsalva/circulation/windkessel.h>

#include "../tests.h"

#include <cmath>
#include <functional>

using namespace valsalva::testing;
using namespace valsalva::circulation;

namespace
{
  constexpr double Rc = 0.033, Rp = 0.79, C = 1.75, P0 = 80, tau = Rp * C;

  double integrate(const std::function<double(double)> &Q, const double dt, double &law_mismatch)
  {
    ThreeElementWindkessel wk(Rc, Rp, C, P0);
    const unsigned int     n = static_cast<unsigned int>(std::round(1.0 / dt));
    for (unsigned int k = 0; k < n; ++k)
      {
        const auto law = wk.outlet_pressure_law(dt, Q(k * dt));
        wk.advance(dt, Q(k * dt), Q((k + 1) * dt));
        law_mismatch = std::max(law_mismatch, std::abs(law.at(Q((k + 1) * dt)) - wk.outlet_pressure(Q((k + 1) * dt))));
      }
    return wk.pressure();
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const double Q_constant = 100, Q0 = 300, w = 2 * M_PI / 0.8;
  const double exact_constant = Q_constant * Rp + (P0 - Q_constant * Rp) * std::exp(-1 / tau);
  const double A = Q0 * Rp / (1 + w * w * tau * tau), B = -w * tau * A;
  const double exact_sine = A * std::sin(w) + B * std::cos(w) + (P0 - B) * std::exp(-1 / tau);

  for (const auto &[name, flow, exact] :
       std::vector<std::tuple<std::string, std::function<double(double)>, double>>{
         {"constant Q", [&](double) { return Q_constant; }, exact_constant},
         {"sinusoidal Q", [&](double t) { return Q0 * std::sin(w * t); }, exact_sine}})
    {
      out() << name << std::endl;
      double last_error = 0, mismatch = 0;
      for (const double dt : {0.04, 0.02, 0.01, 0.005})
        {
          const double error = std::abs(integrate(flow, dt, mismatch) - exact);
          if (last_error > 0)
            check_range("  rate from dt = " + std::to_string(2 * dt).substr(0, 5), std::log2(last_error / error), 1.9, 2.1);
          last_error = error;
        }
      check_range("  error at dt = 0.005 (mmHg)", last_error, 0, 1e-2);
      check_range("  implicit law minus P_wk + R_c Q after the step", mismatch, 0, 1e-10);
    }

  {
    const ThreeElementWindkessel wk(Rc, Rp, C, P0);
    const WindkesselOutlet       ramped(wk, 0.2), unramped(wk, 0);
    for (const double t : {0.0, 0.1, 0.2, 0.3})
      {
        const double ratio = ramped.pressure_law(t, 0.01, false).at(0) / unramped.pressure_law(t, 0.01, false).at(0);
        const double expected = t >= 0.2 ? 1.0 : 0.5 * (1 - std::cos(M_PI * t / 0.2));
        check_range("ramp factor at t = " + std::to_string(t).substr(0, 3), ratio, expected - 1e-12, expected + 1e-12);
      }
    PressureSource source(std::make_unique<TabulatedWaveform>(std::vector<double>{0, 1}, std::vector<double>{10, 20},
                                                              TabulatedWaveform::Interpolation::linear),
                          1.0, 0.05, 0);
    source.pressure_law(0.1, 0.01, false);
    source.accept(0.1, 0.01, 40.0);
    const double explicit_pressure = source.pressure_law(0.2, 0.01, false).at(0);
    const double implicit_pressure = source.pressure_law(0.2, 0.01, true).at(40.0);
    check_range("source: implicit law at the last flux minus explicit law", implicit_pressure - explicit_pressure, -1e-12, 1e-12);
    check_range("source: P = P_LV + R_src Q at t = 0.2, Q = 40", explicit_pressure, 12 + 0.05 * 40 - 1e-12, 12 + 0.05 * 40 + 1e-12);
  }
}
