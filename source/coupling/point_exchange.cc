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
    n_owned_   = n_owned;
    n_touched_ = touched.size();
    layouts_.clear();
    for (const unsigned int width : widths)
      {
        // Point l's values are the entries l * width .. l * width + width - 1.
        IndexSet owned(types::global_dof_index(n_global) * width);
        owned.add_range(types::global_dof_index(first_owned) * width,
                        types::global_dof_index(first_owned + n_owned) * width);
        std::vector<types::global_dof_index> entries;
        entries.reserve(touched.size() * width);
        for (const unsigned int l : touched)
          for (unsigned int j = 0; j < width; ++j)
            entries.push_back(types::global_dof_index(l) * width + j);
        IndexSet ghosts(owned.size());
        ghosts.add_indices(entries.begin(), entries.end());

        Layout &layout = layouts_[width];
        layout.partitioner = std::make_shared<const Utilities::MPI::Partitioner>(owned, ghosts, comm);
        layout.local_index.reserve(entries.size());
        for (const types::global_dof_index entry : entries)
          layout.local_index.push_back(layout.partitioner->global_to_local(entry));
      }
  }

  const PointExchange::Layout &PointExchange::layout(const unsigned int width) const
  {
    const auto found = layouts_.find(width);
    Assert(found != layouts_.end(), ExcMessage("PointExchange: width " + std::to_string(width) + " not set up"));
    return found->second;
  }

  std::vector<double> PointExchange::sum_at_owners(const std::vector<double> &touched_values,
                                                   const unsigned int         width) const
  {
    const Layout &l = layout(width);
    AssertDimension(touched_values.size(), l.local_index.size());
    LinearAlgebra::distributed::Vector<double> v(l.partitioner);
    for (std::size_t i = 0; i < touched_values.size(); ++i)
      v.local_element(l.local_index[i]) += touched_values[i];
    v.compress(VectorOperation::add);
    return std::vector<double>(v.begin(), v.begin() + std::size_t(n_owned_) * width);
  }

  std::vector<double> PointExchange::send_to_touching(const std::vector<double> &owned_values,
                                                      const unsigned int         width) const
  {
    const Layout &l = layout(width);
    AssertDimension(owned_values.size(), std::size_t(n_owned_) * width);
    LinearAlgebra::distributed::Vector<double> v(l.partitioner);
    std::copy(owned_values.begin(), owned_values.end(), v.begin());
    v.update_ghost_values();
    std::vector<double> result(l.local_index.size());
    for (std::size_t i = 0; i < result.size(); ++i)
      result[i] = v.local_element(l.local_index[i]);
    return result;
  }
} // namespace valsalva::coupling
