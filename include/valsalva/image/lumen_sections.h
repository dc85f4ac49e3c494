#pragma once
/**
 * The lumen as a stack of cross-sections along its centreline: the shape that the diameters
 * are measured on and that the vessel wall is built around. A section is star-shaped: rays
 * from its centre in its plane reach to the lumen's boundary (the 0.5 level of the trilinear
 * interpolation of the labels, to a hundredth of a voxel). Its centre is the centroid of the
 * area the rays enclose. The centreline is traced section by section: step along the normal,
 * re-centre, tilt the normal to the line between the last two centres; the in-plane frame is
 * carried along without twist (parallel transport), so that ray k of one section lies next to
 * ray k of the next and the wall's hexahedra between them are not sheared.
 */
#include <valsalva/image/segmentation.h>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <string>
#include <vector>

namespace valsalva::image
{
  /// Whether a point lies in the lumen: the trilinear interpolation of the labels is >= 1/2.
  class LumenIndicator
  {
  public:
    LumenIndicator(const CTVolume &geometry, const LabelVolume &labels);
    bool inside(const dealii::Point<3> &x) const { return occupancy_.interpolate(x, 0.0) >= 0.5; }
    const CTVolume &occupancy() const { return occupancy_; }

  private:
    CTVolume occupancy_; ///< 0 or 1 per voxel, the image's geometry
  };

  struct LumenSection
  {
    dealii::Point<3>     centre;
    dealii::Tensor<1, 3> normal, e1, e2; ///< right-handed: e1 x e2 = normal
    std::vector<double>  radius;         ///< ray k at the angle 2 pi k / n from e1 toward e2

    unsigned int         n_rays() const { return radius.size(); }
    double               angle(const unsigned int k) const;
    dealii::Tensor<1, 3> ray(const double theta) const;
    /// The point at @p offset beyond the boundary along ray @p k.
    dealii::Point<3> boundary_point(const unsigned int k, const double offset = 0) const;
    /// The radius at angle @p theta (linear between rays).
    double radius_at(const double theta) const;
    double area() const;
    double equivalent_diameter() const;
    /// The largest r(theta) + r(theta + pi): the maximal diameter through the centre (for a
    /// trefoil root, a sinus to the opposite commissure).
    double maximal_diameter() const;
  };

  struct SectionSettings
  {
    unsigned int n_rays     = 96;
    double       max_radius = 3.0; ///< cm: a ray that reaches it has left the vessel
    /// A ray longer than this times the section's median radius (a side branch, a coronary
    /// ostium) is cut back to it.
    double       outlier_ratio = 1.3;
    /// Rays of the running median that smooths r(theta) (odd; 1: none).
    unsigned int median_rays = 5;
  };

  /// The section through @p centre with normal @p normal; e1 is @p e1_hint made orthogonal
  /// to the normal. Not re-centred.
  LumenSection cut_section(const LumenIndicator &lumen, const dealii::Point<3> &centre, const dealii::Tensor<1, 3> &normal,
                           const dealii::Tensor<1, 3> &e1_hint, const SectionSettings &settings);

  /// As cut_section, moved in its plane to the centroid of its area (a few passes).
  LumenSection centred_section(const LumenIndicator &lumen, const dealii::Point<3> &centre,
                               const dealii::Tensor<1, 3> &normal, const dealii::Tensor<1, 3> &e1_hint,
                               const SectionSettings &settings);

  /// The sections that follow @p start along +normal (@p direction 1) or -normal (-1), @p step
  /// apart, until @p length (cm along the centreline) is covered; the last lies at @p length.
  /// The sections' normals all point along +normal of @p start's side (the flow direction).
  /// The normal turns by at most what keeps neighbouring planes from crossing within
  /// @p clearance (cm) beyond the lumen's boundary (a wall built on the sections is not inverted).
  /// Throws naming @p entry where the equivalent diameter jumps by more than @p max_jump
  /// (relative) from one section to the next: the lumen leaks into a neighbouring vessel there.
  std::vector<LumenSection> trace_centreline(const LumenIndicator &lumen, const LumenSection &start, const int direction,
                                             const double length, const double step, const double clearance,
                                             const double max_jump, const std::string &entry,
                                             const SectionSettings &settings);
} // namespace valsalva::image
