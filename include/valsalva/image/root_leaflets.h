#pragma once
/**
 * Three leaflets fitted to a segmented root, in the closed position. Each is the idealised
 * leaflet (structure/idealised_leaflet.h, Driessen-like dimensions) for the root's mean
 * annulus radius R and the commissure height H (a fraction of the annulus-to-STJ height),
 * centred on its sinus lobe (or on a given angle), and then mapped onto the root: a point at
 * radius r, angle theta and height z above the annulus goes to the root's axis point at z plus
 * r rho(z, theta) (1 - c) / R along the ray at theta, where rho is the lumen's radius there
 * and c a small clearance. The attachment curve (r = R) thus follows the root's wall up into
 * the sinuses, the free edges run from the commissures to the axis, and neighbouring leaflets'
 * free edges lie side by side (the sectors' half angle just below 60 degrees).
 * rho is the sections' ray radii smoothed (SmoothRootRadius): each section's truncated to its
 * lowest Fourier modes in theta, and a C1 cubic in z between sections. The rays as sampled
 * carry the segmentation's voxel noise (jumps of several mm between neighbouring rays at the
 * annulus), and linear interpolation between them has kinks: the plate, offset along the
 * mid-surface's normal, folds at such kinks once its cells are short enough (inverted cells
 * on 24 x 16 x 2 leaflets).
 * Boundary ids as the idealised leaflet's: 1 attachment, 2 free edge, 3 ventricular face,
 * 4 aortic face, 5 commissure ends.
 */
#include <valsalva/image/aortic_root.h>
#include <valsalva/structure/idealised_leaflet.h>

#include <deal.II/grid/tria.h>

#include <array>
#include <memory>
#include <vector>

namespace valsalva::image
{
  struct RootLeafletSettings
  {
    double       height_fraction    = 0.9;  ///< H / (annulus-to-STJ height)
    double       belly_fraction     = 0.15; ///< belly depth / H
    double       thickness          = 0.05; ///< cm
    double       half_angle_degrees = 59.7;
    double       clearance          = 0.03; ///< c: attachment inside the wall by c rho
    unsigned int cells_across = 12, cells_up = 8, cells_through = 2;
    /// Fourier modes 1..M of each section's radius that rho keeps (0: the rays as sampled,
    /// linear between rays and sections, as the wall's inner surface).
    unsigned int radius_modes = 4;
    /// As structure::IdealisedLeafletGeometry::commissure_grading.
    double commissure_grading = 0.75;
    /// As structure::IdealisedLeafletGeometry::free_edge_opening: 0 meshed closed.
    double free_edge_opening = 0;
    /// Angles (radians, in the root sections' frame) of the three leaflets' centres; empty:
    /// the sinus lobes' directions.
    std::vector<double> centre_angles;
  };

  struct RootLeaflets
  {
    std::array<std::unique_ptr<dealii::Triangulation<3>>, 3> meshes; ///< hexahedra
    structure::IdealisedLeafletGeometry                      geometry; ///< before the mapping
    std::array<double, 3>                                    centre_angles;
  };

  /// rho of the mapping above: the root's radius at height @p z above the annulus (clamped to
  /// the root) and angle @p theta, with the sections' Fourier modes above @p modes removed and
  /// Catmull-Rom in z (@p modes = 0: RootSections::root_radius, linear).
  class SmoothRootRadius
  {
  public:
    SmoothRootRadius(const RootSections &root, const unsigned int modes);
    double operator()(const double z, const double theta) const;

  private:
    const RootSections                 &root_;
    const unsigned int                  modes_;
    std::vector<std::vector<double>>    cosine_, sine_; ///< per section, modes 0..M
  };

  RootLeaflets make_root_leaflets(const RootSections &root, const RootMeasurements &measurements,
                                  const RootLeafletSettings &settings);

  struct ClosureCheck
  {
    double open_area_fraction = 0; ///< of the orifice, in projection along the root's axis
    double orifice_area       = 0; ///< cm^2
    double inside_fraction    = 0; ///< of the leaflets' vertices, in the segmented lumen
    double outside_depth      = 0; ///< cm: the deepest vertex outside the segmented lumen (0: none)
    double attachment_gap     = 0; ///< largest distance (cm) of an attachment vertex from the wall's inner surface
    /// Where the two are: height above the annulus (cm) and angle (radians) in the root's frame.
    struct Place
    {
      double height = 0, angle = 0;
    };
    Place deepest_outside, widest_gap;
  };

  /// The projected open area of the closed valve. The orifice is what a line along the root's
  /// axis passes through at every height from the annulus to the commissures (the narrowest
  /// radius of the root's sections at each angle), inside the leaflets' attachment; it is
  /// rasterised on a @p resolution^2 grid, and the open area is what the projections of the
  /// leaflets' faces leave uncovered. Also where the leaflets lie against the segmented lumen
  /// (@p lumen_distance: signed distance, cm, negative inside).
  ClosureCheck check_closure(const RootSections &root, const RootLeaflets &leaflets, const CTVolume &lumen_distance,
                             const double clearance, const unsigned int resolution = 400);
} // namespace valsalva::image
