#pragma once
/**
 * The three-element ("RCR", Stergiopulos "Type A") Windkessel, in CGS units:
 *
 *   C dP_wk/dt = Q - (P_wk - P_distal) / R_p,    P_out = P_wk + R_c Q,
 *
 * with Q the flow into it (the outward flux of the fluid's outlet). Integrated with the
 * trapezoidal rule (second order, A-stable): over a step of dt with Q_old and Q_new,
 *
 *   P_wk,new = a P_wk,old + b (Q_old + Q_new) + c.
 *
 * Because this is affine in Q_new, the outlet pressure at the end of the step is too:
 * P_out = (R_c + b) Q_new + a P_wk,old + b Q_old + c, which is what implicit coupling imposes.
 */
namespace valsalva::circulation
{
  /// A pressure that depends on the outward flux Q of a boundary: P = offset + resistance Q.
  struct PressureLaw
  {
    double offset     = 0; ///< dyn/cm^2
    double resistance = 0; ///< dyn s/cm^5
    double at(const double flux) const { return offset + resistance * flux; }
  };

  class ThreeElementWindkessel
  {
  public:
    /// Resistances in dyn s/cm^5, compliance in cm^5/dyn, pressures in dyn/cm^2.
    ThreeElementWindkessel(const double characteristic_resistance, const double peripheral_resistance,
                           const double compliance, const double initial_pressure, const double distal_pressure = 0);

    /// P_wk after one trapezoidal step of @p dt with inflow @p flow_old then @p flow_new; the
    /// state advances.
    double advance(const double dt, const double flow_old, const double flow_new);
    /// The outlet pressure at the end of a step of @p dt as a function of the new flow.
    PressureLaw outlet_pressure_law(const double dt, const double flow_old) const;

    double pressure() const { return pressure_; } ///< P_wk
    void   set_pressure(const double p) { pressure_ = p; } ///< a restarted run's state
    double outlet_pressure(const double flow) const { return pressure_ + characteristic_resistance_ * flow; }
    double characteristic_resistance() const { return characteristic_resistance_; }

  private:
    struct StepCoefficients
    {
      double a, b, c;
    };
    StepCoefficients coefficients(const double dt) const;

    double characteristic_resistance_, peripheral_resistance_, compliance_, distal_pressure_;
    double pressure_;
  };
} // namespace valsalva::circulation
