#include <valsalva/base/exceptions.h>
#include <valsalva/image/segmentation.h>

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

  LabelVolume segment_lumen(const CTVolume &image, const Point<3> &seed, const double lower, const double upper,
                            const std::string &entry)
  {
    AssertThrow(lower < upper, ExcInvalidEntry(entry + "/Intensity window", Utilities::to_string(lower) + " : " +
                                                 Utilities::to_string(upper), "the lower bound must be below the upper"));
    const Point<3> index = image.continuous_index(seed);
    std::array<unsigned int, 3> voxel;
    for (unsigned int d = 0; d < 3; ++d)
      {
        const long r = std::lround(index[d]);
        std::ostringstream s;
        s << seed;
        AssertThrow(r >= 0 && r < long(image.size[d]),
                    ExcInvalidEntry(entry + "/Seed", s.str(), "it lies outside the image (cm, in the image's frame)"));
        voxel[d] = r;
      }
    const std::size_t start = image.linear_index(voxel[0], voxel[1], voxel[2]);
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
    result.labels.assign(image.n_voxels(), 0);
    flood(image.size, result.labels, start, 1,
          [&](const std::size_t v) { return image.values[v] >= lower && image.values[v] <= upper; });

    // Holes: background that cannot reach the border. Mark the border's background as 2.
    const auto &s = image.size;
    for (unsigned int k = 0; k < s[2]; ++k)
      for (unsigned int j = 0; j < s[1]; ++j)
        for (unsigned int i = 0; i < s[0]; ++i)
          if ((i == 0 || j == 0 || k == 0 || i + 1 == s[0] || j + 1 == s[1] || k + 1 == s[2]) &&
              result.labels[image.linear_index(i, j, k)] == 0)
            flood(s, result.labels, image.linear_index(i, j, k), 2, [](const std::size_t) { return true; });
    for (auto &l : result.labels)
      l = l == 2 ? 0 : 1;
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
