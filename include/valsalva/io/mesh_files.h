#pragma once
/**
 * Mesh files of the model build: Gmsh 2.2 ASCII .msh of a hexahedral or tetrahedral mesh
 * (cells tagged with their material id, boundary faces with their boundary id as the physical
 * tag: what deal.II's GridIn::read_msh and so the simulator read back), VTU of a mesh for
 * ParaView, and an ASCII STL of a mesh's boundary faces with given ids (a surface).
 */
#include <deal.II/base/types.h>
#include <deal.II/grid/tria.h>

#include <set>
#include <string>

namespace valsalva::io
{
  void write_msh(const dealii::Triangulation<3> &tria, const std::string &file_name);
  void write_vtu(const dealii::Triangulation<3> &tria, const std::string &file_name);
  /// The boundary faces with an id in @p ids as triangles (quadrilaterals split in two),
  /// with normals into the mesh (for the wall's inner surface: out of the lumen it bounds).
  /// Returns the surface's area.
  double write_stl(const dealii::Triangulation<3> &tria, const std::set<dealii::types::boundary_id> &ids,
                   const std::string &solid_name, const std::string &file_name);
} // namespace valsalva::io
