#pragma once
/**
 * Units. Valsalva computes in CGS (cm, g, s; dyn/cm^2 for pressure, poise for viscosity).
 * Clinical quantities (mmHg, ml, ml/s) are converted here, once, at the program's edges.
 */
namespace valsalva::units
{
  /// 1 mmHg in dyn/cm^2 (133.322 Pa).
  constexpr double mmHg = 1333.2239;
  /// 1 ml in cm^3.
  constexpr double ml = 1.0;
  /// 1 kPa in dyn/cm^2.
  constexpr double kPa = 1.0e4;
  /// 1 centipoise in poise (g/(cm s)).
  constexpr double centipoise = 1.0e-2;

  inline double mmHg_to_cgs(const double p) { return p * mmHg; }
  inline double cgs_to_mmHg(const double p) { return p / mmHg; }
  /// A resistance in mmHg s/ml to dyn s/cm^5.
  inline double resistance_to_cgs(const double r) { return r * mmHg / ml; }
  /// A compliance in ml/mmHg to cm^5/dyn.
  inline double compliance_to_cgs(const double c) { return c * ml / mmHg; }
} // namespace valsalva::units
