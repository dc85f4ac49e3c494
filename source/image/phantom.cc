#include <valsalva/image/phantom.h>

#include <deal.II/base/numbers.h>

#include <cmath>
#include <random>

namespace valsalva::image
{
  using namespace dealii;

  Point<3> AorticRootPhantom::centre(const double z) const
  {
    const double bend = z > curvature_start ? 0.1 * (z - curvature_start) * (z - curvature_start) : 0.0;
    return Point<3>(bend, 0, z);
  }

  double AorticRootPhantom::radius(const double z, const double theta) const
  {
    auto ramp = [](const double a, const double b, const double s) { return a + (b - a) * std::clamp(s, 0.0, 1.0); };
    if (z <= annulus_z) // LVOT widening to the annulus over its last cm
      return 0.5 * ramp(lvot_diameter, annulus_diameter, 1 - (annulus_z - z));
    if (z <= stj_z)
      {
        // Three sinus lobes (cos 3 theta), largest at sinus_z, vanishing at annulus and STJ.
        const double s     = (z - annulus_z) / (stj_z - annulus_z);
        const double base  = 0.5 * ramp(annulus_diameter, stj_diameter, s);
        const double shape = z <= sinus_z ? std::sin(0.5 * numbers::PI * (z - annulus_z) / (sinus_z - annulus_z)) :
                                            std::cos(0.5 * numbers::PI * (z - sinus_z) / (stj_z - sinus_z));
        const double base_at_sinus = 0.5 * ramp(annulus_diameter, stj_diameter, (sinus_z - annulus_z) / (stj_z - annulus_z));
        const double lobe          = 0.5 * sinus_diameter - base_at_sinus;
        return base + lobe * shape * 0.5 * (1 + std::cos(3 * theta));
      }
    return 0.5 * ramp(stj_diameter, aorta_diameter, z - stj_z);
  }

  bool AorticRootPhantom::in_lumen(const Point<3> &x) const
  {
    if (x[2] < 0 || x[2] > length)
      return false;
    const Point<3> c     = centre(x[2]);
    const double   dx    = x[0] - c[0], dy = x[1] - c[1];
    const double   theta = std::atan2(dy, dx);
    return dx * dx + dy * dy < std::pow(radius(x[2], theta), 2);
  }

  double AorticRootPhantom::area(const double z) const
  {
    const unsigned int n = 3600;
    double             a = 0;
    for (unsigned int i = 0; i < n; ++i)
      a += 0.5 * std::pow(radius(z, 2 * numbers::PI * (i + 0.5) / n), 2) * 2 * numbers::PI / n;
    return a;
  }

  CTVolume AorticRootPhantom::make_volume() const
  {
    CTVolume v;
    const double half_width = 0.5 * sinus_diameter + 1.5 + 0.1 * std::pow(length - curvature_start, 2);
    v.spacing = {{spacing, spacing, spacing}};
    v.size    = {{static_cast<unsigned int>(std::ceil(2 * half_width / spacing)),
                  static_cast<unsigned int>(std::ceil((sinus_diameter + 3) / spacing)),
                  static_cast<unsigned int>(std::ceil((length + 1) / spacing))}};
    v.origin  = Point<3>(-half_width + 0.5 * (0.1 * std::pow(length - curvature_start, 2)), -0.5 * (sinus_diameter + 3), -0.5);
    v.values.resize(v.n_voxels());
    std::mt19937                     random(seed);
    std::normal_distribution<double> noise(0, noise_hu);
    for (unsigned int k = 0; k < v.size[2]; ++k)
      for (unsigned int j = 0; j < v.size[1]; ++j)
        for (unsigned int i = 0; i < v.size[0]; ++i)
          {
            // Partial volume: the lumen fraction of 2^3 samples in the voxel.
            const Point<3> x       = v.physical_point(i, j, k);
            unsigned int   inside  = 0;
            for (unsigned int s = 0; s < 8; ++s)
              inside += in_lumen(x + Tensor<1, 3>({((s & 1) ? 0.25 : -0.25) * spacing, ((s & 2) ? 0.25 : -0.25) * spacing,
                                                   ((s & 4) ? 0.25 : -0.25) * spacing}));
            v.value(i, j, k) = tissue_hu + (lumen_hu - tissue_hu) * inside / 8.0 + noise(random);
          }
    return v;
  }
  double AorticRootPhantom::radial_surface_distance(const Point<3> &x) const
  {
    const Point<3> c = centre(x[2]);
    return std::abs(std::hypot(x[0] - c[0], x[1] - c[1]) - radius(x[2], std::atan2(x[1] - c[1], x[0] - c[0])));
  }
} // namespace valsalva::image
