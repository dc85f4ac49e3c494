#pragma once
/**
 * Space in the fluid box that is not blood: held at rest by constraining the velocity there.
 *
 * An immersed vessel wall in a box leaves a pocket of "fluid" outside it. Where that pocket
 * touches the open outlet it carries the aortic pressure down to the outside of the left
 * ventricular outflow tract, and the closed valve's load then drives blood through the porous
 * (regularised) wall around the valve: in the 3D demo nearly all of the diastolic backflow
 * (doc/results.md). The tissue around a real root is not blood, so the scene can exclude the
 * pocket: the side of a part's surface that its outward normals point to (the wall's outer
 * surface) becomes a rigid, no-slip region of the Eulerian mesh.
 */
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/types.h>
#include <deal.II/grid/tria.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

namespace valsalva::fluid
{
  /// "Fluid/Excluded region".
  struct ExcludedRegionParameters
  {
    std::string                             part; ///< empty: no region
    std::set<dealii::types::boundary_id>    surface_ids;
    double                                  depth_tolerance = 0; ///< cm inside the surface a held cell may reach

    static void declare_parameters(dealii::ParameterHandler &prm); ///< inside "Fluid"
    void        parse_parameters(dealii::ParameterHandler &prm);    ///< inside "Fluid"
    bool        enabled() const { return !part.empty(); }
  };

  /**
   * The outer side of a surface made of a mesh's boundary faces (the faces with the given ids):
   * a point is outside when the nearest face centre s, with the face's normal n pointing out of
   * the mesh, has (x - s).n >= 0 and x lies within a face diameter of s along the surface. The
   * second condition keeps an open surface's outside from reaching round its rims: past the
   * outlet cut of a vessel the box is blood again.
   */
  template <int dim>
  class SurfaceExterior
  {
  public:
    /// Throws if no boundary face of @p mesh has one of @p ids (@p entry names the setting).
    SurfaceExterior(const dealii::Triangulation<dim> &mesh, const std::set<dealii::types::boundary_id> &ids,
                    const std::string &entry);
    ~SurfaceExterior();
    /// Where a point lies, from one nearest-face query.
    struct Location
    {
      bool   in_region;    ///< on the outer side, within the rims
      double depth_inside; ///< along the nearest face's normal on the inner side (0 on the outer side)
    };
    Location locate(const dealii::Point<dim> &x) const;
    bool     contains(const dealii::Point<dim> &x) const { return locate(x).in_region; }
    unsigned int n_faces() const { return centres_.size(); }

  private:
    std::vector<dealii::Point<dim>>     centres_;
    std::vector<dealii::Tensor<1, dim>> normals_;   ///< unit, out of the mesh
    std::vector<double>                 diameters_; ///< of each face
    struct Tree;
    std::unique_ptr<Tree> tree_;
  };
} // namespace valsalva::fluid
