#pragma once
/**
 * The Eulerian mesh of a scene: a deal.II generator (any GridGenerator function, by name
 * and argument string) or a mesh file (Gmsh .msh, VTK .vtk, UCD .ucd/.inp), with its
 * boundary ids, scaled and globally refined as the scene says.
 */
#include <deal.II/base/parameter_handler.h>
#include <deal.II/grid/tria.h>

#include <set>
#include <string>

namespace valsalva
{
  struct MeshParameters
  {
    std::string  source = "generator"; ///< "generator" or "file"
    std::string  generator_name;
    std::string  generator_arguments;
    std::string  file_name;
    double       scale              = 1.0;
    unsigned int global_refinements = 0;
    /// "id : corner : corner; ..." boxes whose boundary faces get the id (applied before refinement)
    std::string  boundary_id_regions;
    /// dim expressions in x, y (, z) separated by ';' mapping every vertex; empty: none
    std::string  transformation;
    std::string  path = "Mesh"; ///< subsection path, for error messages

    static void declare_parameters(dealii::ParameterHandler &prm);
    /// Reads and validates; @p path is the subsection path used in error messages.
    void parse_parameters(dealii::ParameterHandler &prm, const std::string &path);
  };

  /// Fills the empty @p tria (serial or distributed) as @p parameters say.
  template <int dim>
  void create_mesh(dealii::Triangulation<dim> &tria, const MeshParameters &parameters);

  /// The shortest edge (vertex distance) of all active cells of the (possibly distributed) mesh,
  /// on every rank.
  template <int dim>
  double shortest_cell_edge(const dealii::Triangulation<dim> &tria);

  /// All boundary ids of the (possibly distributed) mesh, on every rank.
  template <int dim>
  std::set<dealii::types::boundary_id> collect_boundary_ids(const dealii::Triangulation<dim> &tria);
} // namespace valsalva
