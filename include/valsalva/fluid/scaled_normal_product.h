#pragma once

#include <deal.II/base/index_set.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

namespace valsalva::fluid
{
  /**
   * result = B^T diag(d) B for a distributed matrix B (its rows split as d is) and a vector d:
   * the algebraic pressure Laplacian B D^{-1} B^T of the Schur complement's preconditioner, B^T
   * the gradient block and d = 1 / D the inverse lumped velocity mass. The result's rows are
   * B's columns, split as @p result_rows. Each of those rows without a nonzero diagonal entry
   * (a pressure no free velocity tests) gets the mean of the nonzero diagonals, so that AMG can
   * smooth it at the matrix's scale.
   *
   * Assembled as a sum of outer products of B's rows, not by a library's matrix-matrix product:
   * deal.II 9.4.1's Tmmult (through ML) wrote past a heap block for some partitions of the 3D
   * root's mesh on 2 ranks (valgrind: Epetra_CrsMatrix::Allocate; "corrupted size vs.
   * prev_size" at the first step) and gave uninitialised entries in
   * tests/fluid/scaled_normal_product on 2 ranks; EpetraExt's transposed product gave wrong
   * sums there.
   */
  void scaled_normal_product(const dealii::TrilinosWrappers::SparseMatrix &B,
                             const dealii::TrilinosWrappers::MPI::Vector  &d,
                             const dealii::IndexSet                       &result_rows,
                             dealii::TrilinosWrappers::SparseMatrix       &result);
} // namespace valsalva::fluid
