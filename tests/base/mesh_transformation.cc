// Mesh/Transformation maps the coarse mesh's vertices, after the boundary id regions (which are
// in the untransformed coordinates). The unit square (4 x 4 cells) mapped by (x, y) -> (x, y (1 + x))
// has the area int_0^1 (1 + x) dx = 3/2, exact because the map is bilinear, as the cells' Q1
// mapping; the region at x = 1, y < 1/2 (untransformed) becomes the face segment 0 < y < 1 of
// length 1. An invalid expression and a wrong number of them stop with the entry named.
#include <valsalva/base/mesh.h>

#include <deal.II/grid/grid_tools.h>

#include "../tests.h"

using namespace dealii;
using namespace valsalva;
using namespace valsalva::testing;

namespace
{
  MeshParameters square(const std::string &transformation)
  {
    MeshParameters p;
    p.generator_name      = "subdivided_hyper_rectangle";
    p.generator_arguments = "4, 4 : 0, 0 : 1, 1 : false";
    p.boundary_id_regions = "5 : 0.99, 0 : 1.01, 0.5";
    p.transformation      = transformation;
    p.path                = "Fluid/Mesh";
    return p;
  }

  double boundary_length(const Triangulation<2> &tria, const types::boundary_id id)
  {
    double length = 0;
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto &face : cell->face_iterators())
        if (face->at_boundary() && face->boundary_id() == id)
          length += face->measure();
    return length;
  }
} // namespace

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  Triangulation<2>                 tria;
  create_mesh(tria, square("x; y*(1 + x)"));
  check_range("area of the mapped square (exact 1.5)", GridTools::volume(tria), 1.5 - 1e-12, 1.5 + 1e-12);
  check_range("length of the region's faces (exact 1)", boundary_length(tria, 5), 1 - 1e-12, 1 + 1e-12);

  out() << "unknown variable named: "
        << yes_no(fails_naming([] { Triangulation<2> t; create_mesh(t, square("x; y*(1 + q)")); },
                               {"Fluid/Mesh/Transformation", "y*(1 + q)", "x,y"}))
        << std::endl;
  out() << "one expression for 2d named: "
        << yes_no(fails_naming([] { Triangulation<2> t; create_mesh(t, square("2*x")); },
                               {"Fluid/Mesh/Transformation", "2 expressions"}))
        << std::endl;
}
