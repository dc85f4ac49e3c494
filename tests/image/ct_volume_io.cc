// CT images keep their physical geometry through ITK, and the shared real CT reads as its
// README describes it. Expected values, from where they are independent of this code:
//  - round trip: a volume with a rotated direction matrix, anisotropic spacing and an offset
//    origin, written as NIfTI, NRRD and MetaImage and read back, has the same size, spacing,
//    origin, direction (to the files' float precision) and values; the centre of voxel
//    (i, j, k) is origin + D diag(spacing) (i, j, k) (the definition), and trilinear
//    interpolation at a voxel centre gives that voxel's value and, for a field linear in the
//    index, the linear value between centres (exact for trilinear interpolation);
//  - data/ct/ct_cropped.nii.gz (data/ct/README.md): 120 x 126 x 164 voxels of 1.5 mm; the
//    annulus mask is non-zero in slices 75..86; the blood pool in the annulus is in the README's
//    10th-90th percentile range 76-513 HU.
#include "../tests.h"

#include <valsalva/image/ct_volume.h>

#include <algorithm>
#include <cmath>

using namespace valsalva::testing;
using valsalva::image::CTVolume;

namespace
{
  CTVolume synthetic_volume()
  {
    CTVolume v;
    v.size    = {{7, 5, 4}};
    v.spacing = {{0.05, 0.06, 0.07}};
    v.origin  = dealii::Point<3>(1.5, -2.0, 30.0);
    const double c = std::cos(0.3), s = std::sin(0.3);
    v.direction = dealii::Tensor<2, 3>({{c, -s, 0}, {s, c, 0}, {0, 0, 1}});
    v.values.resize(v.n_voxels());
    for (unsigned int k = 0; k < v.size[2]; ++k)
      for (unsigned int j = 0; j < v.size[1]; ++j)
        for (unsigned int i = 0; i < v.size[0]; ++i)
          v.value(i, j, k) = 10 * i - 3 * j + 7 * k + 100;
    return v;
  }

  bool same_geometry(const CTVolume &a, const CTVolume &b)
  {
    bool same = a.size == b.size;
    for (unsigned int d = 0; d < 3; ++d)
      {
        same = same && std::abs(a.spacing[d] - b.spacing[d]) < 1e-6 && std::abs(a.origin[d] - b.origin[d]) < 1e-5;
        for (unsigned int e = 0; e < 3; ++e)
          same = same && std::abs(a.direction[d][e] - b.direction[d][e]) < 1e-6;
      }
    return same;
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const CTVolume written = synthetic_volume();
  for (const std::string name : {"roundtrip.nii.gz", "roundtrip.nrrd", "roundtrip.mha"})
    {
      valsalva::image::write_ct_volume(written, name);
      const CTVolume read = valsalva::image::read_ct_volume("test", name);
      out() << name << ": geometry kept: " << (same_geometry(written, read) ? "yes" : "NO")
            << ", values kept: " << (read.values == written.values ? "yes" : "NO") << std::endl;
    }
  {
    const auto        p        = written.physical_point(3, 2, 1);
    const auto        expected = written.origin + written.direction * dealii::Tensor<1, 3>({3 * 0.05, 2 * 0.06, 1 * 0.07});
    const auto        index    = written.continuous_index(p);
    out() << "voxel centre and its continuous index agree: "
          << ((p - expected).norm() < 1e-12 && (index - dealii::Point<3>(3, 2, 1)).norm() < 1e-10 ? "yes" : "NO")
          << std::endl;
    out() << "interpolation at a voxel centre gives its value: "
          << (std::abs(written.interpolate(p, -1e3) - written.value(3, 2, 1)) < 1e-4 ? "yes" : "NO") << std::endl;
    // Half way between voxel centres in every direction: the linear field's mean.
    const auto mid = written.origin + written.direction * dealii::Tensor<1, 3>({3.5 * 0.05, 2.5 * 0.06, 1.5 * 0.07});
    out() << "interpolation between centres is linear: "
          << (std::abs(written.interpolate(mid, -1e3) - (10 * 3.5 - 3 * 2.5 + 7 * 1.5 + 100)) < 1e-4 ? "yes" : "NO")
          << std::endl;
    out() << "outside the grid gives the outside value: "
          << (written.interpolate(written.origin - written.direction * dealii::Tensor<1, 3>({0.1, 0, 0}), -1e3) == -1e3 ? "yes" : "NO")
          << std::endl;
  }

  const std::string data = std::string(VALSALVA_SOURCE_DIR) + "/data/ct/";
  const CTVolume    ct   = valsalva::image::read_ct_volume("test", data + "ct_cropped.nii.gz");
  out() << "real CT: " << ct.size[0] << " x " << ct.size[1] << " x " << ct.size[2] << " voxels of "
        << std::round(ct.spacing[0] * 100) / 10 << " mm" << std::endl;
  const CTVolume annulus = valsalva::image::read_ct_volume("test", data + "annulus_proper.nii.gz");
  unsigned int   k_min = annulus.size[2], k_max = 0;
  std::vector<float> blood;
  for (unsigned int k = 0; k < annulus.size[2]; ++k)
    for (unsigned int j = 0; j < annulus.size[1]; ++j)
      for (unsigned int i = 0; i < annulus.size[0]; ++i)
        if (annulus.value(i, j, k) != 0)
          {
            k_min = std::min(k_min, k);
            k_max = std::max(k_max, k);
            blood.push_back(ct.value(i, j, k));
          }
  out() << "annulus mask on the CT's grid: " << (same_geometry(ct, annulus) ? "yes" : "NO") << ", slices " << k_min << ".."
        << k_max << std::endl;
  std::nth_element(blood.begin(), blood.begin() + blood.size() / 2, blood.end());
  check_range("median HU under the annulus mask", blood[blood.size() / 2], 76, 513);
  out() << "missing image: message names the entry and the file: "
        << (fails_naming([] { valsalva::image::read_ct_volume("Model/Image file", "no_such_image.nii.gz"); },
                         {"no_such_image.nii.gz", "Model/Image file"}) ? "yes" : "NO")
        << std::endl;
  std::ofstream("corrupt.nii.gz") << "not an image";
  out() << "corrupt image: message names the file and the readable formats: "
        << (fails_naming([] { valsalva::image::read_ct_volume("Model/Image file", "corrupt.nii.gz"); },
                         {"corrupt.nii.gz", "readable"}) ? "yes" : "NO")
        << std::endl;
}
