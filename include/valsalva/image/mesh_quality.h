#pragma once
/**
 * Element quality of the model's meshes, checked before they are written: a tangled or
 * sliver cell makes the structure's explicit step unstable long before anything else does.
 */
#include <deal.II/base/point.h>
#include <deal.II/grid/tria.h>

namespace valsalva::image
{
  struct MeshQuality
  {
    double       min_scaled_jacobian = 1; ///< over every vertex of every cell: 1 a cube, <= 0 inverted
    unsigned int inverted_cells      = 0;
    dealii::Point<3> worst_cell_centre; ///< where the minimum is
  };

  /// The scaled Jacobian of each hexahedron at its eight vertices: det(e1, e2, e3) / (|e1| |e2| |e3|)
  /// of the three edges leaving the vertex (as in Verdict / Cubit's quality metrics).
  MeshQuality hexahedral_quality(const dealii::Triangulation<3> &tria);

  struct TetrahedralQuality
  {
    double           min_volume_quality    = 1; ///< 1 a regular tetrahedron, 0 a flat one
    double           median_volume_quality = 1;
    unsigned int     slivers               = 0; ///< cells below sliver_threshold
    unsigned int     inverted_cells        = 0; ///< negative signed volume
    dealii::Point<3> worst_cell_centre;

    static constexpr double sliver_threshold = 0.01;
  };

  /// The volume quality 6 sqrt(2) V / l_rms^3 of each tetrahedron (V its volume, l_rms the root
  /// mean square of its six edges; Parthasarathy et al. 1994), which vanishes for slivers whose
  /// edges are all fine.
  TetrahedralQuality tetrahedral_quality(const dealii::Triangulation<3> &tria);
} // namespace valsalva::image
