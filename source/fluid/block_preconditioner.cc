#include <valsalva/fluid/block_preconditioner.h>

#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_solver.h>
#include <Epetra_MultiVector.h>
#include <Teuchos_ParameterList.hpp>

namespace valsalva::fluid
{
  using namespace dealii;

  std::string to_string(const VelocityBlockMethod method)
  {
    switch (method)
      {
        case VelocityBlockMethod::ilu:
          return "ilu";
        case VelocityBlockMethod::amg:
          return "amg";
        case VelocityBlockMethod::amg_exact_smoother:
          return "amg_lu";
        case VelocityBlockMethod::direct:
          return "direct";
      }
    return "unknown";
  }

  VelocityBlockPreconditioner::VelocityBlockPreconditioner(const VelocityBlockMethod             method,
                                                           const TrilinosWrappers::SparseMatrix &A,
                                                           const std::vector<std::vector<bool>> &constant_modes)
    : method_(method)
  {
    switch (method)
      {
        case VelocityBlockMethod::ilu:
          ilu_ = std::make_unique<TrilinosWrappers::PreconditionILU>();
          // Overlap one layer of rows between the ranks' blocks, as the AMG's smoother does.
          ilu_->initialize(A, TrilinosWrappers::PreconditionILU::AdditionalData(0, 0., 1., 1));
          break;
        case VelocityBlockMethod::amg:
        case VelocityBlockMethod::amg_exact_smoother:
          initialize_amg(A, constant_modes, method == VelocityBlockMethod::amg_exact_smoother);
          break;
        case VelocityBlockMethod::direct:
          control_ = std::make_unique<SolverControl>(1, 0);
          direct_  = std::make_unique<TrilinosWrappers::SolverDirect>(*control_);
          direct_->initialize(A);
          break;
      }
  }

  VelocityBlockPreconditioner::~VelocityBlockPreconditioner() = default;

  std::optional<VelocityBlockMethod> VelocityBlockPreconditioner::more_robust() const
  {
    if (method_ == VelocityBlockMethod::ilu)
      return VelocityBlockMethod::amg;
    if (method_ == VelocityBlockMethod::amg)
      return VelocityBlockMethod::amg_exact_smoother;
    return {};
  }

  void VelocityBlockPreconditioner::vmult(TrilinosWrappers::MPI::Vector       &dst,
                                          const TrilinosWrappers::MPI::Vector &src) const
  {
    if (amg_)
      amg_->vmult(dst, src);
    else if (ilu_)
      ilu_->vmult(dst, src);
    else
      direct_->solve(dst, src);
  }

  void VelocityBlockPreconditioner::initialize_amg(const TrilinosWrappers::SparseMatrix &A,
                                                   const std::vector<std::vector<bool>> &constant_modes,
                                                   const bool                            exact_local_smoother)
  {
    TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.constant_modes        = constant_modes;
    data.elliptic              = true;
    data.higher_order_elements = true;
    // One sweep: 17% less time per step than two at the same iteration counts (step-35 flow;
    // 2D-2 at CFL 6: 17.3 against 16.3 iterations, 17% less time).
    data.smoother_sweeps       = 1;
    data.aggregation_threshold = 0.02;
    // The velocity block is non-symmetric (convection): Chebyshev and Gauss-Seidel smoothers
    // lose robustness once the cell CFL number nears 1 (measured on 2D-2). ML's own "ILU"
    // smoother fails on more than one rank; IFPACK's ILU works, and exact local LU (the
    // robust fallback) converges where ILU(0) does not.
    data.smoother_type = "IFPACK";
    Teuchos::ParameterList list;
    data.set_parameters(list, null_space_, A);
    // Left unset, ML's IFPACK smoother is "Amesos", an exact sparse LU of each rank's block.
    list.set("smoother: ifpack type", std::string(exact_local_smoother ? "Amesos" : "ILU"));
    list.set("smoother: ifpack level-of-fill", 0.0);
    // Overlap one layer of rows between the ranks' blocks (additive Schwarz). Without it the
    // ILU(0) smoother of the 3D demo on 2 ranks stalled in its second step (over 200 GMRES
    // iterations against 42 on one rank), and the fallback to exact local LU made the fluid
    // solve 12 times slower; with it, 2 ranks take the same 42 iterations as one.
    list.set("smoother: ifpack overlap", 1);
    amg_ = std::make_unique<TrilinosWrappers::PreconditionAMG>();
    amg_->initialize(A, list);
  }

  ConstrainedPressureRows::ConstrainedPressureRows(const TrilinosWrappers::SparseMatrix &block,
                                                   const AffineConstraints<double>      &constraints,
                                                   const IndexSet                       &pressure_rows,
                                                   const types::global_dof_index         first_pressure_dof,
                                                   const MPI_Comm                        comm)
    : free(pressure_rows, comm)
    , inverse_diagonal(pressure_rows, comm)
  {
    unsigned int n_constrained = 0;
    for (const auto i : pressure_rows)
      if (constraints.is_constrained(first_pressure_dof + i))
        {
          inverse_diagonal(i) = 1.0 / block.diag_element(i);
          ++n_constrained;
        }
      else
        free(i) = 1.0;
    free.compress(VectorOperation::insert);
    inverse_diagonal.compress(VectorOperation::insert);
    any = Utilities::MPI::sum(n_constrained, comm) > 0;
  }

  void ConstrainedPressureRows::apply(TrilinosWrappers::MPI::Vector &x, const TrilinosWrappers::MPI::Vector &r) const
  {
    if (!any)
      return;
    x.scale(free);
    tmp.reinit(r, true);
    tmp = r;
    tmp.scale(inverse_diagonal);
    x += tmp;
  }

  BlockSchurPreconditioner::BlockSchurPreconditioner(const BlockMatrix                          &system,
                                                     const VelocityBlockPreconditioner          &velocity,
                                                     const TrilinosWrappers::PreconditionJacobi &pressure_mass,
                                                     const TrilinosWrappers::PreconditionAMG    *pressure_laplace,
                                                     const ConstrainedPressureRows              &constrained_pressure,
                                                     const double                                viscosity,
                                                     const double                                mass_factor)
    : system(system)
    , velocity(velocity)
    , pressure_mass(pressure_mass)
    , pressure_laplace(pressure_laplace)
    , constrained_pressure(constrained_pressure)
    , viscosity(viscosity)
    , mass_factor(mass_factor)
  {}

  void BlockSchurPreconditioner::vmult(BlockVector &dst, const BlockVector &src) const
  {
    TrilinosWrappers::MPI::Vector &xp = dst.block(1);
    pressure_mass.vmult(xp, src.block(1));
    xp *= -viscosity;
    if (pressure_laplace != nullptr && mass_factor != 0)
      {
        tmp_p.reinit(src.block(1), true);
        pressure_laplace->vmult(tmp_p, src.block(1));
        xp.add(-mass_factor, tmp_p);
      }
    constrained_pressure.apply(xp, src.block(1));
    tmp_u.reinit(src.block(0), true);
    system.block(0, 1).vmult(tmp_u, xp);
    tmp_u.sadd(-1.0, 1.0, src.block(0));
    velocity.vmult(dst.block(0), tmp_u);
  }
} // namespace valsalva::fluid
