#pragma once
// Conversion between CTVolume and ITK images (private to source/image/: ITK stays out of the
// public headers). ITK works in mm, Valsalva in cm.
#include <valsalva/image/ct_volume.h>

#include <valsalva/base/exceptions.h>

#include <itkImage.h>
#include <itkImageFileWriter.h>

namespace valsalva::image::itk_image
{
  using Float = itk::Image<float, 3>;
  constexpr double mm = 0.1; // cm

  inline CTVolume from_itk(const Float &image)
  {
    CTVolume   v;
    const auto region = image.GetLargestPossibleRegion();
    for (unsigned int d = 0; d < 3; ++d)
      {
        v.size[d]    = region.GetSize()[d];
        v.spacing[d] = image.GetSpacing()[d] * mm;
        v.origin[d]  = image.GetOrigin()[d] * mm;
        for (unsigned int e = 0; e < 3; ++e)
          v.direction[d][e] = image.GetDirection()[d][e];
      }
    v.values.assign(image.GetBufferPointer(), image.GetBufferPointer() + v.n_voxels());
    return v;
  }

  /// An ITK image of @p volume's geometry, filled with @p values (one per voxel).
  template <typename Value>
  inline Float::Pointer to_itk(const CTVolume &volume, const std::vector<Value> &values)
  {
    auto                    image = Float::New();
    Float::RegionType       region;
    Float::SpacingType      spacing;
    Float::PointType        origin;
    Float::DirectionType    direction;
    for (unsigned int d = 0; d < 3; ++d)
      {
        region.SetSize(d, volume.size[d]);
        spacing[d] = volume.spacing[d] / mm;
        origin[d]  = volume.origin[d] / mm;
        for (unsigned int e = 0; e < 3; ++e)
          direction[d][e] = volume.direction[d][e];
      }
    image->SetRegions(region);
    image->SetSpacing(spacing);
    image->SetOrigin(origin);
    image->SetDirection(direction);
    image->Allocate();
    std::copy(values.begin(), values.end(), image->GetBufferPointer());
    return image;
  }

  /// Writes @p image (format from the file name's extension); throws naming @p what and the file.
  template <typename Image>
  inline void write(const typename Image::Pointer &image, const std::string &file_name, const std::string &what)
  {
    try
      {
        auto writer = itk::ImageFileWriter<Image>::New();
        writer->SetFileName(file_name);
        writer->SetInput(image);
        writer->Update();
      }
    catch (const itk::ExceptionObject &e)
      {
        AssertThrow(false, ExcSceneError("Cannot write the " + what + " <" + file_name + ">: " + e.GetDescription()));
      }
  }
} // namespace valsalva::image::itk_image
