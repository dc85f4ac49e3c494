#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/base/units.h>
#include <valsalva/structure/materials.h>

namespace valsalva::structure
{
  using namespace dealii;

  void MaterialParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("Law", "neo-Hookean", Patterns::Selection("neo-Hookean|Driessen"),
                      "neo-Hookean: isochoric c/2 (I1bar - 3) (the vessel wall); Driessen: the "
                      "fibre-reinforced leaflet law of the paper.");
    prm.declare_entry("Shear modulus c", "100", Patterns::Double(), "c of the neo-Hookean law, kPa.");
    prm.declare_entry("Parameter set", "fresh", Patterns::Anything(),
                      "Driessen parameters: fresh, fixed 0 mmHg, fixed 4 mmHg or custom. A "
                      "comma-separated list runs a structure-only scene once per set (a comparison).");
    prm.declare_entry("c1", "10", Patterns::Double(), "Custom set: matrix modulus, kPa.");
    prm.declare_entry("k1", "0.7", Patterns::Double(), "Custom set: fibre modulus, kPa.");
    prm.declare_entry("k2", "9.9", Patterns::Double(), "Custom set: fibre exponent (dimensionless).");
    prm.declare_entry("Fibre angle deviation", "10.7", Patterns::Double(), "Custom set: sigma, degrees.");
    prm.declare_entry("Matrix subtraction", "stress-free", Patterns::Selection("paper|stress-free"),
                      "How the matrix response is removed along each fibre: paper (-c1/2 (I4bar - 1), "
                      "as printed; the reference configuration is then stressed, P(I) of about 3 kPa) "
                      "or stress-free (the uniaxial neo-Hookean energy along the fibre; P(I) = 0). See "
                      "doc/structure.md.");
    prm.declare_entry("Volumetric penalty beta", "0", Patterns::Double(),
                      "beta of U(J) = beta (J log J - J + 1), kPa (the paper: 1000 for the leaflets, "
                      "0 for the wall); integrated with the reduced quadrature.");
    prm.declare_entry("Viscosity", "0", Patterns::Double(),
                      "eta of a Kelvin-Voigt viscous stress 2 eta sym(grad v) added to the elastic one, "
                      "poise (the fluid's unit; tissue is viscoelastic). It damps the element-scale "
                      "ringing of a stiff part loaded by the fluid; 0: purely elastic.");
  }

  void MaterialParameters::parse_parameters(ParameterHandler &prm, const std::string &path)
  {
    law           = prm.get("Law");
    shear_modulus = (law == "neo-Hookean" ? get_positive(prm, "Shear modulus c", path) : prm.get_double("Shear modulus c")) *
                    units::kPa;
    parameter_sets = split_and_trim(prm.get("Parameter set"), ',');
    AssertThrow(!parameter_sets.empty(), ExcInvalidEntry(path + "/Parameter set", "", "name a set: fresh, fixed 0 mmHg, fixed 4 mmHg or custom"));
    for (const auto &set : parameter_sets)
      {
        const auto &names = DriessenParameters::set_names();
        AssertThrow(set == "custom" || std::find(names.begin(), names.end(), set) != names.end(),
                    ExcInvalidEntry(path + "/Parameter set", prm.get("Parameter set"),
                                    "'" + set + "' is not a set; valid: " + join(names, ", ") + ", custom"));
      }
    const bool driessen  = law == "Driessen";
    custom.c1            = (driessen ? get_positive(prm, "c1", path) : prm.get_double("c1")) * units::kPa;
    custom.k1            = (driessen ? get_positive(prm, "k1", path, true) : prm.get_double("k1")) * units::kPa;
    custom.k2            = driessen ? get_positive(prm, "k2", path) : prm.get_double("k2");
    custom.sigma_degrees = driessen ? get_positive(prm, "Fibre angle deviation", path) : prm.get_double("Fibre angle deviation");
    subtraction = parse_matrix_subtraction(path + "/Matrix subtraction", prm.get("Matrix subtraction"));
    beta        = get_positive(prm, "Volumetric penalty beta", path, true) * units::kPa;
    viscosity   = get_positive(prm, "Viscosity", path, true);
  }

  Material Material::build(const MaterialParameters &p, const std::string &set)
  {
    Material m;
    if (p.law == "neo-Hookean")
      {
        m.isochoric   = std::make_unique<IsochoricNeoHookean>(p.shear_modulus);
        m.description = "neo-Hookean c = " + std::to_string(p.shear_modulus / units::kPa) + " kPa";
      }
    else
      {
        const DriessenParameters d = set == "custom" ? p.custom : DriessenParameters::named(set);
        m.isochoric                = std::make_unique<DriessenLeaflet>(d, p.subtraction);
        m.description              = "Driessen " + set + (p.subtraction == MatrixSubtraction::paper ? " (paper form)" : " (stress-free form)");
      }
    if (p.beta > 0)
      m.volumetric = std::make_unique<VolumetricPenalty>(p.beta);
    m.viscosity = p.viscosity;
    if (p.viscosity > 0)
      m.description += ", viscosity " + std::to_string(p.viscosity) + " P";
    return m;
  }
} // namespace valsalva::structure
