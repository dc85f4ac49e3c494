#pragma once
/**
 * Hexahedra to tetrahedra without new vertices: each hexahedron into the six tetrahedra of
 * Kuhn's (Freudenthal's) split along its diagonal from local vertex 0 to 7. Every face is cut
 * along the diagonal from its lowest to its highest local vertex, so the split is conforming
 * on structured meshes whose cells all share one orientation (a subdivided box, mapped).
 *
 * deal.II's convert_hypercube_to_simplex_mesh adds face and cell centres (24 tetrahedra per
 * hexahedron); on thin, curved plates such as leaflets, a face warped by more than half the
 * cell's thickness puts its centre on the wrong side and inverts tetrahedra (4 on the real
 * CT's first leaflet). Kuhn's tetrahedra use only the hexahedron's corners: they are positive
 * wherever the corners' scaled Jacobians are.
 */
#include <deal.II/grid/tria.h>

namespace valsalva::structure
{
  /// Fills the empty @p tets with the Kuhn split of @p hexes, material and boundary ids kept.
  /// Throws if the split does not conform (cells of different orientations).
  void split_into_kuhn_tetrahedra(const dealii::Triangulation<3> &hexes, dealii::Triangulation<3> &tets);
} // namespace valsalva::structure
