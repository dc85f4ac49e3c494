#pragma once
/**
 * Lagrangian points are owned rank by rank, with the part's elements; the fluid cells they
 * touch may belong to other ranks. Each rank needs only the points within the kernel's reach
 * of its own cells. Instead of every rank gathering every point (memory and traffic growing
 * with the whole part on every rank), each rank publishes a few boxes that cover its cells
 * (extended by the reach) and the owners send each point to the ranks whose boxes contain it.
 */
#include <deal.II/base/bounding_box.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/grid/cell_id.h>

#include <utility>
#include <vector>

namespace valsalva::coupling
{
  /// The boxes that cover a rank's cells when it asks for the points near them: more fit the
  /// cells closer (fewer points sent), but every rank receives all ranks' boxes at each search.
  /// 32 gave exactly the touched points on the 3D demo on 4 and 8 ranks (doc/coupling.md).
  constexpr unsigned int cover_boxes_per_rank = 32;

  /// At most @p max_boxes boxes that cover @p cell_boxes: the cells are put in tree order (their
  /// CellIds, p4est's space-filling curve, so runs are compact), runs of consecutive cells are
  /// merged into one box while that adds no volume, and then the neighbouring boxes whose
  /// merge adds least volume, until at most @p max_boxes are left.
  template <int dim>
  std::vector<dealii::BoundingBox<dim>>
  cover_in_tree_order(std::vector<std::pair<dealii::CellId, dealii::BoundingBox<dim>>> cell_boxes,
                      const unsigned int                                                max_boxes);

  template <int dim>
  struct NearbyPoints
  {
    std::vector<unsigned int>       ids;       ///< global numbers (rank by rank), sorted
    std::vector<dealii::Point<dim>> positions; ///< positions[k] is point ids[k]
  };

  /// Every rank's points that lie in one of this rank's @p boxes (collective). @p owned: this
  /// rank's points, numbered globally from @p first_owned.
  template <int dim>
  NearbyPoints<dim> gather_points_in(const std::vector<dealii::BoundingBox<dim>> &boxes,
                                     const std::vector<dealii::Point<dim>> &owned, const unsigned int first_owned,
                                     const MPI_Comm comm);

  template <int dim>
  struct PointsByCell
  {
    NearbyPoints<dim>                      nearby;  ///< the points near this rank's cells
    std::vector<std::vector<unsigned int>> in_cell; ///< in_cell[k]: indices into nearby, sorted
  };

  /// The points of all ranks inside each of this rank's @p cell_boxes (collective): covers the
  /// boxes, gathers the points in the cover (gather_points_in) and sorts them into the boxes.
  template <int dim>
  PointsByCell<dim> points_in_cell_boxes(const std::vector<std::pair<dealii::CellId, dealii::BoundingBox<dim>>> &cell_boxes,
                                         const std::vector<dealii::Point<dim>> &owned, const unsigned int first_owned,
                                         const MPI_Comm comm);

  /// The global number of this rank's first point and the number of points of all ranks.
  std::pair<unsigned int, unsigned int> first_and_total(const unsigned int n_owned, const MPI_Comm comm);
} // namespace valsalva::coupling
