#include <valsalva/base/exceptions.h>
#include <valsalva/image/lumen_sections.h>

#include <deal.II/base/numbers.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>

namespace valsalva::image
{
  using namespace dealii;

  LumenIndicator::LumenIndicator(const CTVolume &geometry, const LabelVolume &labels)
    : occupancy_(geometry)
  {
    AssertThrow(labels.size == geometry.size, ExcMessage("LumenIndicator: image and labels differ in size"));
    for (std::size_t v = 0; v < labels.labels.size(); ++v)
      occupancy_.values[v] = labels.labels[v] != 0;
  }

  double LumenSection::angle(const unsigned int k) const { return 2 * numbers::PI * k / n_rays(); }

  Tensor<1, 3> LumenSection::ray(const double theta) const { return std::cos(theta) * e1 + std::sin(theta) * e2; }

  Point<3> LumenSection::boundary_point(const unsigned int k, const double offset) const
  {
    return centre + (radius[k] + offset) * ray(angle(k));
  }

  double LumenSection::radius_at(const double theta) const
  {
    const double       u = theta / (2 * numbers::PI) * n_rays();
    const double       f = std::floor(u);
    const long         k = static_cast<long>(f);
    const unsigned int n = n_rays();
    const unsigned int a = ((k % long(n)) + n) % n, b = (a + 1) % n;
    return (1 - (u - f)) * radius[a] + (u - f) * radius[b];
  }

  double LumenSection::area() const
  {
    // The polygon of the ray ends: triangles (centre, p_k, p_k+1).
    const double sine = std::sin(2 * numbers::PI / n_rays());
    double       a    = 0;
    for (unsigned int k = 0; k < n_rays(); ++k)
      a += 0.5 * radius[k] * radius[(k + 1) % n_rays()] * sine;
    return a;
  }

  double LumenSection::equivalent_diameter() const { return 2 * std::sqrt(area() / numbers::PI); }

  double LumenSection::maximal_diameter() const
  {
    double d = 0;
    for (unsigned int k = 0; k < n_rays(); ++k)
      d = std::max(d, radius[k] + radius_at(angle(k) + numbers::PI));
    return d;
  }

  namespace
  {
    /// The distance from @p centre along @p ray to the lumen's boundary: march in quarter
    /// voxels to the first point outside, then bisect.
    double reach(const LumenIndicator &lumen, const Point<3> &centre, const Tensor<1, 3> &ray, const double step,
                 const double max_radius)
    {
      double inside = 0;
      while (inside < max_radius && lumen.inside(centre + (inside + step) * ray))
        inside += step;
      if (inside >= max_radius)
        return max_radius;
      double outside = inside + step;
      for (unsigned int i = 0; i < 7; ++i)
        {
          const double middle = 0.5 * (inside + outside);
          (lumen.inside(centre + middle * ray) ? inside : outside) = middle;
        }
      return 0.5 * (inside + outside);
    }

    Tensor<1, 3> unit(const Tensor<1, 3> &v) { return v / v.norm(); }
  } // namespace

  LumenSection cut_section(const LumenIndicator &lumen, const Point<3> &centre, const Tensor<1, 3> &normal,
                           const Tensor<1, 3> &e1_hint, const SectionSettings &settings)
  {
    LumenSection s;
    s.centre = centre;
    s.normal = unit(normal);
    Tensor<1, 3> e1 = e1_hint - (e1_hint * s.normal) * s.normal;
    if (e1.norm() < 1e-6) // the hint lies along the normal: any orthogonal direction
      e1 = std::abs(s.normal[0]) < 0.9 ? Tensor<1, 3>({1, 0, 0}) - s.normal[0] * s.normal
                                       : Tensor<1, 3>({0, 1, 0}) - s.normal[1] * s.normal;
    s.e1 = unit(e1);
    s.e2 = cross_product_3d(s.normal, s.e1);
    const auto  &g    = lumen.occupancy();
    const double step = 0.25 * std::min({g.spacing[0], g.spacing[1], g.spacing[2]});
    s.radius.resize(settings.n_rays);
    for (unsigned int k = 0; k < settings.n_rays; ++k)
      s.radius[k] = reach(lumen, centre, s.ray(s.angle(k)), step, settings.max_radius);
    std::vector<double> sorted = s.radius;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double limit = settings.outlier_ratio * sorted[sorted.size() / 2];
    for (auto &r : s.radius)
      r = std::min(r, limit);
    // A median over neighbouring rays removes single-ray spikes (voxel noise, a small branch)
    // that would shear the wall's cells.
    const unsigned int  n = s.radius.size(), half = settings.median_rays / 2;
    std::vector<double> filtered(n), window(2 * half + 1);
    for (unsigned int k = 0; k < n; ++k)
      {
        for (unsigned int w = 0; w < window.size(); ++w)
          window[w] = s.radius[(k + n + w - half) % n];
        std::nth_element(window.begin(), window.begin() + half, window.end());
        filtered[k] = window[half];
      }
    s.radius = filtered;
    return s;
  }

