#include <valsalva/base/exceptions.h>
#include <valsalva/image/wall_mesh.h>

#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria_description.h>

namespace valsalva::image
{
  using namespace dealii;

  void make_wall_mesh(Triangulation<3> &tria, const std::vector<LumenSection> &sections, const double thickness,
                      const unsigned int layers)
  {
    AssertThrow(sections.size() >= 2, ExcMessage("make_wall_mesh(): at least two sections are needed"));
    AssertThrow(thickness > 0 && layers >= 1, ExcMessage("make_wall_mesh(): positive thickness and layers needed"));
    const unsigned int n_rays = sections.front().n_rays(), n_sections = sections.size();
    for (const auto &s : sections)
      AssertThrow(s.n_rays() == n_rays, ExcMessage("make_wall_mesh(): the sections differ in their number of rays"));
    // Vertex (i section, j ray, l layer).
    auto vertex = [&](const unsigned int i, const unsigned int j, const unsigned int l) {
      return (i * n_rays + (j % n_rays)) * (layers + 1) + l;
    };
    std::vector<Point<3>> vertices(n_sections * n_rays * (layers + 1));
    for (unsigned int i = 0; i < n_sections; ++i)
      for (unsigned int j = 0; j < n_rays; ++j)
        for (unsigned int l = 0; l <= layers; ++l)
          vertices[vertex(i, j, l)] = sections[i].boundary_point(j, thickness * l / layers);

    // deal.II's vertex order is lexicographic in (radial, around, along): right-handed, as
    // e_r x e_theta is the sections' normal, the direction of travel.
    std::vector<CellData<3>> cells;
    for (unsigned int i = 0; i + 1 < n_sections; ++i)
      for (unsigned int j = 0; j < n_rays; ++j)
        for (unsigned int l = 0; l < layers; ++l)
          {
            CellData<3> cell;
            for (unsigned int v = 0; v < 8; ++v)
              cell.vertices[v] = vertex(i + ((v >> 2) & 1), j + ((v >> 1) & 1), l + (v & 1));
            cells.push_back(cell);
          }
    tria.create_triangulation(vertices, cells, SubCellData());

    // Boundary ids from the (section, layer) of the faces' vertices.
    const unsigned int per_section = n_rays * (layers + 1);
    for (const auto &cell : tria.active_cell_iterators())
      for (const auto &face : cell->face_iterators())
        if (face->at_boundary())
          {
            unsigned int i_min = n_sections, i_max = 0, l_min = layers, l_max = 0;
            for (const unsigned int v : face->vertex_indices())
              {
                const unsigned int index = face->vertex_index(v);
                i_min = std::min(i_min, index / per_section);
                i_max = std::max(i_max, index / per_section);
                l_min = std::min(l_min, index % (layers + 1));
                l_max = std::max(l_max, index % (layers + 1));
              }
            if (i_max == 0)
              face->set_boundary_id(wall_ids::inlet);
            else if (i_min == n_sections - 1)
              face->set_boundary_id(wall_ids::outlet);
            else if (l_max == 0)
              face->set_boundary_id(wall_ids::lumen);
            else
              {
                AssertThrow(l_min == layers, ExcInternalError());
                face->set_boundary_id(wall_ids::outer);
              }
          }
  }
} // namespace valsalva::image
