#include <valsalva/fluid/scaled_normal_product.h>

#include <deal.II/base/mpi.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>

#include <Epetra_CrsMatrix.h>

#include <utility>
#include <vector>

namespace valsalva::fluid
{
  using namespace dealii;

  namespace
  {
    /// The nonzero entries (global column, value) of each locally owned row of @p matrix, with
    /// the row's global index.
    std::vector<std::pair<types::global_dof_index, std::vector<std::pair<types::global_dof_index, double>>>>
    owned_rows(const Epetra_CrsMatrix &matrix)
    {
      std::vector<std::pair<types::global_dof_index, std::vector<std::pair<types::global_dof_index, double>>>> rows(
        matrix.NumMyRows());
      for (int row = 0; row < matrix.NumMyRows(); ++row)
        {
          int     n       = 0;
          double *values  = nullptr;
          int    *columns = nullptr;
          matrix.ExtractMyRowView(row, n, values, columns);
          rows[row].first = matrix.RowMap().GID64(row);
          for (int k = 0; k < n; ++k)
            if (values[k] != 0)
              rows[row].second.emplace_back(matrix.ColMap().GID64(columns[k]), values[k]);
        }
      return rows;
    }
  } // namespace

  void scaled_normal_product(const TrilinosWrappers::SparseMatrix &B, const TrilinosWrappers::MPI::Vector &d,
                             const IndexSet &result_rows, TrilinosWrappers::SparseMatrix &result)
  {
    // sum_i d_i b_i b_i^T over the rows b_i of B this rank owns, assembled as finite-element
    // contributions are: each rank writes into the result's rows of the columns its rows touch
    // and compress() sends them to their owners.
    const MPI_Comm comm = B.get_mpi_communicator();
    const auto     rows = owned_rows(B.trilinos_matrix());
    IndexSet       touched(result_rows.size());
    touched.add_indices(result_rows);
    for (const auto &[i, entries] : rows)
      for (const auto &[j, value] : entries)
        touched.add_index(j);
    touched.compress();

    TrilinosWrappers::SparsityPattern pattern(result_rows, result_rows, touched, comm);
    for (const auto r : result_rows)
      pattern.add(r, r);
    for (const auto &[i, entries] : rows)
      for (const auto &[j, b_ij] : entries)
        for (const auto &[k, b_ik] : entries)
          pattern.add(j, k);
    pattern.compress();

    result.clear();
    result.reinit(pattern);
    for (const auto &[i, entries] : rows)
      {
        const double d_i = d(i);
        for (const auto &[j, b_ij] : entries)
          for (const auto &[k, b_ik] : entries)
            result.add(j, k, d_i * b_ij * b_ik);
      }
    result.compress(VectorOperation::add);

    // Rows without a diagonal (pressures no free velocity tests): the mean nonzero diagonal.
    double       diagonal_sum = 0;
    unsigned int n_diagonals  = 0;
    for (const auto r : result_rows)
      if (const double value = result.diag_element(r); value != 0)
        {
          diagonal_sum += value;
          ++n_diagonals;
        }
    n_diagonals       = Utilities::MPI::sum(n_diagonals, comm);
    const double fill = n_diagonals > 0 ? Utilities::MPI::sum(diagonal_sum, comm) / n_diagonals : 1.0;
    for (const auto r : result_rows)
      if (result.diag_element(r) == 0)
        result.set(r, r, fill);
    result.compress(VectorOperation::insert);
  }
} // namespace valsalva::fluid
