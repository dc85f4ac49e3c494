#include <valsalva/base/exceptions.h>
#include <valsalva/base/mesh.h>
#include <valsalva/base/parameters.h>
#include <valsalva/fluid/cell_terms.h>
#include <valsalva/fluid/component_block_adder.h>
#include <valsalva/fluid/navier_stokes.h>
#include <valsalva/fluid/scaled_normal_product.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/solution_transfer.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/affine_constraints.templates.h> // the right-hand side lift into a block vector is not instantiated
#include <deal.II/lac/block_sparsity_pattern.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

namespace valsalva::fluid
{
  using namespace dealii;

  namespace
  {
    /// The first @p dim of the ';'-separated expressions, for a dim-component function.
    std::string first_components(const std::string &expression, const unsigned int dim)
    {
      auto pieces = Utilities::split_string_list(expression, ';');
      if (pieces.size() > dim)
        pieces.resize(dim);
      return join(pieces, ";");
    }

    /// Values, gradients and divergences of the velocity part of a (u, p) vector at the
    /// quadrature points of a cell.
    template <int dim>
    struct VelocityAtPoints
    {
      explicit VelocityAtPoints(const unsigned int n)
        : value(n)
        , gradient(n)
        , divergence(n)
      {}
      void evaluate(const FEValues<dim> &fe_values, const BlockVector &vector)
      {
        const FEValuesExtractors::Vector velocities(0);
        fe_values[velocities].get_function_values(vector, value);
        fe_values[velocities].get_function_gradients(vector, gradient);
        fe_values[velocities].get_function_divergences(vector, divergence);
      }
      std::vector<Tensor<1, dim>> value;
      std::vector<Tensor<2, dim>> gradient;
      std::vector<double>         divergence;
    };
  } // namespace

  template <int dim>
  NavierStokes<dim>::NavierStokes(const FluidParameters                     &parameters,
                                  BoundaryConditions<dim>                   &boundary_conditions,
                                  parallel::distributed::Triangulation<dim> &triangulation)
    : parameters_(parameters)
    , boundary_conditions_(boundary_conditions)
    , triangulation_(triangulation)
    , fe_(FE_Q<dim>(parameters.velocity_degree), dim, FE_Q<dim>(parameters.velocity_degree - 1), 1)
    , mapping_(std::make_unique<MappingQ<dim>>(parameters.velocity_degree))
    , dof_handler_(triangulation)
  {
    body_force_ = make_expression<dim>("Fluid/Body force", first_components(parameters.body_force, dim), dim);
    has_zero_body_force_ = true;
    for (const auto &expression : Utilities::split_string_list(first_components(parameters.body_force, dim), ';'))
      has_zero_body_force_ = has_zero_body_force_ && (expression == "0" || expression == "0.0");
    pressure_defined_up_to_constant_ = boundary_conditions_.traction_ids().empty();
  }

  template <int dim>
  NavierStokes<dim>::~NavierStokes() = default;

