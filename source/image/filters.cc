#include <valsalva/base/exceptions.h>
#include <valsalva/image/filters.h>

#include "itk_image.h"

#include <itkCurvatureAnisotropicDiffusionImageFilter.h>
#include <itkSignedMaurerDistanceMapImageFilter.h>
#include <itkThresholdSegmentationLevelSetImageFilter.h>

#include <cmath>

namespace valsalva::image
{
  using namespace dealii;
  using itk_image::Float;

  namespace
  {
    template <typename Filter>
    void update(Filter &filter, const std::string &what)
    {
      try
        {
          filter.Update();
        }
      catch (const itk::ExceptionObject &e)
        {
          AssertThrow(false, ExcSceneError("ITK failed in " + what + ": " + e.GetDescription()));
        }
    }
  } // namespace

  CTVolume smooth_edge_preserving(const CTVolume &image, const unsigned int iterations, const double conductance)
  {
    if (iterations == 0)
      return image;
    auto filter = itk::CurvatureAnisotropicDiffusionImageFilter<Float, Float>::New();
    filter->SetInput(itk_image::to_itk(image, image.values));
    filter->SetNumberOfIterations(iterations);
    filter->SetConductanceParameter(conductance);
    // Stable below h / 2^(N+1) (h the smallest spacing, mm), and the curvature filter also
    // asks for at most 1 / 2^(N+1) = 0.0625 whatever the spacing.
    const double h = std::min({image.spacing[0], image.spacing[1], image.spacing[2]}) / itk_image::mm;
    filter->SetTimeStep(std::min(0.06, 0.9 * h / 16));
    update(*filter, "the anisotropic diffusion");
    return itk_image::from_itk(*filter->GetOutput());
  }

  CTVolume signed_distance(const CTVolume &geometry, const LabelVolume &labels)
  {
    AssertThrow(labels.size == geometry.size, ExcMessage("signed_distance(): image and labels differ in size"));
    auto filter = itk::SignedMaurerDistanceMapImageFilter<Float, Float>::New();
    filter->SetInput(itk_image::to_itk(geometry, labels.labels));
    filter->SetBackgroundValue(0);
    filter->SetInsideIsPositive(false);
    filter->SetSquaredDistance(false);
    filter->SetUseImageSpacing(true);
    update(*filter, "the distance map");
    CTVolume distance = itk_image::from_itk(*filter->GetOutput());
    // ITK measures between voxel centres: the lumen's boundary voxels are at 0 and their
    // outside neighbours at one voxel. The boundary itself (the labels' 0.5 level) lies half
    // a voxel beyond the boundary voxels' centres.
    const double half_voxel = (geometry.spacing[0] + geometry.spacing[1] + geometry.spacing[2]) / 6;
    for (auto &d : distance.values)
      d = d * itk_image::mm - half_voxel;
    return distance;
  }

  LabelVolume refine_with_level_set(const CTVolume &image, const LabelVolume &initial, const double lower,
                                    const double upper, const LevelSetParameters &parameters)
  {
    if (parameters.iterations == 0)
      return initial;
    // The initial level set: the signed distance in voxels (mm here), zero on the boundary.
    const CTVolume distance = signed_distance(image, initial);
    auto           filter   = itk::ThresholdSegmentationLevelSetImageFilter<Float, Float>::New();
    filter->SetInput(itk_image::to_itk(image, distance.values)); // cm -> ITK's mm scale
    filter->SetFeatureImage(itk_image::to_itk(image, image.values));
    filter->SetLowerThreshold(lower);
    filter->SetUpperThreshold(upper);
    filter->SetPropagationScaling(1.0);
    filter->SetCurvatureScaling(parameters.curvature_weight);
    filter->SetMaximumRMSError(parameters.maximum_rms_change);
    filter->SetNumberOfIterations(parameters.iterations);
    filter->SetIsoSurfaceValue(0.0);
    update(*filter, "the level-set refinement");
    const Float &phi = *filter->GetOutput();
    LabelVolume  result;
    result.size = initial.size;
    result.labels.resize(initial.labels.size());
    const float *values = phi.GetBufferPointer();
    for (std::size_t v = 0; v < result.labels.size(); ++v)
      result.labels[v] = values[v] <= 0;
    return result;
  }

  CTVolume crop_around(const CTVolume &image, const std::vector<Point<3>> &points, const double margin)
  {
    std::array<long, 3> lo = {{long(image.size[0]), long(image.size[1]), long(image.size[2])}}, hi = {{-1, -1, -1}};
    for (const auto &p : points)
      for (unsigned int corner = 0; corner < 8; ++corner)
        {
          Point<3> x = p;
          for (unsigned int d = 0; d < 3; ++d)
            x[d] += ((corner >> d) & 1 ? margin : -margin);
          const Point<3> c = image.continuous_index(x);
          for (unsigned int d = 0; d < 3; ++d)
            {
              lo[d] = std::min(lo[d], long(std::floor(c[d])));
              hi[d] = std::max(hi[d], long(std::ceil(c[d])));
            }
        }
    CTVolume result = image;
    std::array<unsigned int, 3> first;
    for (unsigned int d = 0; d < 3; ++d)
      {
        first[d]       = std::clamp<long>(lo[d], 0, image.size[d] - 1);
        const long end = std::clamp<long>(hi[d], 0, image.size[d] - 1);
        result.size[d] = end - first[d] + 1;
      }
    result.origin = image.physical_point(first[0], first[1], first[2]);
    result.values.resize(result.n_voxels());
    for (unsigned int k = 0; k < result.size[2]; ++k)
      for (unsigned int j = 0; j < result.size[1]; ++j)
        for (unsigned int i = 0; i < result.size[0]; ++i)
          result.value(i, j, k) = image.value(first[0] + i, first[1] + j, first[2] + k);
    return result;
  }
} // namespace valsalva::image
