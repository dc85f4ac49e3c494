#pragma once
/**
 * The image filters of the model build, each a thin wrapper of an ITK filter:
 *  - edge-preserving smoothing by curvature anisotropic diffusion (as the paper's ITK-SNAP
 *    pre-processing): noise in the blood pool and the myocardium is smoothed, the lumen's
 *    edge is not;
 *  - the signed distance (cm) to the boundary of a label volume, negative inside;
 *  - an ITK-SNAP-like active contour: a threshold level set that grows the initial lumen
 *    where the intensity lies in the window and shrinks it elsewhere, with a curvature term
 *    that keeps the surface smooth (ITK's ThresholdSegmentationLevelSetImageFilter).
 * And a region of interest: the voxel box of an image that holds given points.
 */
#include <valsalva/image/segmentation.h>

namespace valsalva::image
{
  /// Curvature anisotropic diffusion, @p iterations steps with conductance @p conductance
  /// (smaller keeps weaker edges); the time step is the stable one for 3D.
  CTVolume smooth_edge_preserving(const CTVolume &image, const unsigned int iterations, const double conductance);

  /// The signed distance (cm) of each voxel centre to the boundary of @p labels, negative
  /// inside; @p geometry gives the voxel geometry.
  CTVolume signed_distance(const CTVolume &geometry, const LabelVolume &labels);

  struct LevelSetParameters
  {
    unsigned int iterations        = 0;   ///< 0: no refinement
    double       curvature_weight  = 1.0; ///< against the threshold (propagation) weight 1
    double       maximum_rms_change = 0.01;
  };

  /// The lumen refined from @p initial by the threshold level set on @p image with the window
  /// [@p lower, @p upper] HU; the result is the level set's inside (not yet cleaned up).
  LabelVolume refine_with_level_set(const CTVolume &image, const LabelVolume &initial, const double lower,
                                    const double upper, const LevelSetParameters &parameters);

  /// The part of @p image inside the voxel box that holds all @p points with a margin of
  /// @p margin (cm) around them (clipped to the image).
  CTVolume crop_around(const CTVolume &image, const std::vector<dealii::Point<3>> &points, const double margin);
} // namespace valsalva::image
