// The seeded lumen segmentation recovers the synthetic aortic root, whose lumen is known
// exactly (valsalva::image::AorticRootPhantom, 1 mm voxels, 25 HU noise, partial volume).
// Expected (issue "From image to model", must-show 1): Dice coefficient against the exact
// lumen (voxel centres inside it) at least 0.95, and the equivalent diameters 2 sqrt(A / pi)
// of the lumen at the annulus, the sinuses and the sinotubular junction within 5 % of the
// exact ones (from the phantom's analytic cross-section areas). The phantom goes through a
// NIfTI file first, as a user's image would. A plane fitted to a mask of the annulus slice is
// that slice (normal along z), and the lumen's section in it has the annulus's diameter.
#include "../tests.h"

#include <valsalva/image/phantom.h>
#include <valsalva/image/segmentation.h>

#include <cmath>

using namespace valsalva::testing;
using namespace valsalva::image;

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const AorticRootPhantom phantom;
  write_ct_volume(phantom.make_volume(), "phantom.nii.gz");
  const CTVolume image = read_ct_volume("test", "phantom.nii.gz");
  out() << "phantom: " << image.size[0] << " x " << image.size[1] << " x " << image.size[2] << " voxels" << std::endl;

  const LabelVolume lumen = segment_lumen(image, phantom.centre(phantom.sinus_z), 150, 700, "Model/Segmentation");
  LabelVolume       exact;
  exact.size = image.size;
  exact.labels.resize(image.n_voxels());
  for (unsigned int k = 0; k < image.size[2]; ++k)
    for (unsigned int j = 0; j < image.size[1]; ++j)
      for (unsigned int i = 0; i < image.size[0]; ++i)
        exact.labels[image.linear_index(i, j, k)] = phantom.in_lumen(image.physical_point(i, j, k));
  check_range("Dice coefficient against the exact lumen", dice(lumen, exact), 0.95, 1.0);
  std::cerr << "Dice " << dice(lumen, exact) << std::endl; // for the log

  for (const auto &[name, z] : std::vector<std::pair<std::string, double>>{
         {"annulus", phantom.annulus_z}, {"sinuses", phantom.sinus_z}, {"sinotubular junction", phantom.stj_z}})
    {
      const unsigned int k        = std::lround(image.continuous_index(dealii::Point<3>(0, 0, z))[2]);
      const double       measured = slice_equivalent_diameter(image, lumen, k);
      const double       expected = 2 * std::sqrt(phantom.area(image.physical_point(0, 0, k)[2]) / dealii::numbers::PI);
      check_range("equivalent diameter at the " + name + " / exact", measured / expected, 0.95, 1.05);
      std::cerr << name << ": " << measured << " cm, exact " << expected << " cm" << std::endl;
    }
  {
    // A landmark-like mask: the lumen voxels of the annulus slice; its plane is z = annulus_z.
    CTVolume ring = image;
    for (unsigned int k = 0; k < image.size[2]; ++k)
      for (unsigned int j = 0; j < image.size[1]; ++j)
        for (unsigned int i = 0; i < image.size[0]; ++i)
          {
            const auto x       = image.physical_point(i, j, k);
            ring.value(i, j, k) = std::abs(x[2] - phantom.annulus_z) < 0.5 * image.spacing[2] && phantom.in_lumen(x);
          }
    const auto [centre, normal] = fit_plane(ring);
    out() << "plane fitted to the annulus mask: normal along z: " << (std::abs(std::abs(normal[2]) - 1) < 1e-6 ? "yes" : "NO")
          << ", centre on the axis: " << (std::hypot(centre[0], centre[1]) < 0.5 * image.spacing[0] ? "yes" : "NO")
          << std::endl;
    const double measured = section_equivalent_diameter(image, lumen, centre, normal, 3);
    const double expected = 2 * std::sqrt(phantom.area(centre[2]) / dealii::numbers::PI);
    check_range("equivalent diameter of the section in that plane / exact", measured / expected, 0.95, 1.05);
  }
  out() << "seed outside the lumen: message names the entry and the intensity: "
        << (fails_naming([&] { segment_lumen(image, dealii::Point<3>(0, 2.5, phantom.sinus_z), 150, 700, "Model/Segmentation"); },
                         {"Model/Segmentation/Seed", "HU"}) ? "yes" : "NO")
        << std::endl;
}
