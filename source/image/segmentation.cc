#include <valsalva/base/exceptions.h>
#include <valsalva/image/segmentation.h>

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/utilities.h>

#include <cmath>
#include <sstream>

namespace valsalva::image
{
  using namespace dealii;

  std::size_t LabelVolume::count() const
  {
    std::size_t n = 0;
    for (const auto l : labels)
      n += l != 0;
    return n;
  }

  namespace
  {
    /// Marks with @p mark every voxel reachable from @p start through voxels that @p passable
    /// allows (6-neighbours); iterative, so that large volumes do not overflow the stack.
    template <typename Passable>
    void flood(const std::array<unsigned int, 3> &size, std::vector<std::uint8_t> &labels, const std::size_t start,
               const std::uint8_t mark, const Passable &passable)
    {
      std::vector<std::size_t> stack = {start};
      labels[start]                  = mark;
      const std::size_t nx = size[0], nxy = std::size_t(size[0]) * size[1];
      while (!stack.empty())
        {
          const std::size_t v = stack.back();
          stack.pop_back();
          const std::size_t i = v % nx, j = (v / nx) % size[1], k = v / nxy;
          const std::size_t neighbours[6] = {i > 0 ? v - 1 : v,           i + 1 < size[0] ? v + 1 : v,
                                             j > 0 ? v - nx : v,          j + 1 < size[1] ? v + nx : v,
                                             k > 0 ? v - nxy : v,         k + 1 < size[2] ? v + nxy : v};
          for (const auto n : neighbours)
            if (n != v && labels[n] == 0 && passable(n))
              {
                labels[n] = mark;
                stack.push_back(n);
              }
        }
    }
  } // namespace

  std::size_t seed_voxel(const CTVolume &image, const Point<3> &seed, const std::string &entry)
  {
    const Point<3>              index = image.continuous_index(seed);
    std::array<unsigned int, 3> voxel;
    for (unsigned int d = 0; d < 3; ++d)
      {
        const long         r = std::lround(index[d]);
        std::ostringstream s;
        s << seed;
        AssertThrow(r >= 0 && r < long(image.size[d]),
                    ExcInvalidEntry(entry, s.str(), "it lies outside the image (cm, in the image's frame)"));
        voxel[d] = r;
      }
    return image.linear_index(voxel[0], voxel[1], voxel[2]);
  }

  void keep_seed_component(LabelVolume &labels, const std::size_t seed)
  {
    AssertThrow(labels.labels[seed] != 0,
                ExcSceneError("The segmented lumen lost its seed voxel (a level set that shrank away from it): "
                              "lower the curvature weight or widen the intensity window"));
    const auto &s = labels.size;
    std::vector<std::uint8_t> kept(labels.labels.size(), 0);
    flood(s, kept, seed, 1, [&](const std::size_t v) { return labels.labels[v] != 0; });
    // Holes: background that cannot reach the border. Mark the border's background as 2.
    for (unsigned int k = 0; k < s[2]; ++k)
      for (unsigned int j = 0; j < s[1]; ++j)
        for (unsigned int i = 0; i < s[0]; ++i)
          {
            const std::size_t v = i + std::size_t(s[0]) * (j + std::size_t(s[1]) * k);
            if ((i == 0 || j == 0 || k == 0 || i + 1 == s[0] || j + 1 == s[1] || k + 1 == s[2]) && kept[v] == 0)
              flood(s, kept, v, 2, [](const std::size_t) { return true; });
          }
    for (std::size_t v = 0; v < kept.size(); ++v)
      labels.labels[v] = kept[v] != 2;
  }

  LabelVolume segment_lumen(const CTVolume &image, const Point<3> &seed, const double lower, const double upper,
                            const std::string &entry)
  {
    AssertThrow(lower < upper, ExcInvalidEntry(entry + "/Intensity window", Utilities::to_string(lower) + " : " +
                                                 Utilities::to_string(upper), "the lower bound must be below the upper"));
    const std::size_t start = seed_voxel(image, seed, entry + "/Seed");
    {
      std::ostringstream s;
      s << seed;
      AssertThrow(image.values[start] >= lower && image.values[start] <= upper,
                  ExcInvalidEntry(entry + "/Seed", s.str(),
                                  "its voxel has " + Utilities::to_string(image.values[start]) +
                                    " HU, outside the intensity window: put the seed in the contrast-filled lumen"));
    }
    LabelVolume result;
    result.size = image.size;
    result.labels.resize(image.n_voxels());
    for (std::size_t v = 0; v < result.labels.size(); ++v)
      result.labels[v] = image.values[v] >= lower && image.values[v] <= upper;
    keep_seed_component(result, start);
    return result;
  }

