#pragma once
/**
 * The aortic root of a segmented CT as a stack of lumen sections from the inlet cut to the
 * outlet cut, and the root's clinical measurements.
 *
 * The landmarks are the annulus (the virtual basal ring) and the sinotubular junction (STJ):
 * a centre and a normal each, toward the aorta. The root's axis runs from the annulus centre to
 * the STJ centre. The sections are, in order:
 *  - the inlet: a straight extension of the annulus section along -axis over the inlet
 *    length. Below the annulus the left-ventricular outflow tract opens into the ventricle,
 *    whose lumen is no tube; the model's inlet is a tube of the annulus's shape instead;
 *  - the root: planes normal to the axis with centres on it, from the annulus to the STJ;
 *  - the ascending aorta: the traced centreline from the STJ to the outlet cut.
 *
 * Measurements, by clinical convention (CT sizing for valve replacement):
 *  - annulus: area-derived diameter 2 sqrt(A / pi) in the annulus landmark plane;
 *  - sinuses: the largest maximal diameter (a sinus to the opposite commissure) of the root
 *    sections;
 *  - STJ: maximal diameter in the STJ landmark plane.
 */
#include <valsalva/image/lumen_sections.h>

namespace valsalva::image
{
  struct RootLandmarks
  {
    dealii::Point<3>     annulus_centre, stj_centre;
    dealii::Tensor<1, 3> annulus_normal, stj_normal; ///< unit, toward the aorta

    dealii::Tensor<1, 3> axis() const;
    double               root_height() const; ///< annulus centre to STJ centre, cm
    /// The landmarks from the planes fitted to two masks (normals turned toward the STJ).
    static RootLandmarks from_masks(const CTVolume &annulus_mask, const CTVolume &stj_mask);
  };

  struct RootSectionSettings
  {
    double          inlet_length  = 1.0; ///< below the annulus, cm
    double          outlet_length = 1.5; ///< above the STJ along the centreline, cm
    double          spacing       = 0.15; ///< between sections, cm
    double          clearance     = 0.15; ///< beyond the lumen kept free of crossing planes (the wall)
    double          max_jump      = 0.25; ///< relative diameter change between sections that means a leak
    SectionSettings rays;
  };

  struct RootSections
  {
    std::vector<LumenSection> sections; ///< inlet cut to outlet cut
    unsigned int              annulus = 0, stj = 0; ///< indices of the annulus and STJ sections
    /// Heights of the root sections above the annulus along the axis (sections annulus..stj).
    double height(const unsigned int i) const;
    /// The radius at height @p z above the annulus (clamped to the root) and angle @p theta in
    /// the root sections' frame: linear in z between sections.
    double root_radius(const double z, const double theta) const;
    const LumenSection &annulus_section() const { return sections[annulus]; }
  };

  RootSections build_root_sections(const LumenIndicator &lumen, const RootLandmarks &landmarks,
                                   const RootSectionSettings &settings);

  struct RootMeasurements
  {
    double annulus_diameter = 0, sinus_diameter = 0, stj_diameter = 0; ///< by the conventions above
    double annulus_equivalent = 0, sinus_equivalent = 0, stj_equivalent = 0; ///< 2 sqrt(A / pi) of the same sections
    double sinus_height = 0;       ///< of the widest root section, above the annulus
    double root_height = 0;        ///< annulus to STJ
    double centreline_length = 0;  ///< inlet cut to outlet cut
    double lumen_volume = 0;       ///< between the cuts, cm^3 (sections' areas along the centreline)
    double lobe_angle = 0;         ///< radians from e1: where the first sinus lobe points
  };

  RootMeasurements measure_root(const LumenIndicator &lumen, const RootLandmarks &landmarks, const RootSections &root,
                                const SectionSettings &rays);
} // namespace valsalva::image
