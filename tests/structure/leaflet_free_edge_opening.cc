// The idealised leaflet meshed partly open (IdealisedLeafletGeometry::free_edge_opening a).
// Expected values and their reasons (R 1.2, H 1.4, commissure gap 0.1, half angle 57 degrees):
//  - the free edge's middle (s = 0, t = 1) is the blend (1 - a) * axis + a * arc point on the
//    leaflet's centre line: (a (1 - gap) R, 0, H), so 0 at a = 0 (the closed leaflet, all three
//    meeting on the axis) and 0.162 cm at a = 0.15;
//  - the free edge's ends (s = -1, 1) are those of the closed leaflet for every a: both the V
//    to the axis and the arc end at (1 - gap) R (cos 57, +-sin 57) at z = H;
//  - neighbouring leaflets (turned by 120 degrees) have their free edges' middles sqrt(3) a
//    (1 - gap) R apart (the chord of a 120 degree arc), the gap the kernels no longer close;
//  - the plate's middle layer of vertices (2 cells through: the layer at the mid-surface) on the
//    free edge lies on the analytic blended curve to round-off, and no hexahedron is inverted;
//  - an opening outside [0, 1) is refused with a message that names it.
#include <valsalva/structure/idealised_leaflet.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/numbers.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <cmath>
#include <set>

#include "../tests.h"

using namespace dealii;
using namespace valsalva::structure;
using valsalva::testing::check_range;
using valsalva::testing::out;

namespace
{
  Point<3> turned(const Point<3> &p, const double angle)
  {
    return Point<3>(std::cos(angle) * p[0] - std::sin(angle) * p[1], std::sin(angle) * p[0] + std::cos(angle) * p[1],
                    p[2]);
  }

  /// The largest distance of the free edge's mid-layer vertices from the analytic curve
  /// mid_surface(s, 1) at the cells' s values (grading 0: equally spaced), and how many of
  /// those s values a mid-layer vertex was found at (all cells across + 1 of them expected).
  std::pair<double, unsigned int> free_edge_misfit(const IdealisedLeafletGeometry &g)
  {
    Triangulation<3> tria;
    make_idealised_leaflet(tria, g);
    double             misfit = 0;
    std::set<unsigned int> found;
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto &face : cell->face_iterators())
        if (face->at_boundary() && face->boundary_id() == 2)
          for (unsigned int v = 0; v < 4; ++v)
            {
              double       nearest = std::numeric_limits<double>::max();
              unsigned int nearest_i = 0;
              for (unsigned int i = 0; i <= g.cells_across; ++i)
                {
                  const double s = -1 + 2.0 * i / g.cells_across, d = face->vertex(v).distance(g.mid_surface(s, 1));
                  if (d < nearest)
                    nearest = d, nearest_i = i;
                }
              // Vertices off the mid-layer lie half the thickness away; keep the mid-layer's.
              if (nearest < 0.25 * g.thickness)
                {
                  misfit = std::max(misfit, nearest);
                  found.insert(nearest_i);
                }
            }
    return {misfit, found.size()};
  }

  double smallest_cell_measure(const IdealisedLeafletGeometry &g)
  {
    Triangulation<3> tria;
    make_idealised_leaflet(tria, g);
    double smallest = std::numeric_limits<double>::max();
    for (const auto &cell : tria.active_cell_iterators())
      smallest = std::min(smallest, cell->measure());
    return smallest;
  }
} // namespace

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  IdealisedLeafletGeometry g;
  g.half_angle_degrees = 57;
  g.cells_across = 12, g.cells_up = 8, g.cells_through = 2;
  const double r_open  = (1 - g.commissure_gap) * g.annulus_radius;
  const double phi     = 57 * numbers::PI / 180;
  const Point<3> end_plus(r_open * std::cos(phi), r_open * std::sin(phi), g.commissure_height);
  const Point<3> end_minus(r_open * std::cos(phi), -r_open * std::sin(phi), g.commissure_height);
  for (const double a : {0.0, 0.15, 0.3})
    {
      g.free_edge_opening = a;
      out() << "opening " << a << std::endl;
      const Point<3> middle = g.mid_surface(0, 1);
      check_range("  free edge's middle from (a (1 - gap) R, 0, H) (cm)",
                  middle.distance(Point<3>(a * r_open, 0, g.commissure_height)), 0, 1e-12);
      check_range("  free edge's ends from the closed leaflet's (cm)",
                  std::max(g.mid_surface(1, 1).distance(end_plus), g.mid_surface(-1, 1).distance(end_minus)), 0, 1e-12);
      check_range("  neighbours' middles apart less sqrt(3) a (1 - gap) R (cm)",
                  std::abs(middle.distance(turned(middle, 2 * numbers::PI / 3)) - std::sqrt(3.) * a * r_open), 0, 1e-12);
      const auto [misfit, found] = free_edge_misfit(g);
      check_range("  mesh's mid-layer free edge from the analytic curve (cm)", misfit, 0, 1e-12);
      check_range("  mid-layer free-edge vertices found, of the 13 expected", found, 13, 13);
      check_range("  smallest hexahedron's volume (cm^3)", smallest_cell_measure(g), 1e-7, 1);
    }

  for (const double a : {-0.1, 1.0})
    {
      g.free_edge_opening = a;
      try
        {
          Triangulation<3> tria;
          make_idealised_leaflet(tria, g);
          out() << "opening " << a << ": accepted (WRONG)" << std::endl;
        }
      catch (const std::exception &e)
        {
          const std::string message = e.what();
          out() << "opening " << a << ": refused, naming the opening: "
                << (message.find("free edge's opening must lie in [0, 1)") != std::string::npos ? "yes" : "NO")
                << std::endl;
        }
    }
}
