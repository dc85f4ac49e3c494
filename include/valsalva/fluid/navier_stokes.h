#pragma once
/**
 * Incompressible Navier-Stokes (or Stokes) flow of a Newtonian fluid on a distributed, adaptively
 * refined hex mesh, discretised with Taylor-Hood elements Q(k+1)/Q(k):
 *
 *   rho (du/dt + (u.grad)u) - mu laplace u + grad p = f,   div u = 0,
 *
 * in CGS units. The convective term is written in skew-symmetric form,
 * (w.grad)u + (div w) u / 2, so that the discrete convection does no work.
 * Unsteady flow: BDF2 (BDF1 on the first step) with the convecting velocity extrapolated,
 * w = 2 u^n - u^{n-1}, which gives one linear Oseen system per step. Steady flow: Newton or
 * Picard iteration. Every linear system is solved by GMRES with a block-triangular
 * preconditioner: one AMG cycle for the velocity block and the Cahouet-Chabard approximation
 * S^{-1} = (mu + gamma) M_p^{-1} + (alpha rho / dt) L_p^{-1} of the Schur complement, so that
 * iteration counts stay bounded as h and dt shrink.
 */
#include <valsalva/fluid/block_preconditioner.h>
#include <valsalva/fluid/boundary_conditions.h>
#include <valsalva/fluid/cell_geometry.h>
#include <valsalva/fluid/cell_terms.h>
#include <valsalva/fluid/component_block_adder.h>
#include <valsalva/fluid/excluded_region.h>
#include <valsalva/fluid/matrix_values.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_block_sparse_matrix.h>
#include <deal.II/lac/trilinos_parallel_block_vector.h>
#include <deal.II/lac/trilinos_precondition.h>

#include <map>
#include <functional>
#include <memory>

namespace valsalva::fluid
{
  struct FluidParameters
  {
    bool         stokes          = false; ///< Model = stokes: no convection
    double       density         = 1.0;   ///< g/cm^3
    double       viscosity       = 0.04;  ///< poise
    unsigned int velocity_degree = 2;
    double       grad_div        = 0.0;   ///< grad-div stabilisation gamma, poise
    std::string  initial_velocity;        ///< expression, cm/s
    std::string  body_force;              ///< expression, dyn/cm^3
    ExcludedRegionParameters excluded_region;

    double       linear_tolerance       = 1e-8; ///< relative to the right-hand side
    unsigned int linear_max_iterations  = 1000;
    unsigned int preconditioner_refresh = 100; ///< unsteady: rebuild AMG at the latest every this many steps
    unsigned int rebuild_cost_iterations = 40; ///< ... or once the excess GMRES iterations add up to this
    std::string  velocity_solver        = "automatic"; ///< automatic | amg | ilu | direct
    double       ilu_diffusion_number   = 0.5;
    std::string  pressure_laplacian     = "automatic"; ///< automatic | assembled | algebraic

