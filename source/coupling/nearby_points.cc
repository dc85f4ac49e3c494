#include <valsalva/coupling/nearby_points.h>

#include <deal.II/boost_adaptors/bounding_box.h>
#include <deal.II/boost_adaptors/point.h>
#include <deal.II/numerics/rtree.h>

#include <algorithm>
#include <map>
#include <numeric>

namespace valsalva::coupling
{
  using namespace dealii;

  namespace
  {
    template <int dim>
    BoundingBox<dim> merged(BoundingBox<dim> a, const BoundingBox<dim> &b)
    {
      a.merge_with(b);
      return a;
    }

    /// The volume a merge adds beyond the two boxes': 0 or less for boxes that overlap
    /// along a run, large where the tree order jumps.
    template <int dim>
    double excess(const BoundingBox<dim> &a, const BoundingBox<dim> &b)
    {
      return merged(a, b).volume() - a.volume() - b.volume();
    }
  } // namespace

  template <int dim>
  std::vector<BoundingBox<dim>> cover_in_tree_order(std::vector<std::pair<CellId, BoundingBox<dim>>> cell_boxes,
                                                    const unsigned int                               max_boxes)
  {
    Assert(max_boxes > 0, ExcMessage("cover_in_tree_order: max_boxes must be positive"));
    std::sort(cell_boxes.begin(), cell_boxes.end(),
              [](const auto &a, const auto &b) { return a.first < b.first; });
    // Runs of cells merged while the merged box is no larger than its parts together: the
    // curve's jumps (between octants, coarse cells) start a new box.
    std::vector<BoundingBox<dim>> cover;
    for (const auto &[id, box] : cell_boxes)
      if (!cover.empty() && excess(cover.back(), box) <= 0)
        cover.back().merge_with(box);
      else
        cover.push_back(box);
    // Then the neighbours in the list whose merge adds least, until few enough are left.
    // (excesses[i]: what merging boxes i and i + 1 adds; only the merged box's neighbours change.)
    std::vector<double> excesses;
    for (std::size_t i = 0; i + 1 < cover.size(); ++i)
      excesses.push_back(excess(cover[i], cover[i + 1]));
    while (cover.size() > max_boxes)
      {
        const std::size_t best = std::min_element(excesses.begin(), excesses.end()) - excesses.begin();
        cover[best].merge_with(cover[best + 1]);
        cover.erase(cover.begin() + best + 1);
        excesses.erase(excesses.begin() + best);
        if (best > 0)
          excesses[best - 1] = excess(cover[best - 1], cover[best]);
        if (best + 1 < cover.size())
          excesses[best] = excess(cover[best], cover[best + 1]);
      }
    return cover;
  }

  std::pair<unsigned int, unsigned int> first_and_total(const unsigned int n_owned, const MPI_Comm comm)
  {
    const std::vector<unsigned int> counts = Utilities::MPI::all_gather(comm, n_owned);
    const unsigned int              rank   = Utilities::MPI::this_mpi_process(comm);
    return {std::accumulate(counts.begin(), counts.begin() + rank, 0u),
            std::accumulate(counts.begin(), counts.end(), 0u)};
  }

