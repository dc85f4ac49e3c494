#pragma once
// Helpers for tests of Lagrangian parts: a rigid translation as a displacement vector, and the
// total (summed) nodal force of a part.
#include <valsalva/structure/part.h>

#include <deal.II/base/tensor.h>

#include <vector>

namespace valsalva::testing
{
  /// The sum over the part's locally owned DoFs of each component of @p f.
  template <int dim>
  dealii::Tensor<1, dim> total_force(const structure::Part<dim> &part, const dealii::TrilinosWrappers::MPI::Vector &f)
  {
    dealii::Tensor<1, dim>                       sum;
    std::vector<dealii::types::global_dof_index> dofs(part.fe().n_dofs_per_cell());
    std::vector<bool>                            seen(part.n_dofs(), false);
    for (const auto &cell : part.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(dofs);
          for (unsigned int i = 0; i < dofs.size(); ++i)
            if (part.locally_owned_dofs().is_element(dofs[i]) && !seen[dofs[i]])
              {
                seen[dofs[i]] = true;
                sum[part.fe().system_to_component_index(i).first] += f[dofs[i]];
              }
        }
    return sum;
  }

  /// The displacement d = a at every node.
  template <int dim>
  dealii::TrilinosWrappers::MPI::Vector rigid_translation(const structure::Part<dim> &part, const dealii::Tensor<1, dim> &a)
  {
    auto                                         d = part.make_vector();
    std::vector<dealii::types::global_dof_index> dofs(part.fe().n_dofs_per_cell());
    for (const auto &cell : part.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(dofs);
          for (unsigned int i = 0; i < dofs.size(); ++i)
            if (part.locally_owned_dofs().is_element(dofs[i]))
              d[dofs[i]] = a[part.fe().system_to_component_index(i).first];
        }
    d.compress(dealii::VectorOperation::insert);
    return d;
  }
} // namespace valsalva::testing
