#pragma once
/**
 * PNG pictures of a model in its CT, like the paper's alignment figure: the axial, coronal and
 * sagittal slices (the image's third, second and first voxel axes held fixed) through a point,
 * in a grey-scale window, with the segmented lumen's outline and the meshes drawn over them in
 * colour (every sample point of a mesh's cells within half a voxel of the slice).
 */
#include <valsalva/image/segmentation.h>

#include <deal.II/grid/tria.h>

#include <array>
#include <string>
#include <vector>

namespace valsalva::image
{
  struct PictureLayer
  {
    std::vector<dealii::Point<3>>  points;
    std::array<unsigned char, 3>   colour;
  };

  /// Sample points of @p tria's cells: @p n^3 per hexahedron (the trilinear map of its vertices).
  PictureLayer mesh_layer(const dealii::Triangulation<3> &tria, const std::array<unsigned char, 3> &colour,
                          const unsigned int n = 8);

  struct PictureSettings
  {
    double       window_low = -200, window_high = 800; ///< HU shown black and white
    unsigned int zoom       = 4;                       ///< pixels per voxel
  };

  /// Writes @p prefix-axial.png, -coronal.png and -sagittal.png; returns their names.
  std::vector<std::string> write_slice_pictures(const CTVolume &image, const LabelVolume &lumen,
                                                const dealii::Point<3> &through, const std::vector<PictureLayer> &layers,
                                                const std::string &prefix, const PictureSettings &settings);
} // namespace valsalva::image
