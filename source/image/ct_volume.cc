#include <valsalva/base/exceptions.h>
#include <valsalva/image/ct_volume.h>

#include "itk_image.h"

#include <itkGDCMImageIOFactory.h>
#include <itkGDCMSeriesFileNames.h>
#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkImageSeriesReader.h>
#include <itkMetaImageIOFactory.h>
#include <itkNiftiImageIOFactory.h>
#include <itkNrrdImageIOFactory.h>

#include <cmath>
#include <filesystem>
#include <mutex>

namespace valsalva::image
{
  using namespace dealii;

  namespace
  {
    using ItkImage = itk_image::Float;
    using itk_image::from_itk;

    /// The formats this build reads, registered explicitly (no global ITK CMake machinery).
    void register_formats()
    {
      static std::once_flag once;
      std::call_once(once, [] {
        itk::NiftiImageIOFactory::RegisterOneFactory();
        itk::NrrdImageIOFactory::RegisterOneFactory();
        itk::MetaImageIOFactory::RegisterOneFactory();
        itk::GDCMImageIOFactory::RegisterOneFactory();
      });
    }

  } // namespace

  Point<3> CTVolume::physical_point(const unsigned int i, const unsigned int j, const unsigned int k) const
  {
    const Tensor<1, 3> scaled({i * spacing[0], j * spacing[1], k * spacing[2]});
    return origin + direction * scaled;
  }

  Point<3> CTVolume::continuous_index(const Point<3> &x) const
  {
    // D is orthonormal in every CT file: its inverse is its transpose.
    const Tensor<1, 3> local = transpose(direction) * (x - origin);
    return Point<3>(local[0] / spacing[0], local[1] / spacing[1], local[2] / spacing[2]);
  }

  double CTVolume::interpolate(const Point<3> &x, const double outside) const
  {
    const Point<3>         c = continuous_index(x);
    std::array<long, 3>    base;
    std::array<double, 3>  t;
    for (unsigned int d = 0; d < 3; ++d)
      {
        if (!(c[d] >= 0 && c[d] <= size[d] - 1.0))
          return outside;
        base[d] = std::min<long>(static_cast<long>(std::floor(c[d])), long(size[d]) - 2);
        base[d] = std::max<long>(base[d], 0);
        t[d]    = size[d] > 1 ? c[d] - base[d] : 0.0;
      }
    double result = 0;
    for (unsigned int corner = 0; corner < 8; ++corner)
      {
        double       w = 1;
        unsigned int index[3];
        for (unsigned int d = 0; d < 3; ++d)
          {
            const unsigned int bit = (corner >> d) & 1;
            index[d]              = std::min<unsigned int>(base[d] + bit, size[d] - 1);
            w *= bit ? t[d] : 1 - t[d];
          }
        if (w != 0)
          result += w * value(index[0], index[1], index[2]);
      }
    return result;
  }

  CTVolume read_ct_volume(const std::string &entry, const std::string &file_name)
  {
    register_formats();
    AssertThrow(std::filesystem::exists(file_name), ExcMissingFile(entry, file_name));
    try
      {
        if (std::filesystem::is_directory(file_name))
          {
            auto names = itk::GDCMSeriesFileNames::New();
            names->SetDirectory(file_name);
            const auto series = names->GetSeriesUIDs();
            AssertThrow(!series.empty(), ExcInvalidEntry(entry, file_name, "the folder holds no DICOM series"));
            auto reader = itk::ImageSeriesReader<ItkImage>::New();
            reader->SetFileNames(names->GetFileNames(series.front()));
            reader->Update();
            return from_itk(*reader->GetOutput());
          }
        auto reader = itk::ImageFileReader<ItkImage>::New();
        reader->SetFileName(file_name);
        reader->Update();
        return from_itk(*reader->GetOutput());
      }
    catch (const itk::ExceptionObject &e)
      {
        AssertThrow(false, ExcInvalidEntry(entry, file_name,
                                           std::string("ITK cannot read it as a CT image (readable: NIfTI .nii/.nii.gz, "
                                                       "NRRD .nrrd/.nhdr, MetaImage .mha/.mhd, a DICOM series folder): ") +
                                             e.GetDescription()));
      }
    return CTVolume();
  }

  void write_ct_volume(const CTVolume &volume, const std::string &file_name)
  {
    register_formats();
    itk_image::write<ItkImage>(itk_image::to_itk(volume, volume.values), file_name, "image");
  }
} // namespace valsalva::image
