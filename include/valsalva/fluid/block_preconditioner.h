#pragma once
/**
 * The block-triangular preconditioner of the Taylor-Hood systems NavierStokes solves with GMRES:
 * an approximate inverse of the velocity block (VelocityBlockPreconditioner), the exact inverse
 * of the pressure rows the constraints take out (ConstrainedPressureRows), and the two combined
 * with the Cahouet-Chabard Schur complement approximation (BlockSchurPreconditioner).
 */
#include <deal.II/base/subscriptor.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_block_sparse_matrix.h>
#include <deal.II/lac/trilinos_parallel_block_vector.h>
#include <deal.II/lac/trilinos_precondition.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

class Epetra_MultiVector;

namespace dealii
{
  class SolverControl;
  namespace TrilinosWrappers
  {
    class SolverDirect;
  }
} // namespace dealii

namespace valsalva::fluid
{
  using BlockVector = dealii::TrilinosWrappers::MPI::BlockVector;
  using BlockMatrix = dealii::TrilinosWrappers::BlockSparseMatrix;

  /// How the block preconditioner inverts the velocity block, from the cheapest to the most robust
  /// iterative method, then the exact one.
  enum class VelocityBlockMethod
  {
    ilu,                ///< one ILU(0) sweep
    amg,                ///< one AMG V-cycle, ILU(0) smoothing
    amg_exact_smoother, ///< one AMG V-cycle, exact LU of each rank's block as smoother
    direct              ///< sparse LU of the whole block
  };
  std::string to_string(VelocityBlockMethod method);

  /**
   * The approximate inverse of the velocity block A: one ILU(0) sweep (cheap; enough while the
   * mass term of a time step dominates A), one AMG V-cycle (scalable as viscosity takes over),
   * or a sparse LU factorisation (exact; for steady 2d problems, where grad-div stabilisation
   * makes A hard for AMG).
   */
  class VelocityBlockPreconditioner
  {
  public:
    /// @p constant_modes: per velocity component, which of the block's owned rows are its DoFs
    /// (AMG only).
    VelocityBlockPreconditioner(const VelocityBlockMethod method, const dealii::TrilinosWrappers::SparseMatrix &A,
                                const std::vector<std::vector<bool>> &constant_modes);
    ~VelocityBlockPreconditioner();

    VelocityBlockMethod method() const { return method_; }

    /// The next more robust iterative method, if there is one (ILU -> AMG -> AMG with exact
    /// local smoothing).
    std::optional<VelocityBlockMethod> more_robust() const;

    void vmult(dealii::TrilinosWrappers::MPI::Vector &dst, const dealii::TrilinosWrappers::MPI::Vector &src) const;

  private:
    /// @p exact_local_smoother: smooth with an exact LU of each rank's block instead of ILU(0);
    /// several times slower per cycle, but robust at cell CFL numbers well above 1.
    void initialize_amg(const dealii::TrilinosWrappers::SparseMatrix &A,
                        const std::vector<std::vector<bool>> &constant_modes, const bool exact_local_smoother);

    VelocityBlockMethod                                        method_;
    std::unique_ptr<Epetra_MultiVector>                        null_space_; // ML keeps a view of it
    std::unique_ptr<dealii::TrilinosWrappers::PreconditionAMG> amg_;
    std::unique_ptr<dealii::TrilinosWrappers::PreconditionILU> ilu_;
    std::unique_ptr<dealii::SolverControl>                     control_;
    std::unique_ptr<dealii::TrilinosWrappers::SolverDirect>    direct_;
  };

  /**
   * The pressure rows that the constraints (hanging nodes, pressure values) take out of the
   * system: each holds only its diagonal entry A_ii, so their exact inverse is r_i / A_ii.
   * The Schur approximation would scale them by the unrelated diagonals of M_p and L_p
   * instead, one stray eigenvalue per hanging pressure node: on 2D-2 with one refined box
   * GMRES took 34-40 iterations per step against 5-7 on the uniform mesh.
   */
  struct ConstrainedPressureRows
  {
    ConstrainedPressureRows(const dealii::TrilinosWrappers::SparseMatrix &block,
                            const dealii::AffineConstraints<double> &constraints, const dealii::IndexSet &pressure_rows,
                            const dealii::types::global_dof_index first_pressure_dof, const MPI_Comm comm);

    /// x_i = r_i / A_ii on the constrained rows, x unchanged on the others.
    void apply(dealii::TrilinosWrappers::MPI::Vector &x, const dealii::TrilinosWrappers::MPI::Vector &r) const;

    dealii::TrilinosWrappers::MPI::Vector         free;             ///< 1 on free rows, 0 on constrained ones
    dealii::TrilinosWrappers::MPI::Vector         inverse_diagonal; ///< 1 / A_ii on constrained rows, else 0
    bool                                          any = false;
    mutable dealii::TrilinosWrappers::MPI::Vector tmp;
  };

  /**
   * P^{-1} for P = [A B^T; 0 -S]: x_p = -S^{-1} r_p, x_u = A^{-1} (r_u - B^T x_p), with
   * S^{-1} ~ viscosity M_p^{-1} + mass_factor L_p^{-1} (Cahouet-Chabard) on the free
   * pressure rows and the exact inverse on the constrained ones.
   */
  class BlockSchurPreconditioner : public dealii::Subscriptor
  {
  public:
    BlockSchurPreconditioner(const BlockMatrix                                  &system,
                             const VelocityBlockPreconditioner                  &velocity,
                             const dealii::TrilinosWrappers::PreconditionJacobi &pressure_mass,
                             const dealii::TrilinosWrappers::PreconditionAMG    *pressure_laplace,
                             const ConstrainedPressureRows                      &constrained_pressure,
                             const double                                        viscosity,
                             const double                                        mass_factor);

    void vmult(BlockVector &dst, const BlockVector &src) const;

  private:
    const BlockMatrix                                  &system;
    const VelocityBlockPreconditioner                  &velocity;
    const dealii::TrilinosWrappers::PreconditionJacobi &pressure_mass;
    const dealii::TrilinosWrappers::PreconditionAMG    *pressure_laplace;
    const ConstrainedPressureRows                      &constrained_pressure;
    const double                                        viscosity, mass_factor;
    mutable dealii::TrilinosWrappers::MPI::Vector       tmp_u, tmp_p;
  };
} // namespace valsalva::fluid
