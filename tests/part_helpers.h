#pragma once
// Helpers for tests of Lagrangian parts: the small test square with a neo-Hookean material,
// fields given by expressions or a rigid translation as nodal vectors, and the total (summed)
// nodal force of a part.
#include <valsalva/base/units.h>
#include <valsalva/structure/materials.h>
#include <valsalva/structure/part.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/tensor.h>
#include <deal.II/numerics/vector_tools.h>

#include <memory>
#include <string>
#include <vector>

namespace valsalva::testing
{
  /// The unit square in 4 x 4 Q2 cells (area 1): Q2 reproduces the quadratic fields the
  /// structure tests prescribe, so their expected values are exact to round-off.
  inline std::unique_ptr<structure::Part<2>> unit_square_q2()
  {
    return std::make_unique<structure::Part<2>>(
      "square", structure::PartDiscretisation::generated("Q2", "subdivided_hyper_rectangle", "4, 4 : 0, 0 : 1, 1 : false"),
      MPI_COMM_WORLD);
  }

  /// Material id 0: neo-Hookean with c = 10 kPa and the Kelvin-Voigt @p viscosity (P).
  inline structure::MaterialMap neo_hookean_10_kPa(const double viscosity = 0)
  {
    structure::MaterialMap materials;
    structure::Material    m;
    m.isochoric = std::make_unique<structure::IsochoricNeoHookean>(10 * units::kPa);
    m.viscosity = viscosity;
    materials.emplace(0, std::move(m));
    return materials;
  }

  /// The nodal vector of the field @p expressions ("f_x; f_y" in x, y) on a 2D part.
  inline dealii::TrilinosWrappers::MPI::Vector interpolated(const structure::Part<2> &part, const std::string &expressions)
  {
    dealii::FunctionParser<2> f(2);
    f.initialize("x, y", expressions, {});
    auto v = part.make_vector();
    dealii::VectorTools::interpolate(part.mapping(), part.dof_handler(), f, v);
    return v;
  }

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
