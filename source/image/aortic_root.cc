#include <valsalva/base/exceptions.h>
#include <valsalva/image/aortic_root.h>

#include <cmath>

namespace valsalva::image
{
  using namespace dealii;

  Tensor<1, 3> RootLandmarks::axis() const { return (stj_centre - annulus_centre) / root_height(); }

  double RootLandmarks::root_height() const { return (stj_centre - annulus_centre).norm(); }

  RootLandmarks RootLandmarks::from_masks(const CTVolume &annulus_mask, const CTVolume &stj_mask)
  {
    RootLandmarks l;
    std::tie(l.annulus_centre, l.annulus_normal) = fit_plane(annulus_mask);
    std::tie(l.stj_centre, l.stj_normal)         = fit_plane(stj_mask);
    const Tensor<1, 3> up = l.stj_centre - l.annulus_centre;
    if (l.annulus_normal * up < 0)
      l.annulus_normal = -l.annulus_normal;
    if (l.stj_normal * up < 0)
      l.stj_normal = -l.stj_normal;
    return l;
  }

  double RootSections::height(const unsigned int i) const
  {
    return (sections[annulus + i].centre - sections[annulus].centre).norm();
  }

  double RootSections::root_radius(const double z, const double theta) const
  {
    const unsigned int n = stj - annulus;
    const double       L = height(n);
    const double       u = std::clamp(z / L, 0.0, 1.0) * n;
    const unsigned int i = std::min<unsigned int>(std::floor(u), n - 1);
    const double       t = u - i;
    return (1 - t) * sections[annulus + i].radius_at(theta) + t * sections[annulus + i + 1].radius_at(theta);
  }

  RootSections build_root_sections(const LumenIndicator &lumen, const RootLandmarks &landmarks,
                                   const RootSectionSettings &settings)
  {
    const Tensor<1, 3> axis = landmarks.axis();
    const double       L    = landmarks.root_height();
    const unsigned int n_root  = std::max(2.0, std::ceil(L / settings.spacing));
    const unsigned int n_inlet = std::ceil(settings.inlet_length / settings.spacing - 1e-9);
    // The root sections share e1: the annulus normal's hint is any direction across the axis.
    const LumenSection annulus = cut_section(lumen, landmarks.annulus_centre, axis, Tensor<1, 3>({1, 0, 0}), settings.rays);

    RootSections root;
    for (unsigned int k = n_inlet; k > 0; --k)
      {
        LumenSection s = annulus;
        s.centre -= (settings.inlet_length * k / n_inlet) * axis;
        root.sections.push_back(s);
      }
    root.annulus = root.sections.size();
    root.sections.push_back(annulus);
    for (unsigned int i = 1; i <= n_root; ++i)
      root.sections.push_back(
        cut_section(lumen, landmarks.annulus_centre + (L * i / n_root) * axis, axis, annulus.e1, settings.rays));
    root.stj = root.sections.size() - 1;
    if (settings.outlet_length > 0)
      {
        const auto ascending =
          trace_centreline(lumen, root.sections.back(), 1, settings.outlet_length, settings.spacing,
                           settings.clearance, settings.max_jump, "Cuts/Outlet distance above the STJ", settings.rays);
        root.sections.insert(root.sections.end(), ascending.begin(), ascending.end());
      }
    return root;
  }

  RootMeasurements measure_root(const LumenIndicator &lumen, const RootLandmarks &landmarks, const RootSections &root,
                                const SectionSettings &rays)
  {
    RootMeasurements m;
    const LumenSection &reference = root.annulus_section();
    const LumenSection annulus = cut_section(lumen, landmarks.annulus_centre, landmarks.annulus_normal, reference.e1, rays);
    const LumenSection stj     = cut_section(lumen, landmarks.stj_centre, landmarks.stj_normal, reference.e1, rays);
    m.annulus_diameter   = annulus.equivalent_diameter();
    m.annulus_equivalent = annulus.equivalent_diameter();
    m.stj_diameter       = stj.maximal_diameter();
    m.stj_equivalent     = stj.equivalent_diameter();
    for (unsigned int i = root.annulus + 1; i < root.stj; ++i)
      if (root.sections[i].maximal_diameter() > m.sinus_diameter)
        {
          m.sinus_diameter   = root.sections[i].maximal_diameter();
          m.sinus_equivalent = root.sections[i].equivalent_diameter();
          m.sinus_height     = root.height(i - root.annulus);
        }
    // The lobes' direction from all root sections together (one section's is noisy).
    double c = 0, s = 0;
    for (unsigned int i = root.annulus + 1; i < root.stj; ++i)
      for (unsigned int k = 0; k < root.sections[i].n_rays(); ++k)
        {
          c += root.sections[i].radius[k] * std::cos(3 * root.sections[i].angle(k));
          s += root.sections[i].radius[k] * std::sin(3 * root.sections[i].angle(k));
        }
    m.lobe_angle = std::atan2(s, c) / 3;
    m.root_height = landmarks.root_height();
    for (unsigned int i = 0; i + 1 < root.sections.size(); ++i)
      {
        const double h = (root.sections[i + 1].centre - root.sections[i].centre).norm();
        m.centreline_length += h;
        m.lumen_volume += 0.5 * h * (root.sections[i].area() + root.sections[i + 1].area());
      }
    return m;
  }
} // namespace valsalva::image
