#include <valsalva/circulation/windkessel.h>

namespace valsalva::circulation
{
  ThreeElementWindkessel::ThreeElementWindkessel(const double characteristic_resistance,
                                                 const double peripheral_resistance, const double compliance,
                                                 const double initial_pressure, const double distal_pressure)
    : characteristic_resistance_(characteristic_resistance)
    , peripheral_resistance_(peripheral_resistance)
    , compliance_(compliance)
    , distal_pressure_(distal_pressure)
    , pressure_(initial_pressure)
  {}

  ThreeElementWindkessel::StepCoefficients ThreeElementWindkessel::coefficients(const double dt) const
  {
    // C (P1 - P0)/dt = (Q0 + Q1)/2 - ((P0 + P1)/2 - P_d)/R_p, solved for P1.
    const double diagonal = compliance_ / dt + 0.5 / peripheral_resistance_;
    return {(compliance_ / dt - 0.5 / peripheral_resistance_) / diagonal, 0.5 / diagonal,
            distal_pressure_ / peripheral_resistance_ / diagonal};
  }

  double ThreeElementWindkessel::advance(const double dt, const double flow_old, const double flow_new)
  {
    const auto k = coefficients(dt);
    pressure_    = k.a * pressure_ + k.b * (flow_old + flow_new) + k.c;
    return pressure_;
  }

  PressureLaw ThreeElementWindkessel::outlet_pressure_law(const double dt, const double flow_old) const
  {
    const auto k = coefficients(dt);
    return {k.a * pressure_ + k.b * flow_old + k.c, characteristic_resistance_ + k.b};
  }
} // namespace valsalva::circulation
