#include <valsalva/coupling/point_exchange.h>

#include <deal.II/base/index_set.h>
#include <deal.II/lac/la_parallel_vector.h>

namespace valsalva::coupling
{
  using namespace dealii;

  void PointExchange::reinit(const unsigned int n_global, const unsigned int first_owned, const unsigned int n_owned,
                             const std::vector<unsigned int> &touched, const std::vector<unsigned int> &widths,
                             const MPI_Comm comm)
  {
    n_global_    = n_global;
    first_owned_ = first_owned;
    n_owned_     = n_owned;
    touched_     = touched;
    comm_        = comm;
    partitioners_.clear();
    for (const unsigned int width : widths)
      {
        // Point l's values are the entries l * width .. l * width + width - 1.
        IndexSet owned(types::global_dof_index(n_global_) * width);
        owned.add_range(types::global_dof_index(first_owned_) * width,
                        types::global_dof_index(first_owned_ + n_owned_) * width);
        IndexSet ghosts(owned.size());
        std::vector<types::global_dof_index> entries;
        entries.reserve(touched_.size() * width);
        for (const unsigned int l : touched_)
          for (unsigned int j = 0; j < width; ++j)
            entries.push_back(types::global_dof_index(l) * width + j);
        ghosts.add_indices(entries.begin(), entries.end());
        partitioners_[width] = std::make_shared<const Utilities::MPI::Partitioner>(owned, ghosts, comm_);
      }
  }

  const std::shared_ptr<const Utilities::MPI::Partitioner> &PointExchange::partitioner(const unsigned int width) const
  {
    const auto found = partitioners_.find(width);
    Assert(found != partitioners_.end(), ExcMessage("PointExchange: width " + std::to_string(width) + " not set up"));
    return found->second;
  }

  std::vector<double> PointExchange::sum_at_owners(const std::vector<double> &touched_values,
                                                   const unsigned int         width) const
  {
    AssertDimension(touched_values.size(), touched_.size() * width);
    const auto                                &p = *partitioner(width);
    LinearAlgebra::distributed::Vector<double> v(partitioner(width));
    for (unsigned int k = 0; k < touched_.size(); ++k)
      for (unsigned int j = 0; j < width; ++j)
        v.local_element(p.global_to_local(types::global_dof_index(touched_[k]) * width + j)) +=
          touched_values[k * width + j];
    v.compress(VectorOperation::add);
    return std::vector<double>(v.begin(), v.begin() + std::size_t(n_owned_) * width);
  }

  std::vector<double> PointExchange::send_to_touching(const std::vector<double> &owned_values,
                                                      const unsigned int         width) const
  {
    AssertDimension(owned_values.size(), std::size_t(n_owned_) * width);
    const auto                                &p = *partitioner(width);
    LinearAlgebra::distributed::Vector<double> v(partitioner(width));
    std::copy(owned_values.begin(), owned_values.end(), v.begin());
    v.update_ghost_values();
    std::vector<double> result(touched_.size() * width);
    for (unsigned int k = 0; k < touched_.size(); ++k)
      for (unsigned int j = 0; j < width; ++j)
        result[k * width + j] = v.local_element(p.global_to_local(types::global_dof_index(touched_[k]) * width + j));
    return result;
  }
} // namespace valsalva::coupling
