#include <valsalva/base/units.h>
#include <valsalva/circulation/boundary_models.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <cmath>

namespace valsalva::circulation
{
  double BoundaryModel::ramp(const double t) const
  {
    if (ramp_time_ <= 0 || t >= ramp_time_)
      return 1.0;
    return t <= 0 ? 0.0 : 0.5 * (1 - std::cos(dealii::numbers::PI * t / ramp_time_));
  }

  PressureSource::PressureSource(std::unique_ptr<Waveform> waveform, const double unit, const double resistance,
                                 const double ramp_time)
    : BoundaryModel(ramp_time)
    , waveform_(std::move(waveform))
    , unit_(unit)
    , resistance_(resistance)
  {}

  void PressureSource::start(const double t0)
  {
    source_pressure_  = unit_ * waveform_->value(t0);
    imposed_pressure_ = ramp(t0) * source_pressure_;
  }

  PressureLaw PressureSource::pressure_law(const double t_new, const double, const bool implicit) const
  {
    // P_in = P_LV - R_src Q_in = P_LV + R_src Q (Q outward).
    const double r = ramp(t_new);
    const double p = unit_ * waveform_->value(t_new);
    last_law_      = implicit ? PressureLaw{r * p, r * resistance_} : PressureLaw{r * (p + resistance_ * flux_), 0.0};
    return last_law_;
  }

  void PressureSource::accept(const double t_new, const double, const double flux)
  {
    flux_             = flux;
    source_pressure_  = unit_ * waveform_->value(t_new);
    imposed_pressure_ = last_law_.at(flux);
  }

  std::vector<double> PressureSource::quantity_values() const
  {
    return {units::cgs_to_mmHg(source_pressure_), units::cgs_to_mmHg(imposed_pressure_), -flux_ / units::ml};
  }

  namespace
  {
    void check_state_size(const std::vector<double> &s, const std::size_t n, const char *model)
    {
      AssertThrow(s.size() == n, dealii::ExcMessage(std::string("The checkpoint's state of a ") + model + " has " +
                                                    std::to_string(s.size()) + " numbers instead of " +
                                                    std::to_string(n) + "."));
    }
  } // namespace

  void PressureSource::set_state(const std::vector<double> &s)
  {
    check_state_size(s, 3, "pressure source");
    flux_             = s[0];
    source_pressure_  = s[1];
    imposed_pressure_ = s[2];
  }

  void WindkesselOutlet::set_state(const std::vector<double> &s)
  {
    check_state_size(s, 3, "Windkessel");
    flux_             = s[0];
    imposed_pressure_ = s[1];
    windkessel_.set_pressure(s[2]);
  }

  WindkesselOutlet::WindkesselOutlet(const ThreeElementWindkessel &windkessel, const double ramp_time)
    : BoundaryModel(ramp_time)
    , windkessel_(windkessel)
    , imposed_pressure_(windkessel.pressure())
  {}

  PressureLaw WindkesselOutlet::pressure_law(const double t_new, const double dt, const bool implicit) const
  {
    const double r = ramp(t_new);
    if (implicit)
      {
        const PressureLaw law = windkessel_.outlet_pressure_law(dt, flux_);
        last_law_             = {r * law.offset, r * law.resistance};
      }
    else // lagged: the state and flux of the last step
      last_law_ = {r * windkessel_.outlet_pressure(flux_), 0.0};
    return last_law_;
  }

  void WindkesselOutlet::accept(const double, const double dt, const double flux)
  {
    imposed_pressure_ = last_law_.at(flux);
    windkessel_.advance(dt, flux_, flux);
    flux_ = flux;
  }

  std::vector<double> WindkesselOutlet::quantity_values() const
  {
    return {units::cgs_to_mmHg(imposed_pressure_), units::cgs_to_mmHg(windkessel_.pressure()), flux_ / units::ml};
  }
} // namespace valsalva::circulation
