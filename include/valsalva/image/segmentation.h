#pragma once
/**
 * Segmentation of the contrast-filled lumen: the voxels connected to a seed (6-neighbours)
 * whose intensity lies in a window, then every cavity enclosed by the lumen is filled (the
 * background components that do not reach the image border). A seed in the lumen and a window
 * between tissue and contrast (e.g. 150 to 700 HU) give the lumen of the chambers and vessels
 * connected to it; the model's cut planes later keep the part between inlet and outlet.
 */
#include <valsalva/image/ct_volume.h>

#include <cstdint>
#include <vector>

namespace valsalva::image
{
  struct LabelVolume
  {
    std::array<unsigned int, 3> size = {{0, 0, 0}};
    std::vector<std::uint8_t>  labels; ///< 1: lumen, 0: not; same order as CTVolume::values
    std::size_t                count() const;
  };

  /// The lumen connected to @p seed (cm) with intensities in [@p lower, @p upper] HU, holes
  /// filled. Throws naming @p entry if the seed is outside the image or not in the window.
  LabelVolume segment_lumen(const CTVolume &image, const dealii::Point<3> &seed, const double lower, const double upper,
                            const std::string &entry);

  /// The linear index of the voxel that holds @p seed (cm); throws naming @p entry if none does.
  std::size_t seed_voxel(const CTVolume &image, const dealii::Point<3> &seed, const std::string &entry);

  /// Clean-up: keeps the component of @p labels connected to voxel @p seed (6-neighbours) and
  /// fills every cavity it encloses (background that cannot reach the image border).
  void keep_seed_component(LabelVolume &labels, const std::size_t seed);

  /// Dice coefficient 2 |A and B| / (|A| + |B|) of two label volumes of the same size.
  double dice(const LabelVolume &a, const LabelVolume &b);

  /// The centroid and the unit normal of the plane that fits the non-zero voxels of @p mask best
  /// (least squares: the direction of least spread), as for a landmark mask of a valve ring.
  std::pair<dealii::Point<3>, dealii::Tensor<1, 3>> fit_plane(const CTVolume &mask);

  /// The equivalent diameter 2 sqrt(area / pi) (cm) of the lumen's cross-section in the plane
  /// through @p centre with normal @p normal: along 360 rays from the centre, the lumen reaches
  /// to its first non-lumen voxel (a star-shaped section, as a vessel's is).
  double section_equivalent_diameter(const CTVolume &image, const LabelVolume &labels, const dealii::Point<3> &centre,
                                     const dealii::Tensor<1, 3> &normal, const double max_radius);

  /// The equivalent diameter 2 sqrt(area / pi) of the lumen in slice @p k (cm), for an image
  /// whose third axis is the slice axis.
  double slice_equivalent_diameter(const CTVolume &image, const LabelVolume &labels, const unsigned int k);
} // namespace valsalva::image