    bool         newton                = true; ///< steady: Newton, else Picard
    double       nonlinear_tolerance   = 1e-10; ///< steady: relative nonlinear residual
    unsigned int nonlinear_max_iterations = 50;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);
  };

  struct LinearSolveInfo
  {
    unsigned int iterations = 0;
    double       residual   = 0;
  };

  struct SteadySolveInfo
  {
    unsigned int nonlinear_iterations = 0;
    unsigned int linear_iterations    = 0; ///< total
    double       residual             = 0; ///< final |b - A(u) u| / |b| on unconstrained rows
    bool         converged            = false;
  };

  template <int dim>
  class NavierStokes
  {
  public:
    ~NavierStokes();
    NavierStokes(const FluidParameters                           &parameters,
                 BoundaryConditions<dim>                         &boundary_conditions,
                 dealii::parallel::distributed::Triangulation<dim> &triangulation);

    /// Distributes DoFs and allocates matrices and vectors; call after each mesh change.
    void setup_dofs();
    /// Space that is not fluid (fluid/excluded_region.h): the velocity DoFs whose support points
    /// lie beyond @p surface are kept at zero, and all of a cell's if more than a third of them
    /// do and none lies more than @p depth_tolerance inside the surface; so are the pressure
    /// DoFs that only resting velocities test. Call before setup_dofs(); it applies to every
    /// mesh from then on.
    void set_excluded_region(std::shared_ptr<const SurfaceExterior<dim>> surface, const double depth_tolerance);
    /// The locally relevant DoFs held at rest by the excluded region (empty without one).
    const dealii::IndexSet &excluded_dofs() const { return excluded_dofs_; }
    /// How far inside the region's surface (cm) the velocities held at rest reach on this rank:
    /// the cell rule's take (at most the depth tolerance; 0 without a region).
    double excluded_depth() const { return excluded_depth_; }
    /// The system matrix, new from its sparsity pattern (hanging-node constraints only).
    void reinit_system_matrix();
    /// u = the initial velocity expression at @p time, p = 0; history reset (next step is BDF1).
    void set_initial_condition(const double time);

    /// One BDF2 step from the current time to @p new_time.
    LinearSolveInfo advance(const double new_time);
    /// Solves the steady problem at @p time, starting from the current solution.
    SteadySolveInfo solve_steady(const double time);

    /// Refines/coarsens where the caller set flags on the triangulation, transferring the solution.
    void execute_refinement();
    /// Moves cells between ranks as the triangulation's weight signal asks (no refinement),
    /// transferring the solution.
    void execute_repartition();

    /// The time-dependent state on the current mesh: what a roll-back to the start of a step needs.
    struct History
    {
      BlockVector  solution, old_solution, older_solution; ///< ghosted
      double       time = 0, dt = 0;
      unsigned int history_steps = 0;
    };
    History history() const;
    /// Puts back a state taken with history() on the same mesh.
    void restore(const History &history);
    /// Writes the mesh and the three solutions to @p filename (collective; deal.II adds
    /// _fixed.data and .info files next to it).
    void save(const std::string &filename) const;
    /// Reads what save() wrote, on any number of ranks. The triangulation must hold only its
    /// coarse mesh; the DoFs are set up again. Time, dt and history come from @p history
    /// (its vectors are ignored).
    void load(const std::string &filename, const History &history);
    /// l2 norms of u^n, u^{n-1}, u^{n-2}: a fingerprint that a checkpoint stores to check what it reads.
    std::vector<double> fingerprint() const;

    /// An extra momentum right-hand side (dyn, in the velocity test space) added at each solve;
    /// this is where other effects (the immersed coupling) push on the fluid.
    dealii::TrilinosWrappers::MPI::Vector &external_force();

    /// Force on the fluid's boundary @p id exerted by the fluid (dyn, or dyn/cm in 2D), from the
    /// residual of the momentum equation tested with a lifted unit vector (volume form).
    dealii::Tensor<1, dim> boundary_force(const dealii::types::boundary_id id) const;

    const dealii::DoFHandler<dim> &dof_handler() const { return dof_handler_; }
    /// JxW, inverse Jacobians and points of the locally owned cells at the velocity's
    /// quadrature rule (QGauss(velocity degree + 1)), computed at the first call after each
    /// setup of the DoFs.
    const CellGeometryCache<dim> &cell_geometry() const;
    /// Counts the setups of the DoFs: what others cache about the mesh or the DoF numbering is
    /// valid while this number stays the same.
    unsigned int mesh_generation() const { return mesh_generation_; }
    /// Hanging-node constraints only: an external force is condensed with these.
    const dealii::AffineConstraints<double> &hanging_node_constraints() const { return hanging_node_constraints_; }
    /// The locally owned velocity and pressure DoFs (block layout of solution()).
    const std::vector<dealii::IndexSet> &owned_partitioning() const { return owned_partitioning_; }
    const std::vector<dealii::IndexSet> &relevant_partitioning() const { return relevant_partitioning_; }
    const dealii::FESystem<dim>   &fe() const { return fe_; }
    const dealii::Mapping<dim>    &mapping() const { return *mapping_; }
    /// The current solution (u, p), with ghost entries.
    const BlockVector &solution() const { return solution_; }
    double             time() const { return time_; }
    double             time_step() const { return dt_; }
    void               set_time_step(const double dt) { dt_ = dt; }
    const FluidParameters &parameters() const { return parameters_; }
    dealii::types::global_dof_index n_velocity_dofs() const { return n_u_; }
    dealii::types::global_dof_index n_pressure_dofs() const { return n_p_; }
    MPI_Comm communicator() const { return triangulation_.get_communicator(); }
    /// How many linear solves so far failed with ILU smoothing and were redone with exact local
    /// smoothing (reported in summary.json).
    unsigned int robust_fallbacks() const { return robust_fallbacks_; }
    /// (mu + gamma) dt / (rho alpha0 h^2) on the shortest cell edge h (gamma: grad-div): how far
    /// viscosity and grad-div, not the mass term, govern the velocity block of a time step
    /// (infinite when steady).
    double diffusion_number() const;
    /// How many linear solves each velocity block preconditioner (ilu, amg, amg_lu, direct) served.
    const std::map<std::string, unsigned int> &solves_by_velocity_preconditioner() const
    {
      return solves_by_velocity_preconditioner_;
    }

  private:
    enum class Linearization
    {
      none,   ///< Stokes
      oseen,  ///< convecting velocity given (BDF extrapolation or Picard)
      newton
    };

    void make_constraints(const double time);
    /// excluded_dofs_ on the current mesh.
    void find_excluded_dofs();
    /// Whether every velocity DoF among a cell's @p cell_dofs is constrained (it lies in an
    /// excluded region: no cell of the fluid has all its velocities on walls or hanging).
    bool velocities_at_rest(const std::vector<dealii::types::global_dof_index> &cell_dofs) const;
    /// The velocity block method the scene asks for at this solve (Velocity block solver).
    VelocityBlockMethod chosen_velocity_method() const;
    /// A new velocity-block preconditioner for the current matrix.
    void rebuild_velocity_preconditioner(const VelocityBlockMethod method);
    /// The whole system anew, for steady solves (no mass term, no BDF history).
    void assemble_system(const BlockVector &convecting, const Linearization linearization);
    /// A time step's system: the constant terms (assembled again only when the mesh or the time
    /// step changed) plus the convection with @p convecting, and the right-hand side.
    void assemble_time_step(const BlockVector &convecting, const bool convection);
    /// The constant terms alone (with @p terms) into system_matrix_, and a copy of its velocity block.
    void assemble_constant_terms(MomentumCellTerms<dim> &terms);
    typename MomentumCellTerms<dim>::Coefficients cell_coefficients() const;
    /// The time derivative of the last (or the current) system, du/dt ~ a0 u - a_n u^n - a_nm1 u^{n-1}
    /// (all / dt; zero when steady): the one place the BDF1 / BDF2 weights are written.
    struct TimeDerivative
    {
      double a0 = 0, a_n = 0, a_nm1 = 0;
    };
    TimeDerivative time_derivative() const;
    /// The history h = a_n u^n + a_nm1 u^{n-1} of time_derivative(), ghosted.
    BlockVector bdf_history() const;
    /// Traction and backflow terms of @p cell's faces on traction / do-nothing boundaries;
    /// returns whether @p scalar_block (every velocity component's block) got backflow entries.
    bool add_boundary_terms(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
                            dealii::FEFaceValues<dim> &fe_face_values, const BlockVector *convecting,
                            const MomentumCellTerms<dim> &terms, dealii::FullMatrix<double> &scalar_block,
                            dealii::Vector<double> &cell_rhs) const;
    /// Adds the forces of other effects to system_rhs_ (not on constrained rows).
    void add_external_force();
    void assemble_pressure_operators();
    /// algebraic_pressure_laplace_ from the assembled system's gradient block.
    void build_algebraic_pressure_laplace();
    bool uses_algebraic_pressure_laplace() const;
    /// b with b.u = int u.n over boundary @p id, condensed with the constraints.
    dealii::TrilinosWrappers::MPI::Vector assemble_flux_functional(const dealii::types::boundary_id id) const;
    /// Solves the assembled system; @p constraints are then applied to the solution.
    /// The tolerance is the larger of the relative one and @p absolute_tolerance.
    LinearSolveInfo solve_linear(BlockVector &solution_owned, const dealii::AffineConstraints<double> &constraints,
                                 const double absolute_tolerance);
    /// u^n, u^{n-1}, u^{n-2} from vectors moved onto the current mesh (refinement, or a
    /// checkpoint), with the hanging-node constraints applied.
    void take_transferred_solutions(std::vector<BlockVector> &transferred);
    /// Runs @p change_mesh (a refinement or a repartition) with u^n, u^{n-1}, u^{n-2} carried over.
    void transfer_solutions_across(const std::function<void()> &change_mesh);
    /// Sets the locally owned constrained entries of @p owned to zero.
    void zero_constrained_entries(BlockVector &owned) const;
    /// Removes the mean of the pressure when it is only defined up to a constant.
    void normalize_pressure(BlockVector &owned) const;

    const FluidParameters                            &parameters_;
    BoundaryConditions<dim>                          &boundary_conditions_;
    dealii::parallel::distributed::Triangulation<dim> &triangulation_;
    const dealii::FESystem<dim>                       fe_;
    std::unique_ptr<dealii::MappingQ<dim>>            mapping_;
    dealii::DoFHandler<dim>                           dof_handler_;

    std::vector<dealii::IndexSet>     owned_partitioning_;
    std::vector<dealii::IndexSet>     relevant_partitioning_;
    dealii::IndexSet                  relevant_dofs_;
    dealii::types::global_dof_index   n_u_ = 0, n_p_ = 0;
    dealii::AffineConstraints<double> hanging_node_constraints_;
    dealii::AffineConstraints<double> constraints_;
    bool                              pressure_defined_up_to_constant_ = false;
    std::shared_ptr<const SurfaceExterior<dim>>     excluded_surface_;
    double                                          excluded_depth_tolerance_ = 0;
    dealii::IndexSet                                excluded_dofs_;
    double                                          excluded_depth_ = 0;

    BlockMatrix system_matrix_;
    /// The velocity block's values with the constant terms only (time steps add the convection).
    MatrixValues                           constant_velocity_values_;
    ComponentBlockAdder<dim>               component_block_adder_; ///< the convection's fast path into it
    bool                                   constant_terms_valid_ = false;
    double                                 constant_terms_mass_  = 0; ///< rho alpha0 / dt they were assembled with
    BlockMatrix pressure_mass_;
    BlockMatrix pressure_laplace_;
    /// B D^{-1} B^T (Linear solver/Pressure Laplacian = algebraic), when used.
    dealii::TrilinosWrappers::SparseMatrix algebraic_pressure_laplace_;
    BlockVector system_rhs_;
    BlockVector solution_, old_solution_, older_solution_; // ghosted
    dealii::TrilinosWrappers::MPI::Vector external_force_;
    /// Outward-flux functionals of the circulation boundaries (implicit resistances).
    std::map<dealii::types::boundary_id, dealii::TrilinosWrappers::MPI::Vector> flux_functionals_;

    std::shared_ptr<dealii::FunctionParser<dim>> body_force_;
    bool has_zero_body_force_ = false; ///< skip evaluating the expression "0; 0; 0"
    std::unique_ptr<VelocityBlockPreconditioner>                  velocity_preconditioner_;
    std::unique_ptr<dealii::TrilinosWrappers::PreconditionAMG>    pressure_laplace_amg_;
    std::unique_ptr<dealii::TrilinosWrappers::PreconditionJacobi> pressure_mass_jacobi_;
    unsigned int solves_since_preconditioner_ = 0;
    double       alpha0_of_preconditioner_    = 0; ///< the BDF coefficient of the matrix it was built from
    unsigned int iterations_after_rebuild_    = 0; ///< GMRES iterations of the first solve after a rebuild
    unsigned int excess_iterations_           = 0; ///< iterations beyond that since, summed
    unsigned int last_iterations_             = 0;
    unsigned int robust_fallbacks_            = 0; ///< solves that needed a more robust velocity block method
    std::map<std::string, unsigned int> solves_by_velocity_preconditioner_;
    bool         pressure_operators_valid_    = false;

    double       shortest_edge_ = 0; ///< over all active cells, for diffusion_number()
    double       time_          = 0;
    double       dt_            = 0;
    unsigned int history_steps_ = 0; ///< how many old solutions are valid (0, 1, 2)
    /// BDF coefficients of the last system: du/dt ~ (a0 u - rhs_history) / dt.
    double bdf_alpha0_ = 0;
    bool   steady_     = false;

    unsigned int                                   mesh_generation_ = 0;
    mutable std::unique_ptr<CellGeometryCache<dim>> cell_geometry_;
    /// boundary_force()'s lifted unit function s of a boundary id and the cells where it is not zero.
    struct ForceLift
    {
      BlockVector                                                  lift; // ghosted
      std::vector<typename dealii::DoFHandler<dim>::active_cell_iterator> cells;
    };
    const ForceLift                                 &force_lift(const dealii::types::boundary_id id) const;
    mutable std::map<dealii::types::boundary_id, ForceLift> force_lifts_;
    mutable std::unique_ptr<dealii::FEValues<dim>>         force_fe_values_;
  };
} // namespace valsalva::fluid
