// scaled_normal_product (the algebraic pressure Laplacian B^T diag(d) B) against the same
// product computed densely from its definition on every rank. Property tested, no recorded
// value: a 40 x 12 matrix B whose entries and pattern follow a formula (a band, long-range
// entries that cross ranks, empty rows as the constrained velocities leave them, column 11
// never used) and d_i = 1 + (i mod 3). On 2 ranks rows and columns are split unevenly and in
// opposite proportions (rows 30 : 10, columns 4 : 8), so that the product's rows on each rank
// need entries of the other's. Every entry must match the dense product to 1e-13 relative, and
// the row of the unused column (a pressure no free velocity tests) must hold only a diagonal
// equal to the mean of the other diagonals. deal.II 9.4.1's Tmmult, which this replaces,
// overran a heap block for some partitions of the 3D root on 2 ranks, and here on 2 ranks it
// returned uninitialised values in row 10.
#include <valsalva/fluid/scaled_normal_product.h>

#include <deal.II/lac/trilinos_sparsity_pattern.h>

#include "../tests.h"

using namespace dealii;
using valsalva::testing::out;

namespace
{
  constexpr unsigned int n_rows = 40, n_columns = 12;

  double entry(const unsigned int i, const unsigned int j)
  {
    if (i % 9 == 4 || j == n_columns - 1)
      return 0;
    const bool band       = (i * n_columns / n_rows + 2 >= j) && (j + 2 >= i * n_columns / n_rows);
    const bool long_range = (i * 7 + j * 5) % 13 == 0;
    return band || long_range ? (1.0 + (i * 3 + j) % 5) * ((i + j) % 2 ? -1 : 1) : 0;
  }

  double weight(const unsigned int i)
  {
    return 1.0 + i % 3;
  }

  IndexSet split(const unsigned int size, const unsigned int first_share, const MPI_Comm comm)
  {
    const unsigned int rank = Utilities::MPI::this_mpi_process(comm), ranks = Utilities::MPI::n_mpi_processes(comm);
    IndexSet           owned(size);
    if (ranks == 1)
      owned.add_range(0, size);
    else if (rank == 0)
      owned.add_range(0, first_share);
    else if (rank == 1)
      owned.add_range(first_share, size);
    owned.compress();
    return owned;
  }
} // namespace

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                   comm    = MPI_COMM_WORLD;
  const IndexSet                   rows    = split(n_rows, 30, comm);
  const IndexSet                   columns = split(n_columns, 4, comm);

  TrilinosWrappers::SparsityPattern pattern(rows, columns, comm);
  for (const auto i : rows)
    for (unsigned int j = 0; j < n_columns; ++j)
      if (entry(i, j) != 0)
        pattern.add(i, j);
  pattern.compress();
  TrilinosWrappers::SparseMatrix B(pattern);
  TrilinosWrappers::MPI::Vector  d(rows, comm);
  for (const auto i : rows)
    {
      d(i) = weight(i);
      for (unsigned int j = 0; j < n_columns; ++j)
        if (entry(i, j) != 0)
          B.set(i, j, entry(i, j));
    }
  B.compress(VectorOperation::insert);
  d.compress(VectorOperation::insert);

  TrilinosWrappers::SparseMatrix product;
  valsalva::fluid::scaled_normal_product(B, d, columns, product);

  // The dense product from the definition, P_jk = sum_i B_ij d_i B_ik.
  FullMatrix<double> dense(n_columns, n_columns);
  for (unsigned int i = 0; i < n_rows; ++i)
    for (unsigned int j = 0; j < n_columns; ++j)
      for (unsigned int k = 0; k < n_columns; ++k)
        dense(j, k) += entry(i, j) * weight(i) * entry(i, k);
  double diagonal_sum = 0;
  for (unsigned int j = 0; j < n_columns; ++j)
    diagonal_sum += dense(j, j);
  const double mean_diagonal = diagonal_sum / (n_columns - 1); // column 11's diagonal is 0

  double largest = 0, worst = 0;
  for (unsigned int j = 0; j < n_columns - 1; ++j)
    for (unsigned int k = 0; k < n_columns; ++k)
      largest = std::max(largest, std::abs(dense(j, k)));
  bool unused_row_is_the_mean = true, unused_row_has_entries = false;
  for (const auto j : columns)
    for (unsigned int k = 0; k < n_columns; ++k)
      {
        const double value = product.el(j, k);
        if (j == n_columns - 1)
          {
            if (k == j)
              unused_row_is_the_mean = std::abs(value - mean_diagonal) <= 1e-13 * mean_diagonal;
            else
              unused_row_has_entries = unused_row_has_entries || value != 0;
          }
        else
          worst = std::max(worst, std::abs(value - dense(j, k)));
      }
  worst                  = Utilities::MPI::max(worst, comm);
  unused_row_is_the_mean = Utilities::MPI::min(unused_row_is_the_mean ? 1 : 0, comm) == 1;
  unused_row_has_entries = Utilities::MPI::max(unused_row_has_entries ? 1 : 0, comm) == 1;

  out() << "largest difference from the dense product / its largest entry in [0, 1e-13]: "
        << (worst <= 1e-13 * largest ? "yes" : "no") << std::endl;
  out() << "row of the unused column: its diagonal is the mean diagonal: " << (unused_row_is_the_mean ? "yes" : "no")
        << std::endl;
  out() << "row of the unused column: no other entries: " << (unused_row_has_entries ? "no" : "yes") << std::endl;
  out() << "the product is " << product.m() << " x " << product.n() << std::endl;
}