  template <int dim>
  NearbyPoints<dim> gather_points_in(const std::vector<BoundingBox<dim>> &boxes, const std::vector<Point<dim>> &owned,
                                     const unsigned int first_owned, const MPI_Comm comm)
  {
    // Every rank's boxes, tagged with their rank, in one tree (a few boxes per rank).
    // (Sent as corner coordinates, 2 dim doubles a box.)
    std::vector<double> corners;
    for (const auto &box : boxes)
      for (const Point<dim> &corner : {box.get_boundary_points().first, box.get_boundary_points().second})
        for (unsigned int d = 0; d < dim; ++d)
          corners.push_back(corner[d]);
    const std::vector<std::vector<double>>                 all_corners = Utilities::MPI::all_gather(comm, corners);
    std::vector<std::pair<BoundingBox<dim>, unsigned int>> tagged;
    for (unsigned int r = 0; r < all_corners.size(); ++r)
      for (std::size_t i = 0; i + 2 * dim <= all_corners[r].size(); i += 2 * dim)
        {
          Point<dim> low, high;
          for (unsigned int d = 0; d < dim; ++d)
            {
              low[d]  = all_corners[r][i + d];
              high[d] = all_corners[r][i + dim + d];
            }
          tagged.emplace_back(BoundingBox<dim>({low, high}), r);
        }
    const auto tree = pack_rtree(tagged);

    // Each owned point goes once to every rank with a box that contains it: its number and
    // coordinates, 1 + dim doubles (numbers below 2^53 are exact).
    std::map<unsigned int, std::vector<double>> to_send;
    std::vector<std::pair<BoundingBox<dim>, unsigned int>> hits;
    std::vector<unsigned int>                              ranks;
    for (unsigned int k = 0; k < owned.size(); ++k)
      {
        hits.clear();
        tree.query(boost::geometry::index::intersects(owned[k]), std::back_inserter(hits));
        ranks.clear();
        for (const auto &hit : hits)
          ranks.push_back(hit.second);
        std::sort(ranks.begin(), ranks.end());
        ranks.erase(std::unique(ranks.begin(), ranks.end()), ranks.end());
        for (const unsigned int r : ranks)
          {
            auto &message = to_send[r];
            message.push_back(first_owned + k);
            for (unsigned int d = 0; d < dim; ++d)
              message.push_back(owned[k][d]);
          }
      }
    const auto received = Utilities::MPI::some_to_some(comm, to_send);

    std::vector<std::pair<unsigned int, Point<dim>>> found;
    for (const auto &[rank, message] : received)
      for (std::size_t i = 0; i + dim < message.size(); i += 1 + dim)
        {
          Point<dim> p;
          for (unsigned int d = 0; d < dim; ++d)
            p[d] = message[i + 1 + d];
          found.emplace_back(static_cast<unsigned int>(message[i]), p);
        }
    std::sort(found.begin(), found.end(), [](const auto &a, const auto &b) { return a.first < b.first; });
    NearbyPoints<dim> nearby;
    for (const auto &[id, p] : found)
      {
        nearby.ids.push_back(id);
        nearby.positions.push_back(p);
      }
    return nearby;
  }

  template <int dim>
  PointsByCell<dim> points_in_cell_boxes(const std::vector<std::pair<CellId, BoundingBox<dim>>> &cell_boxes,
                                         const std::vector<Point<dim>> &owned, const unsigned int first_owned,
                                         const MPI_Comm comm)
  {
    PointsByCell<dim> result;
    result.nearby    = gather_points_in(cover_in_tree_order(cell_boxes, cover_boxes_per_rank), owned, first_owned, comm);
    const auto tree  = pack_rtree_of_indices(result.nearby.positions);
    result.in_cell.resize(cell_boxes.size());
    for (std::size_t k = 0; k < cell_boxes.size(); ++k)
      {
        auto &found = result.in_cell[k];
        tree.query(boost::geometry::index::intersects(cell_boxes[k].second), std::back_inserter(found));
        std::sort(found.begin(), found.end());
      }
    return result;
  }

  template std::vector<BoundingBox<2>> cover_in_tree_order(std::vector<std::pair<CellId, BoundingBox<2>>>,
                                                           const unsigned int);
  template std::vector<BoundingBox<3>> cover_in_tree_order(std::vector<std::pair<CellId, BoundingBox<3>>>,
                                                           const unsigned int);
  template NearbyPoints<2> gather_points_in(const std::vector<BoundingBox<2>> &, const std::vector<Point<2>> &,
                                            const unsigned int, const MPI_Comm);
  template NearbyPoints<3> gather_points_in(const std::vector<BoundingBox<3>> &, const std::vector<Point<3>> &,
                                            const unsigned int, const MPI_Comm);
  template PointsByCell<2> points_in_cell_boxes(const std::vector<std::pair<CellId, BoundingBox<2>>> &,
                                                const std::vector<Point<2>> &, const unsigned int, const MPI_Comm);
  template PointsByCell<3> points_in_cell_boxes(const std::vector<std::pair<CellId, BoundingBox<3>>> &,
                                                const std::vector<Point<3>> &, const unsigned int, const MPI_Comm);
} // namespace valsalva::coupling
