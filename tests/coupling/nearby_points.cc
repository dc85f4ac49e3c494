// gather_points_in and cover_in_tree_order, on 1 and 2 ranks: each rank asks for the points
// within a reach of its own cells of a distributed mesh of the unit square (refined 3 times,
// one corner twice more, so the cells have three sizes), among 300 points scattered over
// [-0.2, 1.2]^2 by a fixed linear congruential sequence and owned in contiguous blocks.
// Expected, by the functions' definitions (checked by brute force over all points, which the
// test itself can list): the cover holds every cell's grown box and has at most 8 boxes;
// every point in some grown cell box arrives, with its global number and exact coordinates;
// every point that arrives lies in the cover; first_and_total gives the block start and 300.
// And the point of it all: on more than one rank a rank receives fewer points than lie within
// the reach of the whole square (on one rank, no more).
#include <valsalva/coupling/nearby_points.h>

#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_generator.h>

#include "../tests.h"

using namespace dealii;
using namespace valsalva::coupling;
using valsalva::testing::out;

namespace
{
  std::vector<Point<2>> scattered_points(const unsigned int n)
  {
    std::vector<Point<2>> points;
    unsigned long         state = 12345;
    auto                  next  = [&state]() {
      state = (1103515245ul * state + 12345ul) % 2147483648ul;
      return double(state) / 2147483648.0;
    };
    for (unsigned int i = 0; i < n; ++i)
      {
        const double x = -0.2 + 1.4 * next();
        points.emplace_back(x, -0.2 + 1.4 * next());
      }
    return points;
  }

  bool inside(const std::vector<BoundingBox<2>> &boxes, const Point<2> &p)
  {
    for (const auto &box : boxes)
      if (box.point_inside(p))
        return true;
    return false;
  }
} // namespace

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                   comm  = MPI_COMM_WORLD;
  const unsigned int               rank  = Utilities::MPI::this_mpi_process(comm);
  const unsigned int               ranks = Utilities::MPI::n_mpi_processes(comm);

  parallel::distributed::Triangulation<2> mesh(comm);
  GridGenerator::hyper_cube(mesh);
  mesh.refine_global(3);
  for (unsigned int round = 0; round < 2; ++round)
    {
      for (const auto &cell : mesh.active_cell_iterators())
        if (cell->is_locally_owned() && cell->center()[0] < 0.25 && cell->center()[1] < 0.25)
          cell->set_refine_flag();
      mesh.execute_coarsening_and_refinement();
    }

  const double                                  reach = 0.07;
  std::vector<std::pair<CellId, BoundingBox<2>>> cell_boxes;
  for (const auto &cell : mesh.active_cell_iterators())
    if (cell->is_locally_owned())
      {
        auto box = cell->bounding_box();
        box.extend(reach);
        cell_boxes.emplace_back(cell->id(), box);
      }
  const unsigned int max_boxes = 8;
  const auto         cover     = cover_in_tree_order(cell_boxes, max_boxes);
  bool               cover_ok  = cover.size() <= max_boxes;
  for (const auto &[id, box] : cell_boxes)
    cover_ok = cover_ok && inside(cover, box.get_boundary_points().first) && inside(cover, box.get_boundary_points().second);

  const unsigned int n = 300, first = rank * n / ranks, n_owned = (rank + 1) * n / ranks - first;
  const auto         all = scattered_points(n);
  const auto [first_reported, total] = first_and_total(n_owned, comm);
  const bool numbering_ok            = first_reported == first && total == n;

  const std::vector<Point<2>> owned(all.begin() + first, all.begin() + first + n_owned);
  const NearbyPoints<2>       nearby = gather_points_in(cover, owned, first, comm);

  bool sorted_and_exact = std::is_sorted(nearby.ids.begin(), nearby.ids.end()) &&
                          nearby.ids.size() == nearby.positions.size();
  for (unsigned int k = 0; k < nearby.ids.size() && sorted_and_exact; ++k)
    sorted_and_exact = nearby.ids[k] < n && nearby.positions[k] == all[nearby.ids[k]];
  bool all_near_arrive = true, only_covered = true;
  for (unsigned int l = 0; l < n; ++l)
    {
      const bool arrived = std::binary_search(nearby.ids.begin(), nearby.ids.end(), l);
      bool       near    = false;
      for (const auto &[id, box] : cell_boxes)
        near = near || box.point_inside(all[l]);
      all_near_arrive = all_near_arrive && (!near || arrived);
      only_covered    = only_covered && (!arrived || inside(cover, all[l]));
    }

  unsigned int near_square = 0;
  for (const auto &p : all)
    near_square += p[0] > -reach && p[0] < 1 + reach && p[1] > -reach && p[1] < 1 + reach;
  const bool local = ranks == 1 ? nearby.ids.size() <= near_square : nearby.ids.size() < near_square;

  auto on_every_rank = [&](const bool b) { return Utilities::MPI::min(b ? 1u : 0u, comm) == 1 ? "yes" : "no"; };
  const std::string c = on_every_rank(cover_ok), num = on_every_rank(numbering_ok), s = on_every_rank(sorted_and_exact),
                    a = on_every_rank(all_near_arrive), o = on_every_rank(only_covered), loc = on_every_rank(local);
  out() << "cover holds every grown cell box, at most " << max_boxes << " boxes: " << c << "\n"
        << "first point and total count: " << num << "\n"
        << "arrivals sorted, numbered and exact: " << s << "\n"
        << "every point near a cell arrives: " << a << "\n"
        << "only points in the cover arrive: " << o << "\n"
        << "a rank receives only the points near its own cells: " << loc << "\n";
}