  LumenSection centred_section(const LumenIndicator &lumen, const Point<3> &centre, const Tensor<1, 3> &normal,
                               const Tensor<1, 3> &e1_hint, const SectionSettings &settings)
  {
    LumenSection s = cut_section(lumen, centre, normal, e1_hint, settings);
    for (unsigned int pass = 0; pass < 4; ++pass)
      {
        // The centroid of the polygon: area-weighted centroids of its triangles.
        Tensor<1, 3> moment;
        double       area = 0;
        for (unsigned int k = 0; k < s.n_rays(); ++k)
          {
            const Point<3> a = s.boundary_point(k), b = s.boundary_point((k + 1) % s.n_rays());
            const double   t = 0.5 * cross_product_3d(a - s.centre, b - s.centre) * s.normal;
            moment += t * ((a - s.centre) + (b - s.centre)) / 3.0;
            area += t;
          }
        const Tensor<1, 3> shift = moment / area;
        if (shift.norm() < 1e-4)
          break;
        s = cut_section(lumen, s.centre + shift, s.normal, s.e1, settings);
      }
    return s;
  }

  std::vector<LumenSection> trace_centreline(const LumenIndicator &lumen, const LumenSection &start, const int direction,
                                             const double length, const double step, const double clearance,
                                             const double max_jump, const std::string &entry,
                                             const SectionSettings &settings)
  {
    const unsigned int        n_steps = std::max(1.0, std::ceil(length / step - 1e-9));
    const double              h       = length / n_steps;
    std::vector<LumenSection> sections;
    sections.reserve(n_steps); // previous points into it
    const LumenSection *previous = &start;
    for (unsigned int i = 0; i < n_steps; ++i)
      {
        const Point<3> predicted = previous->centre + direction * h * previous->normal;
        LumenSection   s         = centred_section(lumen, predicted, previous->normal, previous->e1, settings);
        // Tilt toward the line between the centres (half of it: a smooth centreline), at most
        // by the angle at which this plane and the last would meet at the wall's outer radius.
        const Tensor<1, 3> chord   = unit(direction * (s.centre - previous->centre));
        Tensor<1, 3>       target  = unit(previous->normal + chord);
        const double       reach   = *std::max_element(previous->radius.begin(), previous->radius.end()) + clearance;
        const double       allowed = std::atan(0.5 * h / reach);
        const double       turn    = std::acos(std::clamp(target * previous->normal, -1.0, 1.0));
        if (turn > allowed)
          {
            Tensor<1, 3> across = target - (target * previous->normal) * previous->normal;
            across /= across.norm();
            target = std::cos(allowed) * previous->normal + std::sin(allowed) * across;
          }
        s = centred_section(lumen, previous->centre + direction * h * target, target, previous->e1, settings);
        const double ratio = s.equivalent_diameter() / previous->equivalent_diameter();
        AssertThrow(ratio < 1 + max_jump && ratio > 1 / (1 + max_jump),
                    ExcInvalidEntry(entry, Utilities::to_string(length),
                                    "the lumen's diameter jumps from " + Utilities::to_string(previous->equivalent_diameter(), 3) +
                                      " to " + Utilities::to_string(s.equivalent_diameter(), 3) + " cm at " +
                                      Utilities::to_string((i + 1) * h, 3) +
                                      " cm along the centreline: the segmentation leaks into a neighbouring vessel "
                                      "there. Cut before it (a shorter distance), or raise the intensity window's "
                                      "lower bound / the level set's curvature weight"));
        sections.push_back(std::move(s));
        previous = &sections.back();
      }
    return sections;
  }
} // namespace valsalva::image
