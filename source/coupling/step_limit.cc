#include <valsalva/base/units.h>
#include <valsalva/coupling/step_limit.h>

#include <cmath>
#include <sstream>

namespace valsalva::coupling
{
  namespace
  {
    /// What the 3D valve's leaflets (n = 12, meshed half open; doc/performance.md, "The leaflets'
    /// limit") ran at, in units of the estimate with each position update's constant. The
    /// estimate takes their stiffest patch, a few hot elements, and has been far too strict.
    std::string leaflets_measured(const bool bdf2_positions)
    {
      return bdf2_positions ? "with BDF2 positions they opened and ejected stably at up to 22 times it and closed at 11 "
                              "times it, while closures at 13 and 21 times it failed" :
                              "with midpoint positions they ran a whole beat at up to 14 times it through the opening, "
                              "the ejection and the closure, and 28 times it in diastole";
    }
  } // namespace

  double ThinWallStepLimit::time_scale() const
  {
    return std::sqrt(density * spacing * spacing * spacing / (modulus * thickness));
  }

  double ThinWallStepLimit::estimate() const
  {
    return fitted_constant() * time_scale();
  }

  double ThinWallStepLimit::midpoint_estimate() const
  {
    return midpoint_constant * time_scale();
  }

  bool ThinWallStepLimit::thin(const double half_support) const
  {
    return thickness > 0 && thickness < 2 * half_support * spacing;
  }

  double ThinWallStepLimit::viscous_number() const
  {
    return viscosity / density * midpoint_estimate() / (spacing * spacing);
  }

  std::string ThinWallStepLimit::describe(const std::string &part_name, const double dt) const
  {
    std::ostringstream line;
    line.precision(3);
    if (viscous_number() > max_viscous_number)
      {
        line << "Part " << part_name << ": thin-wall step limit not estimated: nu dt_max / h^2 = " << viscous_number()
             << " is above " << max_viscous_number
             << ", where viscosity damps the wall's grid-scale modes (doc/performance.md)";
        return line.str();
      }
    line << "Part " << part_name << ": thin-wall step limit about " << estimate() << " s (" << fitted_constant()
         << " sqrt(rho h^3 / (c t))" << (bdf2_positions ? " for BDF2 positions" : "") << " with h = " << spacing << " cm, c = " << modulus / units::kPa << " kPa"
         << (modulus_origin.empty() ? "" : " (" + modulus_origin + ")") << ", t = " << thickness
         << " cm from its volume and surface; doc/performance.md)";
    if (const std::string text = warning(part_name, dt); !text.empty())
      line << "\n" << text;
    return line.str();
  }

  std::string ThinWallStepLimit::warning(const std::string &part_name, const double dt) const
  {
    const double limit = estimate(), safe = safe_fraction * limit;
    if (viscous_number() > max_viscous_number || dt <= safe)
      return "";
    std::ostringstream line;
    line.precision(3);
    line << "Warning: Time stepping/Time step = " << dt << " s is " << dt / limit << " times part " << part_name
         << "'s thin-wall step limit (" << limit << " s, c = " << modulus / units::kPa << " kPa"
         << (modulus_origin.empty() ? "" : " " + modulus_origin) << ")";
    if (fibre_reinforced)
      {
        line << ". The estimate takes the part's stiffest patch: a uniformly stretched fibre ring (2D, midpoint "
             << "positions) went unstable at 1.4-2.0 times it, but for the 3D valve's leaflets it has been far too strict: "
             << leaflets_measured(bdf2_positions) << " (doc/performance.md, \"The leaflets' limit\"). Watch the columns "
             << part_name << "_elastic_energy and " << part_name << "_max_velocity; if they grow, reduce the time step below "
             << safe << " s.";
        return line.str();
      }
    line << ", and runs above " << safe_fraction
         << " of it have grown unstable: expect its elastic energy to grow until the run stops. Reduce the time step "
         << "below " << safe << " s";
    if (modulus_origin.empty())
      line << ", or its Shear modulus c below " << modulus / units::kPa * std::pow(safe / dt, 2) << " kPa";
    line << ".";
    return line.str();
  }
} // namespace valsalva::coupling