  template <int dim>
  void NavierStokes<dim>::setup_dofs()
  {
    // Preconditioners refer to the matrices: release them before the matrices change.
    velocity_preconditioner_.reset();
    pressure_laplace_amg_.reset();
    pressure_mass_jacobi_.reset();
    dof_handler_.distribute_dofs(fe_);
    ++mesh_generation_;
    cell_geometry_.reset();
    force_lifts_.clear();
    std::vector<unsigned int> block_of_component(dim + 1, 0);
    block_of_component[dim] = 1;
    DoFRenumbering::component_wise(dof_handler_, block_of_component);
    const auto dofs_per_block = DoFTools::count_dofs_per_fe_block(dof_handler_, block_of_component);
    n_u_                      = dofs_per_block[0];
    n_p_                      = dofs_per_block[1];

    const IndexSet owned = dof_handler_.locally_owned_dofs();
    relevant_dofs_        = DoFTools::extract_locally_relevant_dofs(dof_handler_);
    owned_partitioning_   = {owned.get_view(0, n_u_), owned.get_view(n_u_, n_u_ + n_p_)};
    relevant_partitioning_ = {relevant_dofs_.get_view(0, n_u_), relevant_dofs_.get_view(n_u_, n_u_ + n_p_)};

    hanging_node_constraints_.clear();
    hanging_node_constraints_.reinit(relevant_dofs_);
    DoFTools::make_hanging_node_constraints(dof_handler_, hanging_node_constraints_);
    hanging_node_constraints_.make_consistent_in_parallel(owned, relevant_dofs_, communicator());
    hanging_node_constraints_.close();
    find_excluded_dofs();
    make_constraints(time_);

    const MPI_Comm comm = communicator();
    shortest_edge_      = shortest_cell_edge(triangulation_);
    reinit_system_matrix();
    {
      Table<2, DoFTools::Coupling> coupling(dim + 1, dim + 1);
      for (unsigned int c = 0; c <= dim; ++c)
        for (unsigned int d = 0; d <= dim; ++d)
          coupling[c][d] = (c == dim && d == dim) ? DoFTools::always : DoFTools::none;
      BlockDynamicSparsityPattern dsp(relevant_partitioning_);
      DoFTools::make_sparsity_pattern(dof_handler_, coupling, dsp, hanging_node_constraints_, false);
      SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant_dofs_);
      pressure_mass_.clear();
      pressure_mass_.reinit(owned_partitioning_, dsp, comm);
      pressure_laplace_.clear();
      pressure_laplace_.reinit(owned_partitioning_, dsp, comm);
    }
    system_rhs_.reinit(owned_partitioning_, comm);
    solution_.reinit(owned_partitioning_, relevant_partitioning_, comm);
    old_solution_.reinit(owned_partitioning_, relevant_partitioning_, comm);
    older_solution_.reinit(owned_partitioning_, relevant_partitioning_, comm);
    external_force_.reinit(owned_partitioning_[0], comm);
    pressure_operators_valid_ = false;
    flux_functionals_.clear();
    for (const auto id : boundary_conditions_.ids_of_type(BoundaryType::circulation))
      flux_functionals_[id] = assemble_flux_functional(id);
  }

  template <int dim>
  TrilinosWrappers::MPI::Vector NavierStokes<dim>::assemble_flux_functional(const types::boundary_id id) const
  {
    BlockVector           functional(owned_partitioning_, communicator());
    const QGauss<dim - 1> face_quadrature(parameters_.velocity_degree + 1);
    FEFaceValues<dim>     fe_face_values(*mapping_, fe_, face_quadrature,
                                     update_values | update_normal_vectors | update_JxW_values);
    const unsigned int                   n = fe_.n_dofs_per_cell();
    Vector<double>                       cell_vector(n);
    std::vector<types::global_dof_index> dofs(n);
    for (const auto &cell : dof_handler_.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary() && face->boundary_id() == id)
            {
              fe_face_values.reinit(cell, face);
              cell_vector = 0;
              for (unsigned int q = 0; q < face_quadrature.size(); ++q)
                for (unsigned int i = 0; i < n; ++i)
                  if (const unsigned int c = fe_.system_to_component_index(i).first; c < dim)
                    cell_vector(i) += fe_face_values.shape_value(i, q) * fe_face_values.normal_vector(q)[c] *
                                      fe_face_values.JxW(q);
              cell->get_dof_indices(dofs);
              // Condensed: constrained DoFs pass their part to the DoFs they depend on.
              constraints_.distribute_local_to_global(cell_vector, dofs, functional);
            }
    functional.compress(VectorOperation::add);
    return functional.block(0);
  }

  template <int dim>
  void NavierStokes<dim>::set_excluded_region(std::shared_ptr<const SurfaceExterior<dim>> surface,
                                              const double                                depth_tolerance)
  {
    excluded_surface_         = std::move(surface);
    excluded_depth_tolerance_ = depth_tolerance;
  }

  template <int dim>
  bool NavierStokes<dim>::velocities_at_rest(const std::vector<types::global_dof_index> &cell_dofs) const
  {
    for (unsigned int i = 0; i < cell_dofs.size(); ++i)
      if (fe_.system_to_component_index(i).first < dim && !constraints_.is_constrained(cell_dofs[i]))
        return false;
    return true;
  }

  template <int dim>
  void NavierStokes<dim>::find_excluded_dofs()
  {
    excluded_dofs_  = IndexSet(dof_handler_.n_dofs());
    excluded_depth_ = 0;
    if (!excluded_surface_)
      return;
    // The velocities at support points in the region, and all of a cell's where more than a
    // third of them are, unless that would take in points deeper inside the surface than the
    // tolerance. A cell left with a few free velocities tests its pressures weakly, and those
    // nearly singular rows cost GMRES up to 3-4 times the iterations (a 2D channel whose edge
    // cut the cells above a node row: 120 against 37 with the edge on it; the 3D demo's
    // diastole: 31-57 against 12-13 without the region node by node, 10-14 whole cells, doc/fluid.md).
    std::map<types::global_dof_index, Point<dim>> support_points;
    DoFTools::map_dofs_to_support_points(*mapping_, dof_handler_, support_points,
                                         fe_.component_mask(FEValuesExtractors::Vector(0)));
    std::set<types::global_dof_index> in_region;
    std::map<types::global_dof_index, double> depth;
    for (const auto &[dof, point] : support_points)
      if (const auto location = excluded_surface_->locate(point); location.in_region)
        in_region.insert(dof);
      else
        depth[dof] = location.depth_inside;
    std::vector<types::global_dof_index> at_rest(in_region.begin(), in_region.end());
    std::vector<types::global_dof_index> dofs(fe_.n_dofs_per_cell());
    const unsigned int                   n_velocities = dim * fe_.base_element(0).n_dofs_per_cell();
    for (const auto &cell : dof_handler_.active_cell_iterators())
      if (!cell->is_artificial())
        {
          cell->get_dof_indices(dofs);
          unsigned int inside = 0;
          bool         shallow = true;
          for (unsigned int i = 0; i < dofs.size(); ++i)
            if (fe_.system_to_component_index(i).first < dim)
              {
                if (in_region.count(dofs[i]))
                  ++inside;
                else
                  shallow = shallow && depth[dofs[i]] <= excluded_depth_tolerance_;
              }
          if (3 * inside > n_velocities && shallow)
            for (unsigned int i = 0; i < dofs.size(); ++i)
              if (fe_.system_to_component_index(i).first < dim)
                {
                  at_rest.push_back(dofs[i]);
                  if (!in_region.count(dofs[i]))
                    excluded_depth_ = std::max(excluded_depth_, depth[dofs[i]]);
                }
        }
    std::sort(at_rest.begin(), at_rest.end());
    at_rest.erase(std::unique(at_rest.begin(), at_rest.end()), at_rest.end());
    excluded_dofs_.add_indices(at_rest.begin(), at_rest.end());
    excluded_dofs_.compress();
    // The velocity constraints, consistent over the ranks: a rank may not see every cell round
    // a ghost DoF.
    make_constraints(time_);
    // A pressure DoF is tested only by the velocities of its cells; where all of those are at
    // rest nothing determines it (a singular system), so it is held at zero too. Every cell
    // round an owned DoF is owned or ghost, so each rank decides its own.
    std::vector<types::global_dof_index> tested;
    for (const auto &cell : dof_handler_.active_cell_iterators())
      if (!cell->is_artificial())
        {
          cell->get_dof_indices(dofs);
          if (!velocities_at_rest(dofs))
            for (unsigned int i = 0; i < dofs.size(); ++i)
              if (fe_.system_to_component_index(i).first == dim)
                tested.push_back(dofs[i]);
        }
    std::sort(tested.begin(), tested.end());
    tested.erase(std::unique(tested.begin(), tested.end()), tested.end());
    IndexSet tested_set(dof_handler_.n_dofs());
    tested_set.add_indices(tested.begin(), tested.end());
    IndexSet untested(dof_handler_.n_dofs());
    untested.add_range(n_u_, n_u_ + n_p_);
    untested = untested & dof_handler_.locally_owned_dofs();
    untested.subtract_set(tested_set);
    excluded_dofs_.add_indices(untested);
  }

  template <int dim>
  void NavierStokes<dim>::make_constraints(const double time)
  {
    boundary_conditions_.set_time(time);
    constraints_.clear();
    constraints_.reinit(relevant_dofs_);
    constraints_.merge(hanging_node_constraints_);
    const FEValuesExtractors::Vector velocities(0);
    // At vertices shared by two Dirichlet ids the first (lowest) id wins.
    for (const auto id : boundary_conditions_.dirichlet_ids())
      VectorTools::interpolate_boundary_values(*mapping_, dof_handler_, id, *boundary_conditions_[id].velocity,
                                               constraints_, fe_.component_mask(velocities));
    // u x n = 0 where asked; DoFs already constrained (walls, hanging nodes) keep their constraint.
    if (const auto ids = boundary_conditions_.tangentially_constrained_ids(); !ids.empty())
      {
        const Functions::ZeroFunction<dim>                       zero(dim);
        std::map<types::boundary_id, const Function<dim> *> functions;
        for (const auto id : ids)
          functions[id] = &zero;
        VectorTools::compute_nonzero_tangential_flux_constraints(dof_handler_, 0, ids, functions, constraints_, *mapping_);
      }
    for (const auto i : excluded_dofs_)
      if (!constraints_.is_constrained(i))
        constraints_.add_line(i);
    // A DoF on a rank interface may touch a Dirichlet face on one rank only: agree on it.
    constraints_.make_consistent_in_parallel(dof_handler_.locally_owned_dofs(), relevant_dofs_, communicator());
    constraints_.close();
  }

  template <int dim>
  void NavierStokes<dim>::set_initial_condition(const double time)
  {
    time_ = time;
    const auto initial = make_expression<dim>("Fluid/Initial velocity",
                                              first_components(parameters_.initial_velocity, dim) + ";0",
                                              dim + 1);
    initial->set_time(time);
    BlockVector owned(owned_partitioning_, communicator());
    VectorTools::interpolate(*mapping_, dof_handler_, *initial, owned);
    make_constraints(time);
    constraints_.distribute(owned);
    solution_       = owned;
    old_solution_   = owned;
    older_solution_ = owned;
    history_steps_  = 0;
  }

  template <int dim>
  void NavierStokes<dim>::assemble_pressure_operators()
  {
    // L_p gets p = 0 where the pressure level is set by a traction condition.
    AffineConstraints<double> laplace_constraints(relevant_dofs_);
    laplace_constraints.merge(hanging_node_constraints_);
    const FEValuesExtractors::Scalar pressure(dim);
    for (const auto id : boundary_conditions_.traction_ids())
      VectorTools::interpolate_boundary_values(*mapping_, dof_handler_, id, Functions::ZeroFunction<dim>(dim + 1),
                                               laplace_constraints, fe_.component_mask(pressure));
    laplace_constraints.make_consistent_in_parallel(dof_handler_.locally_owned_dofs(), relevant_dofs_, communicator());
    laplace_constraints.close();

    pressure_mass_    = 0;
    pressure_laplace_ = 0;
    const auto held_at_zero = [&](const types::global_dof_index i) {
      return constraints_.is_constrained(i) && !hanging_node_constraints_.is_constrained(i);
    };
    const QGauss<dim> quadrature(parameters_.velocity_degree + 1);
    FEValues<dim>     fe_values(*mapping_, fe_, quadrature, update_values | update_gradients | update_JxW_values);
    const unsigned int n = fe_.n_dofs_per_cell();
    FullMatrix<double> mass(n, n), laplace(n, n);
    std::vector<types::global_dof_index> dofs(n);
    std::vector<double>                  phi(n);
    std::vector<Tensor<1, dim>>          grad_phi(n);
    for (const auto &cell : dof_handler_.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          mass    = 0;
          laplace = 0;
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              for (unsigned int k = 0; k < n; ++k)
                {
                  phi[k]      = fe_values[pressure].value(k, q);
                  grad_phi[k] = fe_values[pressure].gradient(k, q);
                }
              for (unsigned int i = 0; i < n; ++i)
                if (fe_.system_to_component_index(i).first == dim)
                  for (unsigned int j = 0; j < n; ++j)
                    if (fe_.system_to_component_index(j).first == dim)
                      {
                        mass(i, j) += phi[i] * phi[j] * fe_values.JxW(q);
                        laplace(i, j) += grad_phi[i] * grad_phi[j] * fe_values.JxW(q);
                      }
            }
          cell->get_dof_indices(dofs);
          std::vector<types::global_dof_index> pressure_dofs;
          std::vector<unsigned int>            local;
          for (unsigned int i = 0; i < n; ++i)
            if (fe_.system_to_component_index(i).first == dim)
              {
                pressure_dofs.push_back(dofs[i]);
                local.push_back(i);
              }
          if (!excluded_dofs_.is_empty() && velocities_at_rest(dofs))
            {
              // The Schur complement sees an excluded region's edge as a no-slip wall: its
              // cells add nothing but the diagonals of the pressures held at zero there
              // (over the region, M_p and L_p quadrupled the GMRES iterations of the 3D demo).
              for (unsigned int k = 0; k < local.size(); ++k)
                if (held_at_zero(pressure_dofs[k]))
                  {
                    pressure_mass_.add(pressure_dofs[k], pressure_dofs[k], mass(local[k], local[k]));
                    pressure_laplace_.add(pressure_dofs[k], pressure_dofs[k], laplace(local[k], local[k]));
                  }
              continue;
            }
          FullMatrix<double> pp_mass(local.size()), pp_laplace(local.size());
          for (unsigned int i = 0; i < local.size(); ++i)
            for (unsigned int j = 0; j < local.size(); ++j)
              {
                pp_mass(i, j)    = mass(local[i], local[j]);
                pp_laplace(i, j) = laplace(local[i], local[j]);
              }
          hanging_node_constraints_.distribute_local_to_global(pp_mass, pressure_dofs, pressure_mass_);
          laplace_constraints.distribute_local_to_global(pp_laplace, pressure_dofs, pressure_laplace_);
        }
    pressure_mass_.compress(VectorOperation::add);
    pressure_laplace_.compress(VectorOperation::add);

    pressure_laplace_amg_.reset();
    pressure_mass_jacobi_ = std::make_unique<TrilinosWrappers::PreconditionJacobi>();
    pressure_mass_jacobi_->initialize(pressure_mass_.block(1, 1));
    pressure_laplace_amg_ = std::make_unique<TrilinosWrappers::PreconditionAMG>();
    TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic              = true;
    data.higher_order_elements = parameters_.velocity_degree > 2;
    data.smoother_sweeps       = 2;
    data.aggregation_threshold = 0.02;
    if (uses_algebraic_pressure_laplace())
      {
        build_algebraic_pressure_laplace();
        pressure_laplace_amg_->initialize(algebraic_pressure_laplace_, data);
      }
    else
      pressure_laplace_amg_->initialize(pressure_laplace_.block(1, 1), data);
    pressure_operators_valid_ = true;
  }

  template <int dim>
  bool NavierStokes<dim>::uses_algebraic_pressure_laplace() const
  {
    if (parameters_.pressure_laplacian == "automatic")
      return excluded_surface_ != nullptr;
    return parameters_.pressure_laplacian == "algebraic";
  }

  namespace
  {
    /// 1 / D_k on the locally owned velocity DoFs (block 0 of @p partitioning), D the row sums of
    /// the velocity mass, D_k = int phi_k: positive for Q2 and Q1 on hexahedra.
    template <int dim>
    TrilinosWrappers::MPI::Vector inverse_lumped_velocity_mass(const Mapping<dim> &mapping, const DoFHandler<dim> &dofs,
                                                               const std::vector<IndexSet> &partitioning, const MPI_Comm comm)
    {
      const FiniteElement<dim>            &fe = dofs.get_fe();
      BlockVector                          lumped(partitioning, comm);
      const QGauss<dim>                    quadrature(fe.degree + 1);
      FEValues<dim>                        fe_values(mapping, fe, quadrature, update_values | update_JxW_values);
      const unsigned int                   n = fe.n_dofs_per_cell();
      Vector<double>                       cell_mass(n);
      std::vector<types::global_dof_index> indices(n);
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            cell_mass = 0;
            for (unsigned int i = 0; i < n; ++i)
              if (const unsigned int c = fe.system_to_component_index(i).first; c < dim)
                for (unsigned int q = 0; q < quadrature.size(); ++q)
                  cell_mass(i) += fe_values.shape_value_component(i, q, c) * fe_values.JxW(q);
            cell->get_dof_indices(indices);
            AffineConstraints<double>().distribute_local_to_global(cell_mass, indices, lumped);
          }
      lumped.compress(VectorOperation::add);
      TrilinosWrappers::MPI::Vector inverse = lumped.block(0);
      for (const auto i : partitioning[0])
        inverse(i) = 1.0 / lumped.block(0)(i);
      inverse.compress(VectorOperation::insert);
      return inverse;
    }
  } // namespace

  template <int dim>
  void NavierStokes<dim>::build_algebraic_pressure_laplace()
  {
    // B D^{-1} B^T from the gradient block B^T, whose rows of constrained velocities (walls, the
    // excluded region, hanging nodes) the assembly left empty: what the Schur complement sees.
    scaled_normal_product(system_matrix_.block(0, 1),
                          inverse_lumped_velocity_mass(*mapping_, dof_handler_, owned_partitioning_, communicator()),
                          owned_partitioning_[1], algebraic_pressure_laplace_);
  }

  namespace
  {
    /// The system matrix plus the implicit boundary resistances, A + sum_k R_k b_k b_k^T, with
    /// b_k the outward-flux functional of boundary k: the resistive part of a boundary pressure
    /// P = P_0 + R Q acts on the new flux. A rank-one term per boundary costs a dot product per
    /// GMRES iteration and is never stored.
    class SystemWithResistances
    {
    public:
      explicit SystemWithResistances(const BlockMatrix &matrix)
        : matrix(matrix)
      {}
      void add(const double resistance, const TrilinosWrappers::MPI::Vector &functional)
      {
        terms.emplace_back(resistance, &functional);
      }
      void vmult(BlockVector &dst, const BlockVector &src) const
      {
        matrix.vmult(dst, src);
        for (const auto &[resistance, functional] : terms)
          dst.block(0).add(resistance * (*functional * src.block(0)), *functional);
      }

    private:
      const BlockMatrix                                                  &matrix;
      std::vector<std::pair<double, const TrilinosWrappers::MPI::Vector *>> terms;
    };
  } // namespace

  template <int dim>
  typename MomentumCellTerms<dim>::Coefficients NavierStokes<dim>::cell_coefficients() const
  {
    typename MomentumCellTerms<dim>::Coefficients c;
    c.rho   = parameters_.density;
    c.mu    = parameters_.viscosity;
    c.gamma = parameters_.grad_div;
    c.mass  = c.rho * time_derivative().a0;
    return c;
  }

  template <int dim>
  typename NavierStokes<dim>::TimeDerivative NavierStokes<dim>::time_derivative() const
  {
    // BDF2: (3/2 u - 2 u^n + 1/2 u^{n-1}) / dt; BDF1: (u - u^n) / dt.
    if (steady_)
      return {};
    const bool bdf2 = bdf_alpha0_ == 1.5;
    return {bdf_alpha0_ / dt_, (bdf2 ? 2.0 : 1.0) / dt_, bdf2 ? -0.5 / dt_ : 0.0};
  }

  template <int dim>
  double NavierStokes<dim>::diffusion_number() const
  {
    const double a0 = time_derivative().a0;
    // Grad-div stabilisation stiffens the block like viscosity does (the 3D scenes take gamma =
    // 250 mu), so it counts with it, as in the Schur complement's (mu + gamma) M_p^{-1}.
    const double stiffness = parameters_.viscosity + parameters_.grad_div;
    return a0 > 0 ? stiffness / (parameters_.density * a0 * shortest_edge_ * shortest_edge_)
                  : std::numeric_limits<double>::infinity();
  }

  template <int dim>
  BlockVector NavierStokes<dim>::bdf_history() const
  {
    const TimeDerivative d = time_derivative();
    BlockVector owned(owned_partitioning_, communicator()), old_owned(owned_partitioning_, communicator());
    owned = solution_;
    owned *= d.a_n;
    if (d.a_nm1 != 0)
      {
        old_owned = old_solution_;
        owned.add(d.a_nm1, old_owned);
      }
    BlockVector history(owned_partitioning_, relevant_partitioning_, communicator());
    history = owned;
    return history;
  }

  template <int dim>
  bool NavierStokes<dim>::add_boundary_terms(const typename DoFHandler<dim>::active_cell_iterator &cell,
                                             FEFaceValues<dim> &fe_face_values, const BlockVector *convecting,
                                             const MomentumCellTerms<dim> &terms, FullMatrix<double> &scalar_block,
                                             Vector<double> &cell_rhs) const
  {
    // Traction -P n and backflow stabilisation on traction / do-nothing boundaries. The
    // backflow term is the same for every velocity component: it goes into the scalar block.
    const FEValuesExtractors::Vector velocities(0);
    const auto                      &shapes   = terms.component_shapes(0);
    const unsigned int               n_scalar = terms.n_scalar();
    const unsigned int               n_q      = fe_face_values.n_quadrature_points;
    std::vector<Tensor<1, dim>>      w_face(n_q);
    bool                             matrix_changed = false;
    for (const auto &face : cell->face_iterators())
      if (face->at_boundary() && !boundary_conditions_[face->boundary_id()].is_dirichlet())
        {
          const auto &bc = boundary_conditions_[face->boundary_id()];
          fe_face_values.reinit(cell, face);
          const bool backflow = convecting != nullptr && bc.backflow_stabilization > 0;
          if (backflow)
            fe_face_values[velocities].get_function_values(*convecting, w_face);
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double          JxW    = fe_face_values.JxW(q);
              const Tensor<1, dim> &normal = fe_face_values.normal_vector(q);
              const double P = boundary_conditions_.traction_pressure(face->boundary_id(), fe_face_values.quadrature_point(q));
              for (unsigned int c = 0; c < dim; ++c)
                for (const unsigned int i : terms.component_shapes(c))
                  cell_rhs(i) -= P * normal[c] * fe_face_values.shape_value(i, q) * JxW;
              const double inflow = backflow ? std::min(w_face[q] * normal, 0.0) : 0.0;
              if (inflow < 0)
                {
                  matrix_changed     = true;
                  const double scale = -0.5 * bc.backflow_stabilization * parameters_.density * inflow * JxW;
                  for (unsigned int a = 0; a < n_scalar; ++a)
                    for (unsigned int b = 0; b < n_scalar; ++b)
                      scalar_block(a, b) +=
                        scale * fe_face_values.shape_value(shapes[a], q) * fe_face_values.shape_value(shapes[b], q);
                }
            }
        }
    return matrix_changed;
  }

  template <int dim>
  void NavierStokes<dim>::add_external_force()
  {
    // Forces of other effects, assembled with hanging-node constraints; Dirichlet rows keep
    // their prescribed values.
    if (external_force_.l2_norm() > 0)
      for (const auto i : external_force_.locally_owned_elements())
        if (!constraints_.is_constrained(i))
          system_rhs_.block(0)(i) += external_force_(i);
    system_rhs_.compress(VectorOperation::add);
  }

  template <int dim>
  void NavierStokes<dim>::assemble_system(const BlockVector &convecting, const Linearization linearization)
  {
    // Everything anew (steady solves: no mass term, no history); the time steps' constant
    // terms are no longer in the matrix.
    Assert(steady_, ExcMessage("assemble_system is for steady solves; time steps use assemble_time_step"));
    constant_terms_valid_ = false;
    system_matrix_        = 0;
    system_rhs_           = 0;
    const bool convection = linearization != Linearization::none;
    const bool newton     = linearization == Linearization::newton;

    const unsigned int     degree = parameters_.velocity_degree;
    MomentumCellTerms<dim> terms(fe_, cell_geometry(), cell_coefficients());
    FEFaceValues<dim>      fe_face_values(*mapping_, fe_, QGauss<dim - 1>(degree + 1),
                                     update_values | update_quadrature_points | update_normal_vectors | update_JxW_values);
    const unsigned int n = fe_.n_dofs_per_cell();
    FullMatrix<double> cell_matrix(n, n), scalar_block(terms.n_scalar(), terms.n_scalar());
    Vector<double>     cell_rhs(n);
    for (const auto &cell : dof_handler_.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          terms.reinit(cell, convection ? &convecting : nullptr, nullptr);
          cell_matrix  = 0;
          scalar_block = 0;
          cell_rhs     = 0;
          terms.add_constant(cell_matrix);
          if (convection)
            terms.add_convection(scalar_block);
          if (newton)
            terms.add_newton(cell_matrix);
          terms.add_rhs(cell_rhs, has_zero_body_force_ ? nullptr : body_force_.get(), newton);
          add_boundary_terms(cell, fe_face_values, convection ? &convecting : nullptr, terms, scalar_block, cell_rhs);
          terms.add_to_components(scalar_block, cell_matrix);
          constraints_.distribute_local_to_global(cell_matrix, cell_rhs, terms.dof_indices(), system_matrix_, system_rhs_);
        }
    system_matrix_.compress(VectorOperation::add);
    system_rhs_.compress(VectorOperation::add);
    add_external_force();
  }

  template <int dim>
  void NavierStokes<dim>::assemble_constant_terms(MomentumCellTerms<dim> &terms)
  {
    system_matrix_ = 0;
    const unsigned int n = fe_.n_dofs_per_cell();
    FullMatrix<double> cell_matrix(n, n);
    for (const auto &cell : dof_handler_.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          terms.reinit(cell, nullptr, nullptr);
          cell_matrix = 0;
          terms.add_constant(cell_matrix);
          constraints_.distribute_local_to_global(cell_matrix, terms.dof_indices(), system_matrix_);
        }
    system_matrix_.compress(VectorOperation::add);
    constant_velocity_values_.save(system_matrix_.block(0, 0));
    std::vector<std::vector<unsigned int>> shapes_of_component;
    for (unsigned int c = 0; c < dim; ++c)
      shapes_of_component.push_back(terms.component_shapes(c));
    component_block_adder_.reinit(dof_handler_, constraints_, system_matrix_.block(0, 0), shapes_of_component);
  }

  template <int dim>
  void NavierStokes<dim>::assemble_time_step(const BlockVector &convecting, const bool convection)
  {
    const auto             coefficients = cell_coefficients();
    const unsigned int     degree       = parameters_.velocity_degree;
    MomentumCellTerms<dim> terms(fe_, cell_geometry(), coefficients);
    // The constant terms change with the mesh and the time step only (the matrix structure of
    // the constraints is the same at every step; only their values change).
    if (!constant_terms_valid_ || coefficients.mass != constant_terms_mass_)
      {
        assemble_constant_terms(terms);
        constant_terms_valid_ = true;
        constant_terms_mass_  = coefficients.mass;
      }
    else
      constant_velocity_values_.restore(system_matrix_.block(0, 0));
    system_rhs_ = 0;

    FEFaceValues<dim> fe_face_values(*mapping_, fe_, QGauss<dim - 1>(degree + 1),
                                     update_values | update_quadrature_points | update_normal_vectors | update_JxW_values);
    const BlockVector                    history = bdf_history();
    const unsigned int                   n = fe_.n_dofs_per_cell(), n_scalar = terms.n_scalar();
    FullMatrix<double>                   cell_matrix(n, n), scalar_block(n_scalar, n_scalar);
    Vector<double>                       cell_rhs(n);
    std::vector<types::global_dof_index> component_dofs(n_scalar);
    for (const auto &cell : dof_handler_.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          terms.reinit(cell, convection ? &convecting : nullptr, &history);
          const auto &dofs = terms.dof_indices();
          scalar_block     = 0;
          cell_rhs         = 0;
          if (convection)
            terms.add_convection(scalar_block);
          terms.add_rhs(cell_rhs, has_zero_body_force_ ? nullptr : body_force_.get(), false);
          const bool backflow =
            add_boundary_terms(cell, fe_face_values, convection ? &convecting : nullptr, terms, scalar_block, cell_rhs);
          // The same block for each component (velocity DoFs come first in the numbering: the
          // velocity block's indices are the DoFs').
          if ((convection || backflow) && !component_block_adder_.add(cell, scalar_block, system_matrix_.block(0, 0)))
            for (unsigned int c = 0; c < dim; ++c)
              {
                for (unsigned int a = 0; a < n_scalar; ++a)
                  component_dofs[a] = dofs[terms.component_shapes(c)[a]];
                constraints_.distribute_local_to_global(scalar_block, component_dofs, system_matrix_.block(0, 0));
              }
          // Prescribed (inhomogeneous) values enter the right-hand side through the whole cell
          // matrix, needed only on the cells that carry them.
          if (std::any_of(dofs.begin(), dofs.end(), [&](const auto i) { return constraints_.is_inhomogeneously_constrained(i); }))
            {
              cell_matrix = 0;
              terms.add_constant(cell_matrix);
              terms.add_to_components(scalar_block, cell_matrix);
              constraints_.distribute_local_to_global(cell_rhs, dofs, system_rhs_, cell_matrix);
            }
          else
            constraints_.distribute_local_to_global(cell_rhs, dofs, system_rhs_);
        }
    system_matrix_.compress(VectorOperation::add);
    system_rhs_.compress(VectorOperation::add);
    // A prescribed row reads diagonal * u_i = diagonal * value, so that the solve keeps the value.
    for (const auto i : owned_partitioning_[0])
      if (constraints_.is_inhomogeneously_constrained(i))
        system_rhs_.block(0)(i) = system_matrix_.block(0, 0).diag_element(i) * constraints_.get_inhomogeneity(i);
    system_rhs_.compress(VectorOperation::insert);
    add_external_force();
  }

  template <int dim>
  VelocityBlockMethod NavierStokes<dim>::chosen_velocity_method() const
  {
    const std::string &choice = parameters_.velocity_solver;
    if (choice == "direct" || (choice == "automatic" && steady_ && dim == 2))
      return VelocityBlockMethod::direct;
    if (choice == "ilu" || (choice == "automatic" && !steady_ && diffusion_number() <= parameters_.ilu_diffusion_number))
      return VelocityBlockMethod::ilu;
    return VelocityBlockMethod::amg;
  }

  template <int dim>
  void NavierStokes<dim>::rebuild_velocity_preconditioner(const VelocityBlockMethod method)
  {
    velocity_preconditioner_.reset();
    // Constant modes of the velocity block, indexed like its locally owned rows.
    std::vector<std::vector<bool>> constant_modes;
    if (method == VelocityBlockMethod::amg || method == VelocityBlockMethod::amg_exact_smoother)
      {
        const IndexSet &velocity_rows = owned_partitioning_[0];
        constant_modes.assign(dim, std::vector<bool>(velocity_rows.n_elements(), false));
        for (unsigned int c = 0; c < dim; ++c)
          {
            ComponentMask mask(dim + 1, false);
            mask.set(c, true);
            for (const auto i : DoFTools::extract_dofs(dof_handler_, mask))
              if (velocity_rows.is_element(i))
                constant_modes[c][velocity_rows.index_within_set(i)] = true;
          }
      }
    velocity_preconditioner_ =
      std::make_unique<VelocityBlockPreconditioner>(method, system_matrix_.block(0, 0), constant_modes);
    solves_since_preconditioner_ = 0;
    alpha0_of_preconditioner_    = bdf_alpha0_;
  }

  template <int dim>
  LinearSolveInfo NavierStokes<dim>::solve_linear(BlockVector                     &x,
                                                  const AffineConstraints<double> &constraints,
                                                  const double                     absolute_tolerance)
  {
    if (!pressure_operators_valid_)
      assemble_pressure_operators();
    // A new BDF order changes the mass term of A by half: the AMG of the first (BDF1) step kept
    // for the next 9 BDF2 steps took 14-15 iterations each instead of 3.
    // The excess iterations of an aging AMG add up to what a rebuild costs: rebuild.
    const bool stale = solves_since_preconditioner_ >= parameters_.preconditioner_refresh ||
                       excess_iterations_ >= parameters_.rebuild_cost_iterations ||
                       last_iterations_ > 2 * std::max(iterations_after_rebuild_, 5u) ||
                       bdf_alpha0_ != alpha0_of_preconditioner_;
    if (!velocity_preconditioner_ || steady_ || stale)
      rebuild_velocity_preconditioner(chosen_velocity_method());
    const bool rebuilt = solves_since_preconditioner_ == 0;
    ++solves_since_preconditioner_;

    const double mass_factor = parameters_.density * time_derivative().a0;
    SystemWithResistances system(system_matrix_);
    for (const auto &[id, functional] : flux_functionals_)
      if (const double r = boundary_conditions_[id].external_resistance; r > 0)
        system.add(r, functional);
    const double rhs_norm  = system_rhs_.l2_norm();
    const double tolerance = std::max({parameters_.linear_tolerance * rhs_norm, absolute_tolerance, 1e-300});
    const BlockVector initial_guess = x;
    // The matrix's constrained rows are those of constraints_, whichever constraints the
    // solution gets afterwards.
    const ConstrainedPressureRows constrained_pressure(system_matrix_.block(1, 1), constraints_, owned_partitioning_[1], n_u_,
                                                       communicator());
    // Where a more robust velocity block method exists, give GMRES a limited budget first; if it
    // fails, rebuild with the next more robust method and solve again from the same initial guess.
    const auto limited_budget = [&]() {
      return velocity_preconditioner_->more_robust() ? std::min(parameters_.linear_max_iterations, 200u)
                                                     : parameters_.linear_max_iterations;
    };
    SolverControl control(limited_budget(), tolerance);
    for (;;)
      {
        const BlockSchurPreconditioner preconditioner(system_matrix_, *velocity_preconditioner_, *pressure_mass_jacobi_,
                                                      pressure_laplace_amg_.get(), constrained_pressure,
                                                      parameters_.viscosity + parameters_.grad_div, mass_factor);
        SolverGMRES<BlockVector> gmres(control, SolverGMRES<BlockVector>::AdditionalData(200, true));
        try
          {
            gmres.solve(system, x, system_rhs_, preconditioner);
            break;
          }
        catch (SolverControl::NoConvergence &e)
          {
            if (const auto next = velocity_preconditioner_->more_robust())
              {
                ++robust_fallbacks_;
                rebuild_velocity_preconditioner(*next);
                x = initial_guess;
                control.set_max_steps(limited_budget());
                continue;
              }
            auto scientific = [](const double v) {
              std::ostringstream text;
              text << std::scientific << std::setprecision(3) << v;
              return text.str();
            };
            AssertThrow(false,
                        ExcSceneError("The fluid's linear solver diverged: GMRES did not reach the tolerance "
                                      "in " + std::to_string(e.last_step) + " iterations (residual " +
                                      scientific(e.last_residual) + ", target " + scientific(control.tolerance()) +
                                      "). Try a smaller time step, or raise Fluid/Linear solver/Maximum iterations."));
          }
      }
    last_iterations_ = control.last_step();
    ++solves_by_velocity_preconditioner_[to_string(velocity_preconditioner_->method())];
    if (rebuilt)
      {
        iterations_after_rebuild_ = last_iterations_;
        excess_iterations_        = 0;
      }
    else if (last_iterations_ > iterations_after_rebuild_)
      excess_iterations_ += last_iterations_ - iterations_after_rebuild_;
    constraints.distribute(x);
    if (pressure_defined_up_to_constant_)
      normalize_pressure(x);
    return {control.last_step(), control.last_value()};
  }

  template <int dim>
  void NavierStokes<dim>::zero_constrained_entries(BlockVector &owned) const
  {
    for (const auto i : dof_handler_.locally_owned_dofs())
      if (constraints_.is_constrained(i))
        owned(i) = 0;
    owned.compress(VectorOperation::insert);
  }

  template <int dim>
  void NavierStokes<dim>::normalize_pressure(BlockVector &owned) const
  {
    BlockVector ghosted(owned_partitioning_, relevant_partitioning_, communicator());
    ghosted = owned;
    const QGauss<dim> quadrature(parameters_.velocity_degree + 1);
    FEValues<dim>     fe_values(*mapping_, fe_, quadrature, update_values | update_JxW_values);
    std::vector<double> p(quadrature.size());
    double              integral = 0, volume = 0;
    for (const auto &cell : dof_handler_.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values[FEValuesExtractors::Scalar(dim)].get_function_values(ghosted, p);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              integral += p[q] * fe_values.JxW(q);
              volume += fe_values.JxW(q);
            }
        }
    const double mean = Utilities::MPI::sum(integral, communicator()) / Utilities::MPI::sum(volume, communicator());
    owned.block(1).add(-mean);
  }

  template <int dim>
  LinearSolveInfo NavierStokes<dim>::advance(const double new_time)
  {
    Assert(dt_ > 0, ExcInternalError());
    steady_     = false;
    bdf_alpha0_ = history_steps_ >= 1 ? 1.5 : 1.0;
    // The constraints of this mesh (made at the set-up of its DoFs) hold at every step unless a
    // prescribed velocity changes with time.
    if (boundary_conditions_.dirichlet_data_depend_on_time())
      make_constraints(new_time);
    else
      boundary_conditions_.set_time(new_time);
    body_force_->set_time(new_time);

    // Convecting velocity and initial guess: w = 2 u^n - u^{n-1} (BDF2) or u^n (first step).
    BlockVector extrapolated(owned_partitioning_, communicator());
    extrapolated = solution_;
    if (history_steps_ >= 1)
      {
        extrapolated *= 2.0;
        BlockVector old_owned(owned_partitioning_, communicator());
        old_owned = old_solution_;
        extrapolated.add(-1.0, old_owned);
      }
    BlockVector convecting(owned_partitioning_, relevant_partitioning_, communicator());
    convecting = extrapolated;
    assemble_time_step(convecting, !parameters_.stokes);

    const LinearSolveInfo info = solve_linear(extrapolated, constraints_, 0.0);
    older_solution_ = old_solution_;
    old_solution_   = solution_;
    solution_       = extrapolated;
    history_steps_  = std::min(history_steps_ + 1, 2u);
    time_           = new_time;
    return info;
  }

  template <int dim>
  void NavierStokes<dim>::reinit_system_matrix()
  {
    const MPI_Comm comm  = communicator();
    const IndexSet owned = dof_handler_.locally_owned_dofs();
    // Velocity components couple only through grad-div or the Newton term.
    const bool components_couple = parameters_.grad_div > 0 || (!parameters_.stokes && parameters_.newton);
    Table<2, DoFTools::Coupling> coupling(dim + 1, dim + 1);
    for (unsigned int c = 0; c <= dim; ++c)
      for (unsigned int d = 0; d <= dim; ++d)
        coupling[c][d] = (c == dim && d == dim) ? DoFTools::none :
                         (c == dim || d == dim || c == d || components_couple) ? DoFTools::always :
                                                                                DoFTools::none;
    BlockDynamicSparsityPattern dsp(relevant_partitioning_);
    // Dirichlet values change in time: build the pattern with hanging nodes only, so that
    // it stays valid when the boundary constraints are rebuilt.
    DoFTools::make_sparsity_pattern(dof_handler_, coupling, dsp, hanging_node_constraints_, false);
    // Constrained (hanging) pressure DoFs get a diagonal entry, although p does not couple to p.
    for (const auto i : relevant_dofs_)
      if (i >= n_u_)
        dsp.add(i, i);
    SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant_dofs_);
    system_matrix_.clear();
    system_matrix_.reinit(owned_partitioning_, dsp, comm);
    constant_velocity_values_.clear();
    component_block_adder_.clear();
    constant_terms_valid_ = false;
  }

  template <int dim>
  SteadySolveInfo NavierStokes<dim>::solve_steady(const double time)
  {
    steady_ = true;
    time_   = time;
    make_constraints(time);
    body_force_->set_time(time);
    SteadySolveInfo info;
    BlockVector     owned(owned_partitioning_, communicator());
    owned = solution_;
    constraints_.distribute(owned);
    // Inexact Newton (or Picard) in increment form: A(w) delta = b(w) - A(w) u, so that the
    // nonlinear residual can be driven far below the linear solver's relative tolerance.
    // A(u) u - b(u) is the same for the Picard and the Newton linearisation at u = w.
    BlockVector residual(owned_partitioning_, communicator()), increment(owned_partitioning_, communicator());
    for (unsigned int k = 0; k <= parameters_.nonlinear_max_iterations; ++k)
      {
        BlockVector convecting(owned_partitioning_, relevant_partitioning_, communicator());
        convecting = owned;
        // The first iteration is a Picard step: a Newton step from a flow that is still far
        // from the solution diverges easily.
        const Linearization linearization = parameters_.stokes ? Linearization::none :
                                            (parameters_.newton && k > 0) ? Linearization::newton :
                                                                            Linearization::oseen;
        // The last iteration assigned the residual to system_rhs_ (the linear solve's right-hand
        // side). Assembling into that vector again fails on more than one rank, in the matrix's
        // compress() (Trilinos error -1); a vector made anew from the partitioning takes the
        // assembly. Time steps never assign into system_rhs_ and are not affected.
        if (k > 0)
          system_rhs_.reinit(owned_partitioning_, communicator());
        assemble_system(convecting, linearization);
        system_matrix_.vmult(residual, owned);
        residual.sadd(-1.0, 1.0, system_rhs_);
        zero_constrained_entries(residual);
        zero_constrained_entries(system_rhs_);
        const double rhs_norm = system_rhs_.l2_norm();
        info.residual         = residual.l2_norm() / std::max(rhs_norm, 1e-300);
        if (info.residual <= parameters_.nonlinear_tolerance)
          {
            info.converged = true;
            break;
          }
        if (k == parameters_.nonlinear_max_iterations)
          break;
        system_rhs_ = residual;
        increment   = 0;
        // The increment need not be more accurate than the nonlinear tolerance asks.
        const auto linear = solve_linear(increment, hanging_node_constraints_, 0.1 * parameters_.nonlinear_tolerance * rhs_norm);
        owned += increment;
        info.linear_iterations += linear.iterations;
        info.nonlinear_iterations = k + 1;
      }
    solution_       = owned;
    old_solution_   = owned;
    older_solution_ = owned;
    return info;
  }

  template <int dim>
  void NavierStokes<dim>::execute_refinement()
  {
    triangulation_.prepare_coarsening_and_refinement();
    transfer_solutions_across([this]() { triangulation_.execute_coarsening_and_refinement(); });
  }

  template <int dim>
  void NavierStokes<dim>::execute_repartition()
  {
    transfer_solutions_across([this]() { triangulation_.repartition(); });
  }

  template <int dim>
  void NavierStokes<dim>::transfer_solutions_across(const std::function<void()> &change_mesh)
  {
    parallel::distributed::SolutionTransfer<dim, BlockVector> transfer(dof_handler_);
    const std::vector<const BlockVector *> in = {&solution_, &old_solution_, &older_solution_};
    transfer.prepare_for_coarsening_and_refinement(in);
    change_mesh();
    setup_dofs();
    std::vector<BlockVector> out(3, BlockVector(owned_partitioning_, communicator()));
    std::vector<BlockVector *> out_pointers = {&out[0], &out[1], &out[2]};
    transfer.interpolate(out_pointers);
    take_transferred_solutions(out);
  }

  template <int dim>
  void NavierStokes<dim>::take_transferred_solutions(std::vector<BlockVector> &transferred)
  {
    for (auto &v : transferred)
      hanging_node_constraints_.distribute(v);
    solution_       = transferred[0];
    old_solution_   = transferred[1];
    older_solution_ = transferred[2];
  }

  template <int dim>
  typename NavierStokes<dim>::History NavierStokes<dim>::history() const
  {
    return {solution_, old_solution_, older_solution_, time_, dt_, history_steps_};
  }

  template <int dim>
  void NavierStokes<dim>::restore(const History &history)
  {
    solution_       = history.solution;
    old_solution_   = history.old_solution;
    older_solution_ = history.older_solution;
    time_           = history.time;
    dt_             = history.dt;
    history_steps_  = history.history_steps;
  }

  template <int dim>
  void NavierStokes<dim>::save(const std::string &filename) const
  {
    parallel::distributed::SolutionTransfer<dim, BlockVector> transfer(dof_handler_);
    transfer.prepare_for_serialization(std::vector<const BlockVector *>{&solution_, &old_solution_, &older_solution_});
    triangulation_.save(filename);
  }

  template <int dim>
  void NavierStokes<dim>::load(const std::string &filename, const History &history)
  {
    try
      {
        triangulation_.load(filename);
      }
    catch (ExceptionBase &e)
      {
        std::ostringstream message;
        e.print_info(message);
        AssertThrow(false, ExcSceneError("The checkpoint mesh <" + filename + "> cannot be read: " + message.str()));
      }
    setup_dofs();
    parallel::distributed::SolutionTransfer<dim, BlockVector> transfer(dof_handler_);
    std::vector<BlockVector> in(3, BlockVector(owned_partitioning_, communicator()));
    std::vector<BlockVector *> pointers = {&in[0], &in[1], &in[2]};
    transfer.deserialize(pointers);
    take_transferred_solutions(in);
    time_          = history.time;
    dt_            = history.dt;
    history_steps_ = history.history_steps;
    make_constraints(time_);
  }

  template <int dim>
  std::vector<double> NavierStokes<dim>::fingerprint() const
  {
    // Norms need vectors without ghosts.
    std::vector<double> norms;
    BlockVector         owned(owned_partitioning_, communicator());
    for (const BlockVector *v : {&solution_, &old_solution_, &older_solution_})
      {
        owned = *v;
        norms.push_back(owned.l2_norm());
      }
    return norms;
  }

  template <int dim>
  TrilinosWrappers::MPI::Vector &NavierStokes<dim>::external_force()
  {
    return external_force_;
  }

  template <int dim>
  const CellGeometryCache<dim> &NavierStokes<dim>::cell_geometry() const
  {
    if (!cell_geometry_)
      cell_geometry_ = std::make_unique<CellGeometryCache<dim>>(*mapping_, dof_handler_,
                                                               QGauss<dim>(parameters_.velocity_degree + 1));
    return *cell_geometry_;
  }

  template <int dim>
  const typename NavierStokes<dim>::ForceLift &NavierStokes<dim>::force_lift(const types::boundary_id id) const
  {
    if (const auto found = force_lifts_.find(id); found != force_lifts_.end())
      return found->second;
    // s = 1 at the DoFs on boundary id, 0 elsewhere (the same scalar s for every component k;
    // taken from component 0).
    ComponentMask mask(dim + 1, false);
    mask.set(0, true);
    const IndexSet on_boundary = DoFTools::extract_boundary_dofs(dof_handler_, mask, {id});
    BlockVector    owned(owned_partitioning_, communicator());
    for (const auto i : on_boundary)
      if (dof_handler_.locally_owned_dofs().is_element(i))
        owned(i) = 1.0;
    owned.compress(VectorOperation::insert);
    hanging_node_constraints_.distribute(owned);
    ForceLift &lift = force_lifts_[id];
    lift.lift.reinit(owned_partitioning_, relevant_partitioning_, communicator());
    lift.lift = owned;
    std::vector<types::global_dof_index> dofs(fe_.n_dofs_per_cell());
    for (const auto &cell : dof_handler_.active_cell_iterators())
      if (cell->is_locally_owned() && cell->at_boundary())
        {
          cell->get_dof_indices(dofs);
          if (std::any_of(dofs.begin(), dofs.end(), [&](const auto i) { return lift.lift(i) != 0; }))
            lift.cells.push_back(cell);
        }
    return lift;
  }

  template <int dim>
  Tensor<1, dim> NavierStokes<dim>::boundary_force(const types::boundary_id id) const
  {
    const double rho = parameters_.density, mu = parameters_.viscosity, gamma = parameters_.grad_div;
    const FEValuesExtractors::Vector velocities(0);
    const FEValuesExtractors::Scalar pressure(dim);

    // Time derivative and convecting velocity exactly as in the last solve:
    // after a step, solution = u^{n+1}, old = u^n, older = u^{n-1}.
    const TimeDerivative d    = time_derivative();
    const bool           bdf2 = d.a_nm1 != 0;
    const double w_n       = steady_ ? 0.0 : (bdf2 ? 2.0 : 1.0);
    const double w_nm1     = bdf2 ? -1.0 : 0.0;
    const double w_self    = steady_ ? 1.0 : 0.0;

    Tensor<1, dim> force;
    if (!force_fe_values_) // its MappingQ data take longer to set up than the few cells to visit
      force_fe_values_ = std::make_unique<FEValues<dim>>(*mapping_, fe_, QGauss<dim>(parameters_.velocity_degree + 1),
                                                         update_values | update_gradients | update_quadrature_points |
                                                           update_JxW_values);
    FEValues<dim>        &fe_values = *force_fe_values_;
    const unsigned int    n_q       = fe_values.n_quadrature_points;
    VelocityAtPoints<dim> u(n_q), u_n(n_q), u_nm1(n_q), v(n_q);
    std::vector<double>   p(n_q);
    Vector<double>        f(dim);

    const ForceLift &lift = force_lift(id);
    Tensor<1, dim>   residual;
    for (const auto &cell : lift.cells)
      {
        fe_values.reinit(cell);
        v.evaluate(fe_values, lift.lift);
        u.evaluate(fe_values, solution_);
        u_n.evaluate(fe_values, old_solution_);
        u_nm1.evaluate(fe_values, older_solution_);
        fe_values[pressure].get_function_values(solution_, p);
        for (unsigned int q = 0; q < n_q; ++q)
          {
            Tensor<1, dim> r = rho * (d.a0 * u.value[q] - d.a_n * u_n.value[q] - d.a_nm1 * u_nm1.value[q]);
            if (!has_zero_body_force_)
              {
                body_force_->vector_value(fe_values.quadrature_point(q), f);
                for (unsigned int d = 0; d < dim; ++d)
                  r[d] -= f[d];
              }
            if (!parameters_.stokes)
              {
                const Tensor<1, dim> w      = w_self * u.value[q] + w_n * u_n.value[q] + w_nm1 * u_nm1.value[q];
                const double         div_w  = w_self * u.divergence[q] + w_n * u_n.divergence[q] + w_nm1 * u_nm1.divergence[q];
                r += rho * (u.gradient[q] * w + 0.5 * div_w * u.value[q]);
              }
            const double          s      = v.value[q][0];
            const Tensor<1, dim> &grad_s = v.gradient[q][0];
            // (r, e_k s) + mu (grad u, e_k grad s) + (gamma div u - p) d_k s, for each k
            const Tensor<1, dim> a = r * s + mu * (u.gradient[q] * grad_s) + (gamma * u.divergence[q] - p[q]) * grad_s;
            residual += a * fe_values.JxW(q);
          }
      }
    for (unsigned int k = 0; k < dim; ++k)
      force[k] = -Utilities::MPI::sum(residual[k], communicator());
    return force;
  }

  template class NavierStokes<2>;
  template class NavierStokes<3>;
} // namespace valsalva::fluid
