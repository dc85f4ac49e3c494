#pragma once
/**
 * Periodic waveforms (a pressure in time, say), from a CSV table, a Fourier-coefficient file or
 * an expression in t. Values are in the unit the scene names; the caller converts.
 *
 *   Type = table:      a CSV file of "time, value" rows (lines starting with '#' and a header
 *                      line are skipped), interpolated linearly or by a monotone cubic
 *                      (Fritsch-Carlson, no overshoot); the period is the table's time span.
 *   Type = fourier:    line 1 N, line 2 period L, line 3 a_0, then N lines "a_n b_n";
 *                      f(t) = a_0 + sum a_n cos(2 pi n t / L) + b_n sin(2 pi n t / L).
 *   Type = expression: a muParser expression in t (pi is defined); periodic if Period > 0.
 */
#include <deal.II/base/parameter_handler.h>

#include <memory>
#include <string>
#include <vector>

namespace valsalva::circulation
{
  class Waveform
  {
  public:
    virtual ~Waveform()                      = default;
    virtual double value(const double t) const = 0;
    /// Length of one period in s (0: not periodic).
    virtual double period() const = 0;
  };

  /// Piecewise linear or monotone cubic interpolation of (time, value) samples, repeated with
  /// the samples' time span as period.
  class TabulatedWaveform : public Waveform
  {
  public:
    enum class Interpolation
    {
      linear,
      monotone_cubic
    };
    TabulatedWaveform(std::vector<double> times, std::vector<double> values, const Interpolation interpolation);
    /// Reads "time, value" rows from @p filename; @p entry names the prm entry in errors.
    static std::unique_ptr<TabulatedWaveform> from_csv(const std::string &entry, const std::string &filename,
                                                       const Interpolation interpolation);
    double value(const double t) const override;
    double period() const override { return times_.back() - times_.front(); }

  private:
    std::vector<double> times_, values_, slopes_;
    Interpolation       interpolation_;
  };

  class FourierWaveform : public Waveform
  {
  public:
    FourierWaveform(const double period, const double a0, std::vector<double> a, std::vector<double> b);
    static std::unique_ptr<FourierWaveform> from_file(const std::string &entry, const std::string &filename);
    double value(const double t) const override;
    double period() const override { return period_; }

  private:
    double              period_, a0_;
    std::vector<double> a_, b_;
  };

  /// The entries of one waveform inside the current subsection, and the waveform they make.
  struct WaveformParameters
  {
    std::string type = "table"; ///< table | fourier | expression
    std::string file;
    std::string interpolation = "monotone-cubic";
    std::string expression    = "0";
    double      period        = 0;

    static void declare_parameters(dealii::ParameterHandler &prm, const std::string &default_file);
    /// @p path is the subsection path, used in error messages.
    void parse_parameters(dealii::ParameterHandler &prm, const std::string &path);
    std::unique_ptr<Waveform> make_waveform() const;

    std::string path_;
  };
} // namespace valsalva::circulation
