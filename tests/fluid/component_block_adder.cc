// ComponentBlockAdder (the convection's fast path into the velocity block) must give the same
// matrix, to the bit, as deal.II's AffineConstraints::distribute_local_to_global: every entry
// gets the same cell contributions in the same cell order, so the sums are identical. Property
// tested (no recorded value): Q2 velocities in 2d on a mesh with hanging nodes (one corner refined
// twice) and zero Dirichlet values on the whole boundary, a pseudo-random scalar block per cell
// (the same for both components, as the convection is), added once through the adder (with
// the constraints for the cells it does not cover) and once through the constraints alone.
// The largest entry-wise difference must be exactly 0, and both paths must have been used
// (cells with constrained DoFs, and on 2 ranks cells with DoFs of the other rank, are not covered).
#include <valsalva/fluid/component_block_adder.h>

#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <Epetra_CrsMatrix.h>

#include "../tests.h"

using namespace dealii;
using valsalva::testing::out;

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                   comm = MPI_COMM_WORLD;
  constexpr int                    dim  = 2;

  parallel::distributed::Triangulation<dim> mesh(comm);
  GridGenerator::hyper_cube(mesh);
  mesh.refine_global(3);
  for (unsigned int round = 0; round < 2; ++round)
    {
      for (const auto &cell : mesh.active_cell_iterators())
        if (cell->is_locally_owned() && cell->center()[0] < 0.3 && cell->center()[1] < 0.3)
          cell->set_refine_flag();
      mesh.execute_coarsening_and_refinement();
    }
  const FESystem<dim> fe(FE_Q<dim>(2), dim);
  DoFHandler<dim>     dofs(mesh);
  dofs.distribute_dofs(fe);
  DoFRenumbering::component_wise(dofs);
  const IndexSet owned    = dofs.locally_owned_dofs();
  const IndexSet relevant = DoFTools::extract_locally_relevant_dofs(dofs);

  AffineConstraints<double> constraints(relevant);
  DoFTools::make_hanging_node_constraints(dofs, constraints);
  VectorTools::interpolate_boundary_values(dofs, 0, Functions::ZeroFunction<dim>(dim), constraints);
  constraints.close();

  DynamicSparsityPattern dsp(relevant);
  DoFTools::make_sparsity_pattern(dofs, dsp, constraints, false);
  SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant);
  TrilinosWrappers::SparseMatrix through_adder, through_constraints;
  through_adder.reinit(owned, owned, dsp, comm);
  through_constraints.reinit(owned, owned, dsp, comm);

  std::vector<std::vector<unsigned int>> shapes_of_component(dim, std::vector<unsigned int>(fe.base_element(0).n_dofs_per_cell()));
  for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
    shapes_of_component[fe.system_to_component_index(i).first][fe.system_to_component_index(i).second] = i;
  valsalva::fluid::ComponentBlockAdder<dim> adder;
  adder.reinit(dofs, constraints, through_adder, shapes_of_component);

  const unsigned int                   n_scalar = shapes_of_component[0].size();
  FullMatrix<double>                   block(n_scalar, n_scalar);
  std::vector<types::global_dof_index> cell_dofs(fe.n_dofs_per_cell()), component_dofs(n_scalar);
  unsigned int                         n_owned_cells = 0;
  for (const auto &cell : dofs.active_cell_iterators())
    if (cell->is_locally_owned())
      {
        ++n_owned_cells;
        // Not symmetric, with values of several magnitudes, from the cell's position.
        const Point<dim> c = cell->center();
        for (unsigned int a = 0; a < n_scalar; ++a)
          for (unsigned int b = 0; b < n_scalar; ++b)
            block(a, b) = std::sin(1000 * c[0] + 37 * a + 3 * b) * std::exp(10 * c[1] - 0.1 * b);
        cell->get_dof_indices(cell_dofs);
        for (const bool fast : {true, false})
          if (!fast || !adder.add(cell, block, through_adder))
            for (unsigned int k = 0; k < dim; ++k)
              {
                for (unsigned int a = 0; a < n_scalar; ++a)
                  component_dofs[a] = cell_dofs[shapes_of_component[k][a]];
                constraints.distribute_local_to_global(block, component_dofs, fast ? through_adder : through_constraints);
              }
      }
  through_adder.compress(VectorOperation::add);
  through_constraints.compress(VectorOperation::add);

  double largest_difference = 0, largest_entry = 0;
  const Epetra_CrsMatrix &a = through_adder.trilinos_matrix(), &b = through_constraints.trilinos_matrix();
  for (int row = 0; row < a.NumMyRows(); ++row)
    {
      int     n_a, n_b, *columns_a, *columns_b;
      double *values_a, *values_b;
      a.ExtractMyRowView(row, n_a, values_a, columns_a);
      b.ExtractMyRowView(row, n_b, values_b, columns_b);
      AssertThrow(n_a == n_b, ExcInternalError());
      for (int j = 0; j < n_a; ++j)
        {
          AssertThrow(columns_a[j] == columns_b[j], ExcInternalError());
          largest_difference = std::max(largest_difference, std::abs(values_a[j] - values_b[j]));
          largest_entry      = std::max(largest_entry, std::abs(values_b[j]));
        }
    }
  largest_difference          = Utilities::MPI::max(largest_difference, comm);
  largest_entry               = Utilities::MPI::max(largest_entry, comm);
  const unsigned int covered  = Utilities::MPI::sum(adder.n_covered_cells(), comm);
  const unsigned int n_cells  = Utilities::MPI::sum(n_owned_cells, comm);
  out() << "largest |entry|: " << (largest_entry > 1 ? "above 1" : "at most 1") << std::endl;
  out() << "largest difference between the two matrices: " << largest_difference << std::endl;
  out() << "both paths used (some but not all cells covered): " << (covered > 0 && covered < n_cells ? "yes" : "no")
        << std::endl;
}
