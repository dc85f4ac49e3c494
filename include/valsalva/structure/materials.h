#pragma once
/**
 * The materials of a part, one per material id: an isochoric law (neo-Hookean or Driessen),
 * an optional volumetric penalty and an optional Kelvin-Voigt viscosity, read from "Material N"
 * subsections. Moduli in kPa in the prm, CGS inside.
 */
#include <valsalva/structure/material_laws.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/types.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace valsalva::structure
{
  struct MaterialParameters
  {
    std::string              law = "neo-Hookean";
    double                   shear_modulus = 0; ///< c of the neo-Hookean law (CGS)
    std::vector<std::string> parameter_sets;    ///< Driessen: named sets (several: a sweep) or "custom"
    DriessenParameters       custom;
    MatrixSubtraction        subtraction = MatrixSubtraction::stress_free;
    double                   beta        = 0; ///< volumetric penalty (CGS), 0: none
    double                   viscosity   = 0; ///< Kelvin-Voigt viscosity (poise), 0: none

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm, const std::string &path);
  };

  /// The laws of one material id, built for one parameter set.
  struct Material
  {
    std::unique_ptr<MaterialLaw>       isochoric;
    std::unique_ptr<VolumetricPenalty> volumetric; ///< null: no volumetric term
    /// eta of the viscous Cauchy stress 2 eta sym(grad v) (poise; 0: elastic only). It acts
    /// only where the part moves, so quasi-static solves are unchanged.
    double                             viscosity = 0;
    std::string                        description;

    /// @p set names the Driessen parameter set (ignored by other laws).
    static Material build(const MaterialParameters &parameters, const std::string &set);
  };

  using MaterialMap = std::map<dealii::types::material_id, Material>;
} // namespace valsalva::structure
