#include <valsalva/base/exceptions.h>
#include <valsalva/image/root_leaflets.h>

#include <deal.II/base/numbers.h>
#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace valsalva::image
{
  using namespace dealii;

  namespace
  {
    /// Height, radius and angle of @p x in the frame of the annulus section (axis = normal).
    struct Cylindrical
    {
      double z, r, theta;
    };
    Cylindrical cylindrical(const LumenSection &frame, const Point<3> &x)
    {
      const Tensor<1, 3> d = x - frame.centre;
      const double       a = d * frame.e1, b = d * frame.e2;
      return {d * frame.normal, std::hypot(a, b), std::atan2(b, a)};
    }

    /// The cubic through equally spaced samples p0..p3 between p1 (t = 0) and p2 (t = 1) whose
    /// slope is continuous from one interval to the next (Catmull-Rom).
    double catmull_rom(const double p0, const double p1, const double p2, const double p3, const double t)
    {
      return p1 + 0.5 * t * ((p2 - p0) + t * ((2 * p0 - 5 * p1 + 4 * p2 - p3) + t * (3 * (p1 - p2) + p3 - p0)));
    }
  } // namespace

  SmoothRootRadius::SmoothRootRadius(const RootSections &root, const unsigned int modes)
    : root_(root)
    , modes_(modes)
  {
    if (modes == 0)
      return;
    for (const auto &section : root.sections)
      {
        const unsigned int n = section.n_rays();
        AssertThrow(2 * modes < n, ExcMessage("SmoothRootRadius: " + std::to_string(modes) + " modes need more than " +
                                              std::to_string(2 * modes) + " rays, the sections have " +
                                              std::to_string(n)));
        // Equally spaced rays: the discrete Fourier coefficients are the least-squares fit.
        std::vector<double> a(modes + 1, 0.), b(modes + 1, 0.);
        for (unsigned int k = 0; k < n; ++k)
          for (unsigned int m = 0; m <= modes; ++m)
            {
              const double weight = (m == 0 ? 1.0 : 2.0) / n;
              a[m] += weight * section.radius[k] * std::cos(m * section.angle(k));
              b[m] += weight * section.radius[k] * std::sin(m * section.angle(k));
            }
        cosine_.push_back(a);
        sine_.push_back(b);
      }
  }

  double SmoothRootRadius::operator()(const double z, const double theta) const
  {
    if (modes_ == 0)
      return root_.root_radius(z, theta);
    auto section_radius = [&](const long j) {
      const auto k = std::clamp<long>(j, 0, long(root_.sections.size()) - 1);
      double     r = 0;
      for (unsigned int m = 0; m <= modes_; ++m)
        r += cosine_[k][m] * std::cos(m * theta) + sine_[k][m] * std::sin(m * theta);
      return r;
    };
    // As root_radius, but a cubic in z with the inlet's and the aorta's sections beyond the
    // root's ends as the outer samples.
    const unsigned int n = root_.stj - root_.annulus;
    const double       u = std::clamp(z / root_.height(n), 0.0, 1.0) * n;
    const unsigned int i = std::min<unsigned int>(std::floor(u), n - 1);
    const long         j = root_.annulus + i;
    return catmull_rom(section_radius(j - 1), section_radius(j), section_radius(j + 1), section_radius(j + 2), u - i);
  }

  RootLeaflets make_root_leaflets(const RootSections &root, const RootMeasurements &measurements,
                                  const RootLeafletSettings &settings)
  {
    const LumenSection &annulus = root.annulus_section();
    double              R       = 0;
    for (const double r : annulus.radius)
      R += r / annulus.n_rays();

    RootLeaflets leaflets;
    auto        &g        = leaflets.geometry;
    g.annulus_radius      = R;
    g.commissure_height   = settings.height_fraction * measurements.root_height;
    g.belly_depth         = settings.belly_fraction * g.commissure_height;
    g.thickness           = settings.thickness;
    g.half_angle_degrees  = settings.half_angle_degrees;
    g.cells_across        = settings.cells_across;
    g.cells_up            = settings.cells_up;
    g.cells_through       = settings.cells_through;
    g.commissure_grading  = settings.commissure_grading;
    g.free_edge_opening   = settings.free_edge_opening;
    const SmoothRootRadius rho(root, settings.radius_modes);
    AssertThrow(settings.centre_angles.empty() || settings.centre_angles.size() == 3,
                ExcMessage("make_root_leaflets(): give three centre angles or none"));
    for (unsigned int k = 0; k < 3; ++k)
      leaflets.centre_angles[k] = settings.centre_angles.empty() ? measurements.lobe_angle + 2 * numbers::PI * k / 3
                                                                 : settings.centre_angles[k];
    for (unsigned int k = 0; k < 3; ++k)
      {
        // The idealised leaflet's mid-surface, turned to its sinus and stretched radially to the
        // root's radius at each height. The plate is built around the stretched surface: the
        // stretch varies steeply with height near the annulus, and stretching a finished plate
        // there tangled its cells (negative Jacobians on the real CT's belly).
        const double centre_angle = leaflets.centre_angles[k];
        auto         in_root      = [&](const double s, const double t) {
          const Point<3> q     = g.mid_surface(s, t);
          const double   r     = std::hypot(q[0], q[1]);
          const double   theta = std::atan2(q[1], q[0]) + centre_angle;
          const double   scale = rho(q[2], theta) * (1 - settings.clearance) / R;
          return Point<3>(annulus.centre + q[2] * annulus.normal + r * scale * annulus.ray(theta));
        };
        leaflets.meshes[k] = std::make_unique<Triangulation<3>>();
        structure::make_leaflet_plate(*leaflets.meshes[k], g, in_root);
      }
    return leaflets;
  }

  ClosureCheck check_closure(const RootSections &root, const RootLeaflets &leaflets, const CTVolume &lumen_distance,
                             const double clearance, const unsigned int resolution)
  {
    const LumenSection &frame  = root.annulus_section();
    const double        extent = *std::max_element(frame.radius.begin(), frame.radius.end());
    const double        h      = 2 * extent / resolution;
    std::vector<bool>   covered(resolution * resolution, false);
    auto                pixel_centre = [&](const unsigned int i) { return -extent + (i + 0.5) * h; };

    auto cover_triangle = [&](const std::array<Point<2>, 3> &t) {
      const double area = (t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) - (t[2][0] - t[0][0]) * (t[1][1] - t[0][1]);
      if (std::abs(area) < 1e-14)
        return;
      const double x0 = std::min({t[0][0], t[1][0], t[2][0]}), x1 = std::max({t[0][0], t[1][0], t[2][0]});
      const double y0 = std::min({t[0][1], t[1][1], t[2][1]}), y1 = std::max({t[0][1], t[1][1], t[2][1]});
      const int    i0 = std::max(0, int(std::floor((x0 + extent) / h))), i1 = std::min(int(resolution) - 1, int((x1 + extent) / h));
      const int    j0 = std::max(0, int(std::floor((y0 + extent) / h))), j1 = std::min(int(resolution) - 1, int((y1 + extent) / h));
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i)
          {
            const double x = pixel_centre(i), y = pixel_centre(j);
            bool         inside = true;
            for (unsigned int e = 0; e < 3 && inside; ++e)
              {
                const Point<2> &a = t[e], &b = t[(e + 1) % 3];
                const double    c = (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]);
                inside            = area > 0 ? c >= 0 : c <= 0;
              }
            if (inside)
              covered[j * resolution + i] = true;
          }
    };

    ClosureCheck check;
    unsigned int n_vertices = 0, n_inside = 0;
    for (const auto &mesh : leaflets.meshes)
      {
        for (const auto &face : mesh->active_face_iterators())
          if (face->at_boundary() && (face->boundary_id() == 3 || face->boundary_id() == 4))
            {
              std::array<Point<2>, 4> p;
              for (unsigned int v = 0; v < 4; ++v)
                {
                  const Tensor<1, 3> d = face->vertex(v) - frame.centre;
                  p[v]                 = Point<2>(d * frame.e1, d * frame.e2);
                }
              cover_triangle({{p[0], p[1], p[3]}});
              cover_triangle({{p[0], p[3], p[2]}});
            }
          else if (face->at_boundary() && face->boundary_id() == 1)
            for (unsigned int v = 0; v < 4; ++v)
              {
                const Cylindrical c   = cylindrical(frame, face->vertex(v));
                const double      gap = root.root_radius(c.z, c.theta) - c.r;
                if (gap > check.attachment_gap)
                  {
                    check.attachment_gap = gap;
                    check.widest_gap     = {c.z, c.theta};
                  }
              }
        for (const auto &x : mesh->get_vertices())
          {
            const double d = lumen_distance.interpolate(x, std::numeric_limits<double>::max());
            ++n_vertices;
            n_inside += d <= 0;
            if (d > check.outside_depth)
              {
                const Cylindrical c = cylindrical(frame, x);
                check.outside_depth = d;
                check.deepest_outside = {c.z, c.theta};
              }
          }
      }
    // The orifice: what a line along the axis passes through at every height from the annulus
    // to the commissures, inside the leaflets' attachment (a fraction c of the radius inside the
    // wall, a gap the wall's own forces seal).
    auto narrowest = [&](const double theta) {
      double r = frame.radius_at(theta);
      for (unsigned int i = root.annulus; i <= root.stj && root.height(i - root.annulus) <= leaflets.geometry.commissure_height; ++i)
        r = std::min(r, root.sections[i].radius_at(theta));
      return r;
    };
    unsigned int n_orifice = 0, n_open = 0;
    for (unsigned int j = 0; j < resolution; ++j)
      for (unsigned int i = 0; i < resolution; ++i)
        {
          const double x = pixel_centre(i), y = pixel_centre(j);
          if (std::hypot(x, y) < (1 - clearance) * narrowest(std::atan2(y, x)))
            {
              ++n_orifice;
              n_open += !covered[j * resolution + i];
            }
        }
    check.orifice_area       = n_orifice * h * h;
    check.open_area_fraction = double(n_open) / n_orifice;
    check.inside_fraction    = double(n_inside) / n_vertices;
    return check;
  }
} // namespace valsalva::image
