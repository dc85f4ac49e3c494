// Waveforms: properties that must hold, and the shipped LV waveform in its two forms.
//  - Tabulated (linear and monotone cubic) reproduce their samples and repeat with the table's
//    span as period.
//  - The monotone cubic (Fritsch-Carlson with Fritsch-Butland slopes) never leaves the range of
//    monotone data (a step), where an ordinary cubic spline overshoots.
//  - Interpolating sin(2 pi t) from N samples: the maximum error of both falls at least as h^2
//    (observed rates; linear: 2; the monotone cubic is third order between extrema but its
//    slopes are limited at extrema, where its maximum error is second order).
//  - An expression waveform with a period repeats.
//  - data/circulation: the Fourier file is a 40-harmonic fit of the CSV table (data README);
//    they agree to within 1% of the peak pressure (142 mmHg).
#include <valsalva/circulation/waveform.h>

#include "../tests.h"

using namespace valsalva::testing;
using namespace valsalva::circulation;

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  using I = TabulatedWaveform::Interpolation;

  for (const auto interpolation : {I::linear, I::monotone_cubic})
    {
      const std::string name = interpolation == I::linear ? "linear" : "monotone cubic";
      const TabulatedWaveform w({0, 0.1, 0.3, 0.4}, {1, 5, 2, 1}, interpolation);
      double sample_error = 0, period_error = 0;
      for (const auto &[t, v] : std::vector<std::pair<double, double>>{{0, 1}, {0.1, 5}, {0.3, 2}, {0.4, 1}})
        sample_error = std::max(sample_error, std::abs(w.value(t) - v));
      for (double t = 0; t < 0.4; t += 0.0137)
        period_error = std::max({period_error, std::abs(w.value(t + 0.4) - w.value(t)), std::abs(w.value(t - 0.8) - w.value(t))});
      check_range(name + ": largest error at the samples", sample_error, 0, 1e-12);
      check_range(name + ": largest change over one period", period_error, 0, 1e-12);

      const TabulatedWaveform step({0, 1, 2, 3, 4}, {0, 0, 1, 1, 0}, interpolation);
      double low = 1e9, high = -1e9;
      for (double t = 0; t <= 4; t += 0.001)
        {
          low  = std::min(low, step.value(t));
          high = std::max(high, step.value(t));
        }
      check_range(name + ": minimum on step data", low, -1e-12, 1e-12);
      check_range(name + ": maximum on step data", high, 1 - 1e-12, 1 + 1e-12);

      double last = 0;
      for (const unsigned int n : {16, 32, 64, 128})
        {
          std::vector<double> t(n + 1), v(n + 1);
          for (unsigned int k = 0; k <= n; ++k)
            {
              t[k] = double(k) / n;
              v[k] = std::sin(2 * M_PI * t[k]);
            }
          const TabulatedWaveform s(t, v, interpolation);
          double error = 0;
          for (double x = 0; x < 1; x += 0.000731)
            error = std::max(error, std::abs(s.value(x) - std::sin(2 * M_PI * x)));
          if (last > 0)
            {
              const double rate = std::log2(last / error);
              check_range(name + ": rate for sin, N = " + std::to_string(n), rate, 1.9, 2.1);
            }
          last = error;
        }
    }

  {
    WaveformParameters p;
    p.type       = "expression";
    p.expression = "100*sin(2*pi*t)";
    p.period     = 0.5;
    const auto w = p.make_waveform();
    check_range("expression: value at t = 0.125 + 2 periods", w->value(1.125), 100 * std::sin(M_PI / 4) - 1e-12,
                100 * std::sin(M_PI / 4) + 1e-12);
  }

  {
    const std::string data = std::string(VALSALVA_SOURCE_DIR) + "/data/circulation/lv_pressure_idealized";
    const auto table   = TabulatedWaveform::from_csv("table", data + ".csv", I::monotone_cubic);
    const auto fourier = FourierWaveform::from_file("fourier", data + ".fourier");
    check_range("LV waveform: table period (s)", table->period(), 0.8 - 1e-12, 0.8 + 1e-12);
    check_range("LV waveform: Fourier period (s)", fourier->period(), 0.8 - 1e-12, 0.8 + 1e-12);
    double difference = 0, peak = 0;
    for (double t = 0; t < 0.8; t += 0.0005)
      {
        difference = std::max(difference, std::abs(table->value(t) - fourier->value(t)));
        peak       = std::max(peak, table->value(t));
      }
    check_range("LV waveform: peak (mmHg)", peak, 141, 143);
    check_range("LV waveform: largest table - Fourier difference / peak", difference / peak, 0, 0.01);
  }
}
