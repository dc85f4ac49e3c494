#pragma once
/**
 * An idealised aortic valve leaflet in its closed position, with Driessen-like dimensions,
 * as a hexahedral mesh of a curved plate of constant thickness (convert it to tetrahedra for
 * P1/P2 parts). The root's axis is z; the leaflet occupies the sector |theta| <= half angle.
 *
 *  - attachment curve (on the root wall r = R): theta = s * half_angle, z = (1 - gap) H s^2,
 *    s in [-1, 1], rising to the commissures at (1 - gap) H;
 *  - free edge (at z = H): from near the commissure at theta = -half_angle in to the axis and
 *    back out to +half_angle, ending a commissure gap (gap R) short of the wall; the gap, radial
 *    and vertical, keeps the cells at the commissure ends from degenerating. With an opening
 *    a > 0 each free-edge point is instead the blend (1 - a) closed + a open of that point and
 *    of the arc r = (1 - gap) R, theta = s half_angle between the same two ends: the free edge's
 *    middle then lies a (1 - gap) R out from the axis on the leaflet's centre line, and the
 *    leaflets are meshed partly open (stress-free with their free edges apart);
 *  - the mid-surface blends the two with a belly that sags toward the ventricle (-z);
 *  - the plate is extruded along the mid-surface normal, the aortic face on the +z side.
 *
 * Boundary ids: 1 attachment line, 2 free edge, 3 ventricular face, 4 aortic face,
 * 5 commissure ends. Lengths in cm.
 */
#include <deal.II/base/point.h>
#include <deal.II/grid/tria.h>

#include <functional>
#include <string>

namespace valsalva::structure
{
  struct IdealisedLeafletGeometry
  {
    double       annulus_radius     = 1.2;  ///< R
    double       commissure_height  = 1.4;  ///< H: attachment nadir to the free edge
    double       belly_depth        = 0.25; ///< sag of the belly below the blend of the two curves
    double       thickness          = 0.05;
    double       half_angle_degrees = 57;   ///< half the leaflet's sector (the commissures)
    double       commissure_gap     = 0.1;  ///< free-edge ends gap R inside the wall and gap H above the commissures
    /// a in [0, 1): 0 the free edge runs to the axis (closed, neighbouring free edges touching);
    /// a > 0 moves it the fraction a of the way to the arc along the wall (partly open).
    double       free_edge_opening  = 0;
    unsigned int cells_across = 12, cells_up = 8, cells_through = 2;
    /// g in [0, 1]: the cells across sit at s = (1 - g) sigma + g sin(pi sigma / 2) for equally
    /// spaced sigma, so g > 0 narrows them toward the commissures, where the attachment rises
    /// steeply and the plate is short from attachment to free edge: uniform cells are long and
    /// flat there and split into sliver tetrahedra. 0: equally spaced in s.
    double commissure_grading = 0;

    /// Parses "R : H : belly : thickness : half angle : cells across, up, through".
    static IdealisedLeafletGeometry parse(const std::string &entry, const std::string &arguments);

    /// The point of the mid-surface at (s, t), s in [-1, 1] (commissure to commissure) and
    /// t in [0, 1] (attachment to free edge).
    dealii::Point<3> mid_surface(const double s, const double t) const;
    /// The two commissures (the ends of the attachment line).
    dealii::Point<3> commissure(const int side) const;
  };

  /// Fills the empty @p tria with the leaflet (hexahedra, boundary ids as above).
  void make_idealised_leaflet(dealii::Triangulation<3> &tria, const IdealisedLeafletGeometry &geometry);

  /// Fills the empty @p tria with a plate of the geometry's thickness and cells around any
  /// @p mid_surface (s in [-1, 1], t in [0, 1], boundary ids as above): each vertex is the
  /// mid-surface point plus its offset along the surface's unit normal, so the plate keeps its
  /// thickness however the mid-surface is bent (moving the vertices of a finished plate by a
  /// non-rigid map would not; see make_root_leaflets).
  void make_leaflet_plate(dealii::Triangulation<3> &tria, const IdealisedLeafletGeometry &cells_and_thickness,
                          const std::function<dealii::Point<3>(double s, double t)> &mid_surface);
} // namespace valsalva::structure
