#pragma once
/**
 * The vessel wall as a hexahedral (Q1) mesh around the lumen sections: for every section and
 * ray, vertices from the lumen's boundary out to the wall thickness; cells between neighbouring
 * rays, layers and sections. Boundary ids: 1 inlet cut, 2 outlet cut, 3 lumen (inner) surface,
 * 4 outer surface.
 */
#include <valsalva/image/lumen_sections.h>

#include <deal.II/grid/tria.h>

namespace valsalva::image
{
  namespace wall_ids
  {
    constexpr dealii::types::boundary_id inlet = 1, outlet = 2, lumen = 3, outer = 4;
  }

  /// Fills the empty @p tria with the wall of @p thickness (cm, @p layers cells through it)
  /// around @p sections (all with the same number of rays: one cell per ray around).
  void make_wall_mesh(dealii::Triangulation<3> &tria, const std::vector<LumenSection> &sections, const double thickness,
                      const unsigned int layers);

  struct MeshQuality
  {
    double       min_scaled_jacobian = 1; ///< over every vertex of every cell: 1 a cube, <= 0 inverted
    unsigned int inverted_cells      = 0;
    dealii::Point<3> worst_cell_centre; ///< where the minimum is
  };

  /// The scaled Jacobian of each hexahedron at its eight vertices: det(e1, e2, e3) / (|e1| |e2| |e3|)
  /// of the three edges leaving the vertex (as in Verdict / Cubit's quality metrics).
  MeshQuality hexahedral_quality(const dealii::Triangulation<3> &tria);
} // namespace valsalva::image
