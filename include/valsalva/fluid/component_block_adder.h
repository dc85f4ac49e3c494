#pragma once

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <vector>

namespace valsalva::fluid
{
  /**
   * Adds a cell's scalar block (the convection, the same for every velocity component) into the
   * velocity block of the system matrix at storage positions found once per mesh. Trilinos's own
   * add searches every entry's column in its row (a hash lookup and a binary search): 15% of a
   * step-35 time step. Cells with a constrained velocity DoF, or one another rank owns, are not
   * covered: they go through the constraints as before. Entries get the same contributions in
   * the same order either way, so the matrix is the same to the bit.
   */
  template <int dim>
  class ComponentBlockAdder
  {
  public:
    /// Positions for @p matrix (the velocity block, storage-optimised, as after compress());
    /// @p shapes_of_component[c][a]: the cell-local index of component c's scalar shape a.
    void reinit(const dealii::DoFHandler<dim> &dof_handler, const dealii::AffineConstraints<double> &constraints,
                const dealii::TrilinosWrappers::SparseMatrix            &matrix,
                const std::vector<std::vector<unsigned int>> &shapes_of_component);

    void clear();

    /// Adds @p scalar_block to each component's rows and columns of @p cell; false (and nothing
    /// added) if the cell is not covered.
    bool add(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
             const dealii::FullMatrix<double> &scalar_block, dealii::TrilinosWrappers::SparseMatrix &matrix) const;

    /// How many of this rank's cells are covered.
    unsigned int n_covered_cells() const;

  private:
    unsigned int              n_scalar_ = 0;
    std::vector<int>          first_position_; ///< per active cell index: into positions_, or -1
    std::vector<unsigned int> positions_;      ///< per covered cell: dim x n_scalar^2 value positions
  };
} // namespace valsalva::fluid
