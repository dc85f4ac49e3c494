#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/circulation/waveform.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/numbers.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace valsalva::circulation
{
  using namespace dealii;

  namespace
  {
    /// t mapped into [start, start + period).
    double wrap(const double t, const double start, const double period)
    {
      if (period <= 0)
        return t;
      const double s = std::fmod(t - start, period);
      return start + (s < 0 ? s + period : s);
    }

    /// Fritsch-Butland slope at a sample between secants d0 (left) and d1 (right), spacings
    /// h0 and h1: zero at an extremum, else a weighted harmonic mean; keeps the cubic monotone.
    double monotone_slope(const double d0, const double d1, const double h0, const double h1)
    {
      if (d0 * d1 <= 0)
        return 0;
      return 3 * (h0 + h1) / ((2 * h1 + h0) / d0 + (h1 + 2 * h0) / d1);
    }

    class ExpressionWaveform : public Waveform
    {
    public:
      ExpressionWaveform(const std::string &entry, const std::string &expression, const double period)
        : period_(period)
      {
        try
          {
            function_.initialize("x,t", expression, {{"pi", numbers::PI}}, /*time_dependent=*/true);
            function_.value(Point<1>());
          }
        catch (...)
          {
            AssertThrow(false, ExcInvalidEntry(entry, expression, "it is not a valid expression in t (constants: pi)"));
          }
      }
      double value(const double t) const override
      {
        function_.set_time(wrap(t, 0, period_));
        return function_.value(Point<1>());
      }
      double period() const override { return period_; }

    private:
      double                          period_;
      mutable FunctionParser<1>       function_;
    };
  } // namespace

  TabulatedWaveform::TabulatedWaveform(std::vector<double> times, std::vector<double> values,
                                       const Interpolation interpolation)
    : times_(std::move(times))
    , values_(std::move(values))
    , interpolation_(interpolation)
  {
    const std::size_t n = times_.size();
    AssertThrow(n >= 2 && values_.size() == n, ExcSceneError("A waveform table needs at least two samples."));
    slopes_.assign(n, 0.0);
    if (interpolation_ == Interpolation::linear)
      return;
    std::vector<double> h(n - 1), d(n - 1);
    for (std::size_t k = 0; k + 1 < n; ++k)
      {
        h[k] = times_[k + 1] - times_[k];
        d[k] = (values_[k + 1] - values_[k]) / h[k];
      }
    for (std::size_t k = 1; k + 1 < n; ++k)
      slopes_[k] = monotone_slope(d[k - 1], d[k], h[k - 1], h[k]);
    // The table is one period: the first and last samples see the secants across the wrap.
    slopes_[0] = slopes_[n - 1] = monotone_slope(d[n - 2], d[0], h[n - 2], h[0]);
  }

  std::unique_ptr<TabulatedWaveform>
  TabulatedWaveform::from_csv(const std::string &entry, const std::string &filename, const Interpolation interpolation)
  {
    check_readable_file(entry, filename);
    std::ifstream       in(filename);
    std::vector<double> times, values;
    std::string         line;
    unsigned int        line_number = 0;
    while (std::getline(in, line))
      {
        ++line_number;
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#')
          continue;
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream row(line);
        double             t, v;
        if (!(row >> t >> v))
          {
            // One header line of column names is allowed before the data.
            AssertThrow(times.empty() && std::isalpha(static_cast<unsigned char>(line[first])),
                        ExcSceneError("The waveform file <" + filename + "> named by <" + entry + "> has an unreadable line " +
                                      std::to_string(line_number) + ": expected 'time, value'."));
            continue;
          }
        AssertThrow(times.empty() || t > times.back(),
                    ExcSceneError("The waveform file <" + filename + "> named by <" + entry + ">: times must increase (line " +
                                  std::to_string(line_number) + ")."));
        times.push_back(t);
        values.push_back(v);
      }
    AssertThrow(times.size() >= 2,
                ExcSceneError("The waveform file <" + filename + "> named by <" + entry + "> has fewer than two 'time, value' rows."));
    return std::make_unique<TabulatedWaveform>(std::move(times), std::move(values), interpolation);
  }

  double TabulatedWaveform::value(const double t) const
  {
    const double s = wrap(t, times_.front(), period());
    const auto   k = std::min<std::size_t>(std::upper_bound(times_.begin(), times_.end(), s) - times_.begin() - 1,
                                         times_.size() - 2);
    const double h = times_[k + 1] - times_[k];
    const double x = (s - times_[k]) / h;
    if (interpolation_ == Interpolation::linear)
      return (1 - x) * values_[k] + x * values_[k + 1];
    // Cubic Hermite on [t_k, t_k+1].
    const double h00 = (1 + 2 * x) * (1 - x) * (1 - x), h10 = x * (1 - x) * (1 - x);
    const double h01 = x * x * (3 - 2 * x), h11 = x * x * (x - 1);
    return h00 * values_[k] + h10 * h * slopes_[k] + h01 * values_[k + 1] + h11 * h * slopes_[k + 1];
  }

  FourierWaveform::FourierWaveform(const double period, const double a0, std::vector<double> a, std::vector<double> b)
    : period_(period)
    , a0_(a0)
    , a_(std::move(a))
    , b_(std::move(b))
  {}

  std::unique_ptr<FourierWaveform> FourierWaveform::from_file(const std::string &entry, const std::string &filename)
  {
    check_readable_file(entry, filename);
    std::ifstream in(filename);
    int           n      = -1;
    double        period = 0, a0 = 0;
    in >> n >> period >> a0;
    const std::string format = "expected N, the period, a_0, then N lines 'a_n b_n'";
    AssertThrow(in && n >= 0 && period > 0,
                ExcSceneError("The Fourier file <" + filename + "> named by <" + entry + "> does not start with N, period (> 0), a_0: " + format + "."));
    std::vector<double> a(n), b(n);
    for (int k = 0; k < n; ++k)
      AssertThrow(in >> a[k] >> b[k],
                  ExcSceneError("The Fourier file <" + filename + "> named by <" + entry + "> ends after " + std::to_string(k) +
                                " of its " + std::to_string(n) + " harmonics: " + format + "."));
    return std::make_unique<FourierWaveform>(period, a0, std::move(a), std::move(b));
  }

  double FourierWaveform::value(const double t) const
  {
    double       f     = a0_;
    const double omega = 2 * numbers::PI / period_;
    for (std::size_t k = 0; k < a_.size(); ++k)
      f += a_[k] * std::cos(omega * (k + 1) * t) + b_[k] * std::sin(omega * (k + 1) * t);
    return f;
  }

  void WaveformParameters::declare_parameters(ParameterHandler &prm, const std::string &default_file)
  {
    prm.declare_entry("Waveform type", "table", Patterns::Selection("table|fourier|expression"),
                      "table: CSV 'time, value' rows, one period; fourier: N, period, a_0, then N "
                      "lines 'a_n b_n'; expression: 'Waveform expression' in t.");
    prm.declare_entry("Waveform file", default_file, Patterns::Anything(),
                      "The table or Fourier file (a path relative to the working directory).");
    prm.declare_entry("Interpolation", "monotone-cubic", Patterns::Selection("linear|monotone-cubic"),
                      "Between table samples: linear, or a monotone (Fritsch-Carlson) cubic without overshoot.");
    prm.declare_entry("Waveform expression", "0", Patterns::Anything(), "For Waveform type = expression: a function of t.");
    prm.declare_entry("Waveform period", "0", Patterns::Double(0),
                      "For Waveform type = expression: repeat it with this period in s (0: not periodic).");
  }

  void WaveformParameters::parse_parameters(ParameterHandler &prm, const std::string &path)
  {
    path_         = path;
    type          = prm.get("Waveform type");
    file          = prm.get("Waveform file");
    interpolation = prm.get("Interpolation");
    expression    = prm.get("Waveform expression");
    period        = prm.get_double("Waveform period");
    if (type != "expression")
      check_readable_file(path + "/Waveform file", file);
  }

  std::unique_ptr<Waveform> WaveformParameters::make_waveform() const
  {
    if (type == "table")
      return TabulatedWaveform::from_csv(path_ + "/Waveform file", file,
                                         interpolation == "linear" ? TabulatedWaveform::Interpolation::linear :
                                                                     TabulatedWaveform::Interpolation::monotone_cubic);
    if (type == "fourier")
      return FourierWaveform::from_file(path_ + "/Waveform file", file);
    return std::make_unique<ExpressionWaveform>(path_ + "/Waveform expression", expression, period);
  }
} // namespace valsalva::circulation
