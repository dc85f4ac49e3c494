#include <valsalva/base/exceptions.h>
#include <valsalva/io/mesh_files.h>

#include <deal.II/grid/grid_out.h>

#include <fstream>
#include <iomanip>
#include <sstream>

namespace valsalva::io
{
  using namespace dealii;

  namespace
  {
    std::ofstream open(const std::string &file_name)
    {
      std::ofstream out(file_name);
      AssertThrow(out, ExcSceneError("Cannot write <" + file_name + ">: check that its folder exists and is writable"));
      out << std::setprecision(12);
      return out;
    }

    /// The corners of a deal.II face (or cell) in Gmsh's cyclic order: deal.II numbers a
    /// quadrilateral's vertices lexicographically (0 1 / 2 3), Gmsh around it (0 1 2 3).
    std::vector<unsigned int> gmsh_order(const unsigned int n_vertices, const bool hypercube)
    {
      if (!hypercube)
        return n_vertices == 3 ? std::vector<unsigned int>{0, 1, 2} : std::vector<unsigned int>{0, 1, 2, 3};
      return n_vertices == 4 ? std::vector<unsigned int>{0, 1, 3, 2} : std::vector<unsigned int>{0, 1, 3, 2, 4, 5, 7, 6};
    }
  } // namespace

  void write_msh(const Triangulation<3> &tria, const std::string &file_name)
  {
    std::ofstream out = open(file_name);
    out << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n" << tria.n_vertices() << "\n";
    for (unsigned int v = 0; v < tria.n_vertices(); ++v)
      out << v + 1 << " " << tria.get_vertices()[v] << "\n";
    out << "$EndNodes\n$Elements\n";
    std::ostringstream elements;
    unsigned int       n = 0;
    for (const auto &cell : tria.active_cell_iterators())
      {
        const bool hex = cell->reference_cell().is_hyper_cube();
        elements << ++n << " " << (hex ? 5 : 4) << " 2 " << cell->material_id() << " " << cell->material_id();
        for (const unsigned int v : gmsh_order(cell->n_vertices(), hex))
          elements << " " << cell->vertex_index(v) + 1;
        elements << "\n";
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            {
              const bool quad = face->n_vertices() == 4;
              elements << ++n << " " << (quad ? 3 : 2) << " 2 " << face->boundary_id() << " " << face->boundary_id();
              for (const unsigned int v : gmsh_order(face->n_vertices(), quad))
                elements << " " << face->vertex_index(v) + 1;
              elements << "\n";
            }
      }
    out << n << "\n" << elements.str() << "$EndElements\n";
    AssertThrow(out, ExcSceneError("Writing <" + file_name + "> failed (disk full?)"));
  }

  void write_vtu(const Triangulation<3> &tria, const std::string &file_name)
  {
    std::ofstream out = open(file_name);
    GridOut().write_vtu(tria, out);
  }

  double write_stl(const Triangulation<3> &tria, const std::set<types::boundary_id> &ids, const std::string &solid_name,
                   const std::string &file_name)
  {
    std::ofstream out = open(file_name);
    out << "solid " << solid_name << "\n";
    double area = 0;
    for (const auto &cell : tria.active_cell_iterators())
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary() && ids.count(cell->face(f)->boundary_id()))
          {
            const auto face = cell->face(f);
            std::vector<Point<3>> corners;
            const bool quad = face->n_vertices() == 4;
            for (const unsigned int v : gmsh_order(face->n_vertices(), quad))
              corners.push_back(face->vertex(v));
            // Orient into the mesh: toward the cell's centre.
            const Tensor<1, 3> normal = cross_product_3d(corners[1] - corners[0], corners[2] - corners[0]);
            if (normal * (face->center() - cell->center()) > 0)
              std::reverse(corners.begin(), corners.end());
            for (unsigned int t = 0; t + 2 < corners.size(); ++t)
              {
                const Point<3>    &a = corners[0], &b = corners[t + 1], &c = corners[t + 2];
                Tensor<1, 3>       n = cross_product_3d(b - a, c - a);
                area += 0.5 * n.norm();
                n /= n.norm();
                out << "facet normal " << n << "\n outer loop\n  vertex " << a << "\n  vertex " << b << "\n  vertex "
                    << c << "\n endloop\nendfacet\n";
              }
          }
    out << "endsolid " << solid_name << "\n";
    return area;
  }
} // namespace valsalva::io
