#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/structure/idealised_leaflet.h>

#include <deal.II/base/numbers.h>
#include <deal.II/base/utilities.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <cmath>

namespace valsalva::structure
{
  using namespace dealii;

  IdealisedLeafletGeometry IdealisedLeafletGeometry::parse(const std::string &entry, const std::string &arguments)
  {
    const auto parts = split_and_trim(arguments, ':');
    const std::string format = "R : H : belly depth : thickness : half angle (degrees) : cells across, up, through";
    AssertThrow(parts.size() == 6, ExcInvalidEntry(entry, arguments, "give six arguments: " + format));
    IdealisedLeafletGeometry g;
    try
      {
        g.annulus_radius     = std::stod(parts[0]);
        g.commissure_height  = std::stod(parts[1]);
        g.belly_depth        = std::stod(parts[2]);
        g.thickness          = std::stod(parts[3]);
        g.half_angle_degrees = std::stod(parts[4]);
        const auto cells     = split_and_trim(parts[5], ',');
        AssertThrow(cells.size() == 3, ExcInvalidEntry(entry, arguments, "three cell counts: " + format));
        g.cells_across  = std::stoul(cells[0]);
        g.cells_up      = std::stoul(cells[1]);
        g.cells_through = std::stoul(cells[2]);
      }
    catch (std::logic_error &)
      {
        AssertThrow(false, ExcInvalidEntry(entry, arguments, "numbers expected: " + format));
      }
    AssertThrow(g.annulus_radius > 0 && g.commissure_height > 0 && g.thickness > 0 && g.belly_depth >= 0,
                ExcInvalidEntry(entry, arguments, "R, H and the thickness must be positive, the belly depth >= 0"));
    AssertThrow(g.half_angle_degrees > 0 && g.half_angle_degrees < 60,
                ExcInvalidEntry(entry, arguments, "the half angle must lie in (0, 60) degrees (three leaflets)"));
    AssertThrow(g.cells_across >= 2 && g.cells_across % 2 == 0 && g.cells_up >= 1 && g.cells_through >= 1,
                ExcInvalidEntry(entry, arguments, "cells across must be even and at least 2 (the free edge kinks at s = 0)"));
    return g;
  }

  Point<3> IdealisedLeafletGeometry::mid_surface(const double s, const double t) const
  {
    const double   theta = s * half_angle_degrees * numbers::PI / 180.0;
    const double   R = annulus_radius, H = commissure_height;
    // The attachment rises to the commissures at (1 - gap) H, just below the free edge's ends,
    // so that the commissure end faces are not parallel to the free edge (no degenerate cells).
    const Point<3> attachment(R * std::cos(theta), R * std::sin(theta), (1 - commissure_gap) * H * s * s);
    const double   rho = std::abs(s) * (1 - commissure_gap) * R;
    const double   phi = (s < 0 ? -1 : 1) * half_angle_degrees * numbers::PI / 180.0;
    const double   a = free_edge_opening, r_open = (1 - commissure_gap) * R;
    // Both the closed V and the open arc end at the same two points (s = -1, 1).
    const Point<3> free_edge((1 - a) * rho * std::cos(phi) + a * r_open * std::cos(theta),
                             (1 - a) * rho * std::sin(phi) + a * r_open * std::sin(theta), H);
    Point<3>       p = attachment + t * (free_edge - attachment);
    p[2] -= belly_depth * std::sin(numbers::PI * t) * (1 - s * s);
    return p;
  }

  Point<3> IdealisedLeafletGeometry::commissure(const int side) const
  {
    return mid_surface(side < 0 ? -1.0 : 1.0, 0.0);
  }

  void make_idealised_leaflet(Triangulation<3> &tria, const IdealisedLeafletGeometry &g)
  {
    make_leaflet_plate(tria, g, [&g](const double s, const double t) { return g.mid_surface(s, t); });
  }

  void make_leaflet_plate(Triangulation<3> &tria, const IdealisedLeafletGeometry &g,
                          const std::function<Point<3>(double s, double t)> &mid_surface)
  {
    AssertThrow(g.commissure_grading >= 0 && g.commissure_grading <= 1,
                ExcMessage("make_leaflet_plate(): the commissure grading must lie in [0, 1], not " +
                           std::to_string(g.commissure_grading)));
    // A box in (sigma, t, r), ids set on it, then mapped: the mid-surface at (s(sigma), t) plus
    // (r - 1/2) thickness along the unit normal (d/ds x d/dt: +z side for this parametrisation).
    GridGenerator::subdivided_hyper_rectangle(tria, {g.cells_across, g.cells_up, g.cells_through},
                                              Point<3>(-1, 0, 0), Point<3>(1, 1, 1));
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto &face : cell->face_iterators())
        if (face->at_boundary())
          {
            const Point<3> c = face->center();
            if (std::abs(c[1]) < 1e-12)
              face->set_boundary_id(1);
            else if (std::abs(c[1] - 1) < 1e-12)
              face->set_boundary_id(2);
            else if (std::abs(c[2]) < 1e-12)
              face->set_boundary_id(3);
            else if (std::abs(c[2] - 1) < 1e-12)
              face->set_boundary_id(4);
            else
              face->set_boundary_id(5);
          }
    AssertThrow(g.free_edge_opening >= 0 && g.free_edge_opening < 1,
                ExcMessage("make_leaflet_plate(): the free edge's opening must lie in [0, 1) (0 closed, toward 1 "
                           "against the wall), not " + std::to_string(g.free_edge_opening)));
    const double grading = g.commissure_grading, thickness = g.thickness;
    GridTools::transform(
      [&](const Point<3> &q) {
        const double       h  = 1e-6;
        const double       s  = (1 - grading) * q[0] + grading * std::sin(numbers::PI / 2 * q[0]), t = q[1];
        const Tensor<1, 3> ds = (mid_surface(s + h, t) - mid_surface(s - h, t)) / (2 * h);
        const Tensor<1, 3> dt = (mid_surface(s, std::min(t + h, 1.0)) - mid_surface(s, std::max(t - h, 0.0))) /
                                (std::min(t + h, 1.0) - std::max(t - h, 0.0));
        Tensor<1, 3> n = cross_product_3d(ds, dt);
        n /= n.norm();
        return mid_surface(s, t) + (q[2] - 0.5) * thickness * n;
      },
      tria);
  }
} // namespace valsalva::structure
