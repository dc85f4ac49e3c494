// PointExchange, which sums per-point values over the ranks that touch each point and sends
// the sums back, on 1 and 2 ranks. 23 points, owned in contiguous blocks; rank r touches point l
// when (l + r) is odd or l is a multiple of 3 (so some points are touched by one rank, some by
// both, some by none), and contributes (r + 1) (100 l + j) to component j of width 3.
// Expected values, from that rule: the sum at the owner is sum over the touching ranks r of
// (r + 1) (100 l + j), 0 for a point nobody touches; sending the sums back gives every touching
// rank the same numbers. Exact in floating point (small integers), so compared with ==.
#include <valsalva/coupling/point_exchange.h>

#include "../tests.h"

using namespace valsalva::coupling;
using valsalva::testing::out;

namespace
{
  bool touches(const unsigned int rank, const unsigned int l)
  {
    return (l + rank) % 2 == 1 || l % 3 == 0;
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm     comm  = MPI_COMM_WORLD;
  const unsigned int rank  = dealii::Utilities::MPI::this_mpi_process(comm);
  const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
  const unsigned int n = 23, width = 3;
  const unsigned int first = rank * n / ranks, n_owned = (rank + 1) * n / ranks - first;

  std::vector<unsigned int> touched;
  for (unsigned int l = 0; l < n; ++l)
    if (touches(rank, l))
      touched.push_back(l);
  PointExchange exchange;
  exchange.reinit(n, first, n_owned, touched, {1, width}, comm);

  std::vector<double> contributions;
  for (const unsigned int l : touched)
    for (unsigned int j = 0; j < width; ++j)
      contributions.push_back((rank + 1.0) * (100.0 * l + j));
  auto expected_sum = [&](const unsigned int l, const unsigned int j) {
    double sum = 0;
    for (unsigned int r = 0; r < ranks; ++r)
      if (touches(r, l))
        sum += (r + 1.0) * (100.0 * l + j);
    return sum;
  };

  const std::vector<double> owned = exchange.sum_at_owners(contributions, width);
  bool                      owners_exact = owned.size() == n_owned * width;
  for (unsigned int k = 0; k < n_owned && owners_exact; ++k)
    for (unsigned int j = 0; j < width; ++j)
      owners_exact = owners_exact && owned[k * width + j] == expected_sum(first + k, j);

  const std::vector<double> back = exchange.send_to_touching(owned, width);
  bool                      back_exact = back.size() == touched.size() * width;
  for (unsigned int k = 0; k < touched.size() && back_exact; ++k)
    for (unsigned int j = 0; j < width; ++j)
      back_exact = back_exact && back[k * width + j] == expected_sum(touched[k], j);

  // Width 1 alongside: the counts of touching ranks.
  const std::vector<double> counts = exchange.sum_at_owners(std::vector<double>(touched.size(), 1.0), 1);
  bool                      counts_exact = true;
  for (unsigned int k = 0; k < n_owned; ++k)
    {
      unsigned int expected = 0;
      for (unsigned int r = 0; r < ranks; ++r)
        expected += touches(r, first + k);
      counts_exact = counts_exact && counts[k] == expected;
    }

  // Every rank's verdict (collective, so called in the same order on every rank).
  auto on_every_rank = [&](const bool b) { return dealii::Utilities::MPI::min(b ? 1u : 0u, comm) == 1 ? "yes" : "no"; };
  const std::string sums = on_every_rank(owners_exact), sent = on_every_rank(back_exact),
                    count = on_every_rank(counts_exact);
  out() << "sums at the owners exact: " << sums << "\n"
        << "sums sent back to every touching rank exact: " << sent << "\n"
        << "touching-rank counts exact: " << count << "\n";
}
