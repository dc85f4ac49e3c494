// structure::split_into_kuhn_tetrahedra on a 3 x 2 x 2 box [0,1] x [0,0.5] x [0,0.25] that is
// then sheared, x += 0.3 z, and an idealised leaflet. Expected, by construction:
//  - six tetrahedra per hexahedron, all positively oriented;
//  - conforming: every interior triangle shared by two tetrahedra, so the boundary has two
//    triangles per boundary quadrilateral (the split throws otherwise);
//  - the sheared box's volume 0.125 and its boundary ids 0-5 with face areas 0.125 (x faces,
//    sheared: 0.125 sqrt(1 + 0.3^2)), 0.25 (y faces, the shear keeps their area) and 0.5 (z)
//    exactly: an affine cell's six tetrahedra fill it;
//  - the leaflet: the tetrahedra's volume equals the hexahedra's to the trilinear cells'
//    non-planarity (within 0.5 %), ids 1-5 kept, and every tetrahedron positive.
#include <valsalva/structure/idealised_leaflet.h>
#include <valsalva/structure/kuhn_split.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include "../tests.h"

#include <map>

using namespace dealii;
using namespace valsalva;
using testing::check_range;
using testing::out;

namespace
{
  struct Split
  {
    unsigned int                             cells = 0, negative = 0;
    double                                   volume = 0;
    std::map<types::boundary_id, double>     face_area;
  };

  Split measure(const Triangulation<3> &tets)
  {
    Split s;
    for (const auto &cell : tets.active_cell_iterators())
      {
        ++s.cells;
        const Tensor<1, 3> a = cell->vertex(1) - cell->vertex(0), b = cell->vertex(2) - cell->vertex(0),
                           c = cell->vertex(3) - cell->vertex(0);
        const double v = a * cross_product_3d(b, c) / 6;
        s.negative += v <= 0;
        s.volume += v;
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            {
              const auto   face = cell->face(f);
              const double area = 0.5 * cross_product_3d(face->vertex(1) - face->vertex(0), face->vertex(2) - face->vertex(0)).norm();
              s.face_area[face->boundary_id()] += area;
            }
      }
    return s;
  }
} // namespace

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  {
    Triangulation<3> box, tets;
    GridGenerator::subdivided_hyper_rectangle(box, {3, 2, 2}, Point<3>(0, 0, 0), Point<3>(1, 0.5, 0.25), true);
    GridTools::transform([](const Point<3> &p) { return Point<3>(p[0] + 0.3 * p[2], p[1], p[2]); }, box);
    structure::split_into_kuhn_tetrahedra(box, tets);
    const Split s = measure(tets);
    out() << "sheared box: " << s.cells << " tetrahedra for " << box.n_active_cells() << " hexahedra, " << s.negative
          << " not positive" << std::endl;
    check_range("sheared box: volume / 0.125", s.volume / 0.125, 1 - 1e-12, 1 + 1e-12);
    const double expected[6] = {0.125 * std::sqrt(1.09), 0.125 * std::sqrt(1.09), 0.25, 0.25, 0.5, 0.5};
    for (types::boundary_id id = 0; id < 6; ++id)
      check_range("sheared box: area of boundary id " + std::to_string(id) + " / expected",
                  s.face_area.count(id) ? s.face_area.at(id) / expected[id] : 0, 1 - 1e-12, 1 + 1e-12);
  }
  {
    Triangulation<3> leaflet, tets;
    structure::make_idealised_leaflet(leaflet, structure::IdealisedLeafletGeometry());
    structure::split_into_kuhn_tetrahedra(leaflet, tets);
    const Split s = measure(tets);
    out() << "idealised leaflet: " << s.cells << " tetrahedra for " << leaflet.n_active_cells() << " hexahedra, "
          << s.negative << " not positive, boundary ids";
    for (const auto &[id, area] : s.face_area)
      out() << " " << id;
    out() << std::endl;
    check_range("idealised leaflet: tetrahedra's volume / hexahedra's", s.volume / GridTools::volume(leaflet), 0.995, 1.005);
    std::cerr << "leaflet volume ratio " << s.volume / GridTools::volume(leaflet) << std::endl;
  }
}
