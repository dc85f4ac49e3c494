#pragma once
/**
 * A 3D CT image with its physical geometry, read and written through ITK (NIfTI .nii/.nii.gz,
 * NRRD .nrrd/.nhdr, MetaImage .mha/.mhd, or a folder holding one DICOM series).
 *
 * Geometry is ITK's: the centre of voxel (i, j, k) is at origin + D diag(spacing) (i, j, k),
 * with D the direction matrix, in ITK's LPS frame (NIfTI's RAS sform is flipped in x and y on
 * reading, as ITK does). Lengths are in cm here (the files' mm divided by 10), as everywhere
 * in Valsalva. ITK stays inside source/image/: nothing of it appears in this header.
 */
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <array>
#include <string>
#include <vector>

namespace valsalva::image
{
  struct CTVolume
  {
    std::array<unsigned int, 3> size    = {{0, 0, 0}};
    std::array<double, 3>       spacing = {{1, 1, 1}}; ///< cm
    dealii::Point<3>            origin;                 ///< cm, centre of voxel (0, 0, 0)
    dealii::Tensor<2, 3>        direction = dealii::Tensor<2, 3>({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
    std::vector<float>          values;                 ///< HU, i fastest, then j, then k

    std::size_t n_voxels() const { return std::size_t(size[0]) * size[1] * size[2]; }
    std::size_t linear_index(const unsigned int i, const unsigned int j, const unsigned int k) const
    {
      return i + std::size_t(size[0]) * (j + std::size_t(size[1]) * k);
    }
    float  value(const unsigned int i, const unsigned int j, const unsigned int k) const { return values[linear_index(i, j, k)]; }
    float &value(const unsigned int i, const unsigned int j, const unsigned int k) { return values[linear_index(i, j, k)]; }

    /// The centre of voxel (i, j, k), cm.
    dealii::Point<3> physical_point(const unsigned int i, const unsigned int j, const unsigned int k) const;
    /// The continuous index of a physical point (voxel centres at whole numbers).
    dealii::Point<3> continuous_index(const dealii::Point<3> &x) const;
    /// Trilinear interpolation at @p x; @p outside where x is beyond the outermost voxel centres.
    double interpolate(const dealii::Point<3> &x, const double outside) const;
  };

  /// Reads @p file_name (or the DICOM series in the folder @p file_name); throws naming the file
  /// and, for an unknown format, the formats that are readable. @p entry names the .prm entry.
  CTVolume read_ct_volume(const std::string &entry, const std::string &file_name);
  /// Writes @p volume (format from the extension: .nii, .nii.gz, .nrrd, .mha, .mhd) as float.
  void write_ct_volume(const CTVolume &volume, const std::string &file_name);
} // namespace valsalva::image