  double dice(const LabelVolume &a, const LabelVolume &b)
  {
    AssertThrow(a.size == b.size, ExcMessage("dice(): the label volumes differ in size"));
    std::size_t both = 0, na = 0, nb = 0;
    for (std::size_t v = 0; v < a.labels.size(); ++v)
      {
        na += a.labels[v] != 0;
        nb += b.labels[v] != 0;
        both += a.labels[v] != 0 && b.labels[v] != 0;
      }
    return na + nb > 0 ? 2.0 * both / (na + nb) : 1.0;
  }

  std::pair<Point<3>, Tensor<1, 3>> fit_plane(const CTVolume &mask)
  {
    std::vector<Point<3>> points;
    for (unsigned int k = 0; k < mask.size[2]; ++k)
      for (unsigned int j = 0; j < mask.size[1]; ++j)
        for (unsigned int i = 0; i < mask.size[0]; ++i)
          if (mask.value(i, j, k) != 0)
            points.push_back(mask.physical_point(i, j, k));
    AssertThrow(points.size() >= 3, ExcMessage("fit_plane(): the mask has fewer than 3 voxels"));
    Point<3> centre;
    for (const auto &p : points)
      centre += p / double(points.size());
    SymmetricTensor<2, 3> covariance;
    for (const auto &p : points)
      covariance += symmetrize(outer_product(p - centre, p - centre));
    // Eigenvalues in descending order: the last eigenvector is the normal.
    const auto eigen = eigenvectors(covariance);
    return {centre, eigen[2].second};
  }

  double section_equivalent_diameter(const CTVolume &image, const LabelVolume &labels, const Point<3> &centre,
                                     const Tensor<1, 3> &normal, const double max_radius)
  {
    // An orthonormal frame (e1, e2) of the plane.
    const Tensor<1, 3> n  = normal / normal.norm();
    Tensor<1, 3>       e1 = std::abs(n[0]) < 0.9 ? Tensor<1, 3>({1, 0, 0}) : Tensor<1, 3>({0, 1, 0});
    e1 -= (e1 * n) * n;
    e1 /= e1.norm();
    const Tensor<1, 3> e2   = cross_product_3d(n, e1);
    const double       step = 0.25 * std::min({image.spacing[0], image.spacing[1], image.spacing[2]});
    auto lumen_at = [&](const Point<3> &x) {
      const Point<3> c = image.continuous_index(x);
      long           index[3];
      for (unsigned int d = 0; d < 3; ++d)
        {
          index[d] = std::lround(c[d]);
          if (index[d] < 0 || index[d] >= long(image.size[d]))
            return false;
        }
      return labels.labels[image.linear_index(index[0], index[1], index[2])] != 0;
    };
    const unsigned int n_rays = 360;
    double             area   = 0;
    for (unsigned int r = 0; r < n_rays; ++r)
      {
        const double       theta = 2 * numbers::PI * r / n_rays;
        const Tensor<1, 3> ray   = std::cos(theta) * e1 + std::sin(theta) * e2;
        double             reach = 0;
        while (reach < max_radius && lumen_at(centre + (reach + step) * ray))
          reach += step;
        area += 0.5 * reach * reach * 2 * numbers::PI / n_rays;
      }
    return 2 * std::sqrt(area / numbers::PI);
  }

  double slice_equivalent_diameter(const CTVolume &image, const LabelVolume &labels, const unsigned int k)
  {
    std::size_t n = 0;
    for (unsigned int j = 0; j < image.size[1]; ++j)
      for (unsigned int i = 0; i < image.size[0]; ++i)
        n += labels.labels[image.linear_index(i, j, k)] != 0;
    const double area = n * image.spacing[0] * image.spacing[1];
    return 2 * std::sqrt(area / numbers::PI);
  }
} // namespace valsalva::image
