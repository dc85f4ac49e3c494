#pragma once
/**
 * Sums over the ranks of per-point values that each rank computes only for the Lagrangian
 * points its own fluid cells touch: the moments of the kernel, the interpolated velocities.
 * A point's sum is formed at its owner (the rank whose Lagrangian elements hold it; the points
 * are numbered rank by rank, so each rank owns a contiguous range) and, where asked, sent back
 * to the ranks that touch it. The messages go only between ranks that share points, so the
 * cost grows with the points near a rank, not with all points of the part (as an all-reduce
 * over every point would).
 */
#include <deal.II/base/mpi.h>
#include <deal.II/base/partitioner.h>
#include <deal.II/base/tensor.h>

#include <map>
#include <memory>
#include <vector>

namespace valsalva::coupling
{
  /// Per-point vectors (Points or Tensor<1, dim>) as dim doubles each, as the exchange sends them.
  template <int dim, typename PointVector>
  std::vector<double> flatten(const std::vector<PointVector> &values)
  {
    std::vector<double> flat(values.size() * dim);
    for (std::size_t k = 0; k < values.size(); ++k)
      for (unsigned int d = 0; d < dim; ++d)
        flat[k * dim + d] = values[k][d];
    return flat;
  }

  /// The inverse of flatten() into @p values, which has one entry per dim doubles of @p flat.
  template <int dim, typename PointVector>
  void unflatten(const std::vector<double> &flat, std::vector<PointVector> &values)
  {
    for (std::size_t k = 0; k < values.size(); ++k)
      for (unsigned int d = 0; d < dim; ++d)
        values[k][d] = flat[k * dim + d];
  }

  class PointExchange
  {
  public:
    /// @p touched: the global indices of the points this rank touches, sorted and unique;
    /// @p widths: the numbers of values per point that will be exchanged.
    void reinit(const unsigned int n_global, const unsigned int first_owned, const unsigned int n_owned,
                const std::vector<unsigned int> &touched, const std::vector<unsigned int> &widths, const MPI_Comm comm);

    /// @p touched_values: @p width values per touched point. Returns the sums over all ranks,
    /// @p width per owned point.
    std::vector<double> sum_at_owners(const std::vector<double> &touched_values, const unsigned int width) const;

    /// @p owned_values: @p width values per owned point. Returns them for the touched points.
    std::vector<double> send_to_touching(const std::vector<double> &owned_values, const unsigned int width) const;

    unsigned int n_owned() const { return n_owned_; }
    unsigned int n_touched() const { return n_touched_; }

  private:
    /// The vector layout for one width (values per point) and where each touched point's values
    /// sit in it: entry k * width + j of a touched-point list is local element local_index[k * width + j].
    struct Layout
    {
      std::shared_ptr<const dealii::Utilities::MPI::Partitioner> partitioner;
      std::vector<unsigned int>                                  local_index;
    };
    const Layout &layout(const unsigned int width) const;

    unsigned int                     n_owned_ = 0, n_touched_ = 0;
    std::map<unsigned int, Layout> layouts_;
  };
} // namespace valsalva::coupling
