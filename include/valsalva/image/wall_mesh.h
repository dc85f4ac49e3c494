#pragma once
/**
 * The vessel wall as a hexahedral (Q1) mesh around the lumen sections: for every section and
 * ray, vertices from the lumen's boundary out to the wall thickness; cells between neighbouring
 * rays, layers and sections. Boundary ids: 1 inlet cut, 2 outlet cut, 3 lumen (inner) surface,
 * 4 outer surface.
 */
#include <valsalva/image/lumen_sections.h>
#include <valsalva/image/mesh_quality.h>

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
} // namespace valsalva::image
