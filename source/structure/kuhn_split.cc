#include <valsalva/structure/kuhn_split.h>

#include <deal.II/grid/tria_description.h>

#include <algorithm>
#include <array>

namespace valsalva::structure
{
  using namespace dealii;

  void split_into_kuhn_tetrahedra(const Triangulation<3> &hexes, Triangulation<3> &tets)
  {
    AssertThrow(hexes.all_reference_cells_are_hyper_cube(),
                ExcMessage("split_into_kuhn_tetrahedra(): the mesh must be hexahedral"));
    // The six monotone paths 0 -> 7 through the unit cube's vertices (bit d = direction d).
    const std::array<std::array<unsigned int, 3>, 6> orders = {
      {{{0, 1, 2}}, {{0, 2, 1}}, {{1, 0, 2}}, {{1, 2, 0}}, {{2, 0, 1}}, {{2, 1, 0}}}};
    std::vector<CellData<3>> cells;
    for (const auto &hex : hexes.active_cell_iterators())
      for (const auto &order : orders)
        {
          CellData<3>  tet(4);
          unsigned int v = 0;
          tet.vertices[0] = hex->vertex_index(0);
          for (unsigned int step = 0; step < 3; ++step)
            {
              v |= 1u << order[step];
              tet.vertices[step + 1] = hex->vertex_index(v);
            }
          // The path's volume has the sign of its permutation: odd ones are swapped to positive.
          const bool odd = (order[0] + 1) % 3 != order[1];
          if (odd)
            std::swap(tet.vertices[2], tet.vertices[3]);
          tet.material_id = hex->material_id();
          cells.push_back(tet);
        }
    SubCellData boundary;
    unsigned int n_boundary_quads = 0;
    for (const auto &hex : hexes.active_cell_iterators())
      for (const unsigned int f : hex->face_indices())
        if (hex->face(f)->at_boundary())
          {
            ++n_boundary_quads;
            const auto   face = hex->face(f);
            // Face vertices 0 and 3 are the face's lowest and highest local cell vertices.
            for (const unsigned int other : {1u, 2u})
              {
                CellData<2> triangle(3);
                triangle.vertices    = {face->vertex_index(0), face->vertex_index(other), face->vertex_index(3)};
                triangle.boundary_id = face->boundary_id();
                boundary.boundary_quads.push_back(triangle);
              }
          }
    tets.create_triangulation(hexes.get_vertices(), cells, boundary);
    unsigned int n_boundary_triangles = 0;
    for (const auto &face : tets.active_face_iterators())
      n_boundary_triangles += face->at_boundary();
    AssertThrow(n_boundary_triangles == 2 * n_boundary_quads,
                ExcMessage("split_into_kuhn_tetrahedra(): the split does not conform (" +
                           std::to_string(n_boundary_triangles) + " boundary triangles for " +
                           std::to_string(n_boundary_quads) + " boundary quadrilaterals): the cells' orientations differ"));
  }
} // namespace valsalva::structure
