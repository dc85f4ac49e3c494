#include <valsalva/base/exceptions.h>
#include <valsalva/structure/quasi_static_solver.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/function.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/numerics/vector_tools.h>

#include <cmath>
#include <iomanip>
#include <sstream>

namespace valsalva::structure
{
  using namespace dealii;

  void QuasiStaticParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("Load steps", "10", Patterns::Integer(1), "Equal load increments from 0 to full load.");
    prm.declare_entry("Initial increment", "0", Patterns::Double(0, 1),
                      "The first load increment as a fraction of the full load (0: 1/Load steps). "
                      "Increments double after each step that needs no cut-back, up to 1/Load steps: "
                      "a thin, soft part (a leaflet) needs a small first increment.");
    prm.declare_entry("Max Newton iterations", "25", Patterns::Integer(1), "Per load step, before a cut-back.");
    prm.declare_entry("Relative tolerance", "1e-10", Patterns::Double(0),
                      "Newton stops when the residual norm is below this times the largest first residual norm of the load steps so far ...");
    prm.declare_entry("Absolute tolerance", "1e-8", Patterns::Double(0), "... or below this (dyn).");
    prm.declare_entry("Max cut-backs", "6", Patterns::Integer(0),
                      "A load step that fails is retried with half the increment, at most this many times.");
    prm.declare_entry("Line search", "true", Patterns::Bool(),
                      "Halve a Newton step (up to 6 times) that would invert an element.");
    prm.declare_entry("Linear solver", "direct", Patterns::Selection("direct|klu|iterative"),
                      "direct: multifrontal sparse LU (MUMPS through Amesos; parallel, fast on 3D meshes); "
                      "klu: sparse LU (Amesos KLU; serial, slow on 3D P2 meshes); iterative: GMRES with "
                      "algebraic multigrid (fails on thin leaflets).");
  }

  void QuasiStaticParameters::parse_parameters(ParameterHandler &prm, const std::string &)
  {
    load_steps         = prm.get_integer("Load steps");
    initial_increment  = prm.get_double("Initial increment");
    max_iterations     = prm.get_integer("Max Newton iterations");
    relative_tolerance = prm.get_double("Relative tolerance");
    absolute_tolerance = prm.get_double("Absolute tolerance");
    max_cutbacks       = prm.get_integer("Max cut-backs");
    line_search        = prm.get_bool("Line search");
    linear_solver      = prm.get("Linear solver");
  }

  namespace
  {
    /// Load steps from @p lambda to full load with increments that double up to @p nominal.
    unsigned int planned_steps(double lambda, double increment, const double nominal)
    {
      unsigned int n = 0;
      for (; lambda < 1.0 - 1e-12; ++n)
        {
          lambda    = std::min(1.0, lambda + increment);
          increment = std::min(nominal, 2.0 * increment);
        }
      return n;
    }
  } // namespace

  template <int dim>
  QuasiStaticSolver<dim>::QuasiStaticSolver(Part<dim> &part, const ElasticForces<dim> &forces,
                                            const PartBoundaryConditions &conditions,
                                            const QuasiStaticParameters  &parameters)
    : part_(part)
    , forces_(forces)
    , conditions_(conditions)
    , parameters_(parameters)
  {
    // The axis of each symmetry plane, from the reference normals of its faces.
    FEFaceValues<dim> face_values(part.mapping(), part.fe(), part.face_quadrature(), update_normal_vectors);
    const auto        symmetry_ids = conditions.ids_of_type("symmetry");
    std::map<types::boundary_id, Tensor<1, dim>> normal_sum;
    std::map<types::boundary_id, bool>           aligned;
    for (const auto id : symmetry_ids)
      aligned[id] = true;
    for (const auto &cell : part.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary() && symmetry_ids.count(cell->face(f)->boundary_id()))
            {
              face_values.reinit(cell, f);
              const Tensor<1, dim> n = face_values.normal_vector(0);
              const auto           id = cell->face(f)->boundary_id();
              normal_sum[id] += n;
              unsigned int axis = 0;
              for (unsigned int a = 1; a < dim; ++a)
                if (std::abs(n[a]) > std::abs(n[axis]))
                  axis = a;
              if (std::abs(std::abs(n[axis]) - 1.0) > 1e-8)
                aligned[id] = false;
            }
    for (const auto id : symmetry_ids)
      {
        Tensor<1, dim> sum;
        for (unsigned int a = 0; a < dim; ++a)
          sum[a] = Utilities::MPI::sum(normal_sum[id][a], part.comm());
        const bool ok = Utilities::MPI::min(aligned[id] ? 1 : 0, part.comm()) == 1;
        unsigned int axis = 0;
        for (unsigned int a = 1; a < dim; ++a)
          if (std::abs(sum[a]) > std::abs(sum[axis]))
            axis = a;
        // Faces normal to one axis but on both sides of the part sum to zero: not a plane.
        AssertThrow(ok && sum.norm() > 0,
                    ExcSceneError("Part " + part.name() + ", Boundary " + std::to_string(id) +
                                  ": a symmetry condition needs a plane face normal to a coordinate axis "
                                  "(its normal component of d is held at zero); use fixed or displacement instead."));
        symmetry_axis_[id] = axis;
      }

    make_constraints(0.0, homogeneous_);
    DynamicSparsityPattern dsp(part.locally_relevant_dofs());
    DoFTools::make_sparsity_pattern(part.dof_handler(), dsp, homogeneous_, false);
    SparsityTools::distribute_sparsity_pattern(dsp, part.locally_owned_dofs(), part.comm(), part.locally_relevant_dofs());
    tangent_.reinit(part.locally_owned_dofs(), part.locally_owned_dofs(), dsp, part.comm());
  }

  template <int dim>
  void QuasiStaticSolver<dim>::make_constraints(const double lambda, AffineConstraints<double> &constraints) const
  {
    constraints.clear();
    constraints.reinit(part_.locally_relevant_dofs());
    const auto &dofs    = part_.dof_handler();
    const auto &mapping = part_.mapping();
    // A DoF constrained by two conditions keeps the first: fixed, then displacement, then symmetry.
    for (const auto id : conditions_.ids_of_type("fixed"))
      VectorTools::interpolate_boundary_values(mapping, dofs, id, Functions::ZeroFunction<dim>(dim), constraints);
    for (const auto id : conditions_.ids_of_type("displacement"))
      {
        const auto     &given = conditions_.conditions.at(id).displacement;
        std::vector<bool> mask(dim, false);
        Vector<double>  values(dim);
        for (unsigned int c = 0; c < dim; ++c)
          if (given[c])
            {
              mask[c]   = true;
              values[c] = lambda * *given[c];
            }
        VectorTools::interpolate_boundary_values(mapping, dofs, id, Functions::ConstantFunction<dim>(values), constraints,
                                                 ComponentMask(mask));
      }
    for (const auto &[id, axis] : symmetry_axis_)
      {
        std::vector<bool> mask(dim, false);
        mask[axis] = true;
        VectorTools::interpolate_boundary_values(mapping, dofs, id, Functions::ZeroFunction<dim>(dim), constraints,
                                                 ComponentMask(mask));
      }
    constraints.close();
  }

  template <int dim>
  double QuasiStaticSolver<dim>::residual_norm(const TrilinosWrappers::MPI::Vector &d, const double lambda,
                                               const AffineConstraints<double> &constraints,
                                               TrilinosWrappers::MPI::Vector &r, TrilinosWrappers::SparseMatrix *K) const
  {
    part_.set_displacement(d);
    const double energy = forces_.assemble(part_.displacement(), part_.velocity(), lambda, constraints, r, K);
    return std::isfinite(energy) ? r.l2_norm() : std::numeric_limits<double>::quiet_NaN();
  }

  template <int dim>
  void QuasiStaticSolver<dim>::solve_linear(const TrilinosWrappers::SparseMatrix &K, TrilinosWrappers::MPI::Vector &x,
                                            const TrilinosWrappers::MPI::Vector &b) const
  {
    if (parameters_.linear_solver != "iterative")
      {
        SolverControl                  control(1, 0);
        const std::string              package = parameters_.linear_solver == "klu" ? "Amesos_Klu" : "Amesos_Mumps";
        TrilinosWrappers::SolverDirect solver(control, TrilinosWrappers::SolverDirect::AdditionalData(false, package));
        solver.solve(K, x, b);
        return;
      }
    TrilinosWrappers::PreconditionAMG                 amg;
    TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic              = true;
    data.higher_order_elements = part_.discretisation().degree() > 1;
    DoFTools::extract_constant_modes(part_.dof_handler(), ComponentMask(dim, true), data.constant_modes);
    amg.initialize(K, data);
    SolverControl                                   control(1000, 1e-12 * b.l2_norm());
    SolverGMRES<TrilinosWrappers::MPI::Vector>      gmres(control, SolverGMRES<TrilinosWrappers::MPI::Vector>::AdditionalData(100));
    x = 0;
    gmres.solve(K, x, b, amg);
  }

  template <int dim>
  bool QuasiStaticSolver<dim>::newton(const double lambda, LoadStepRecord &record)
  {
    // The first iteration lifts the prescribed displacements from their current to their new
    // values through the linearised system (so that the interior follows them); later
    // iterations keep them (homogeneous constraints). The solver finds x = -delta.
    AffineConstraints<double> prescribed, lift(part_.locally_relevant_dofs());
    make_constraints(lambda, prescribed);
    for (const auto &line : prescribed.get_lines())
      {
        lift.add_line(line.index);
        lift.set_inhomogeneity(line.index, part_.displacement()[line.index] - line.inhomogeneity);
      }
    lift.close();

    TrilinosWrappers::MPI::Vector d = part_.make_vector(), r = part_.make_vector(), delta = part_.make_vector(),
                                  trial = part_.make_vector();
    d                               = part_.displacement();
    record.residual_norms.clear();
    double norm = residual_norm(d, lambda, lift, r, &tangent_);
    for (unsigned int k = 0;; ++k)
      {
        record.residual_norms.push_back(norm);
        if (!std::isfinite(norm))
          return false;
        // Relative to the largest first residual of any step so far (the load's scale: a tiny
        // increment must not ask for more than round-off allows), and accepted at the round-off
        // floor once three iterations stop gaining.
        load_scale_ = std::max(load_scale_, record.residual_norms.front());
        if (norm <= std::max(parameters_.relative_tolerance * load_scale_, parameters_.absolute_tolerance))
          return true;
        if (k >= 3 && norm < 1e-8 * load_scale_ && norm > 0.5 * record.residual_norms[k - 3])
          return true;
        // Out of iterations, or still above the step's first residual after six: cut back now
        // rather than spend the remaining iterations.
        if (k == parameters_.max_iterations || (k >= 6 && norm > record.residual_norms.front()))
          return false;
        try
          {
            solve_linear(tangent_, delta, r);
          }
        catch (std::exception &)
          {
            return false; // a singular tangent: cut back
          }
        (k == 0 ? lift : homogeneous_).distribute(delta);
        delta *= -1.0;
        double alpha = 1.0, trial_norm = 0;
        for (unsigned int halving = 0;; ++halving)
          {
            trial = d;
            trial.add(alpha, delta);
            trial_norm = residual_norm(trial, lambda, homogeneous_, r, nullptr);
            // Backtrack only from invalid states: the residual norm mixes the stiff volumetric and
            // the soft bending modes of a thin part and is a poor merit function (a full Newton
            // step that raises it is often the right one).
            if (!parameters_.line_search || halving == 6 || std::isfinite(trial_norm))
              break;
            alpha *= 0.5;
          }
        d    = trial;
        norm = residual_norm(d, lambda, homogeneous_, r, &tangent_);
      }
  }

  template <int dim>
  void QuasiStaticSolver<dim>::report(const double lambda, LoadStepRecord &record) const
  {
    TrilinosWrappers::MPI::Vector r = part_.make_vector(), raw = part_.make_vector();
    record.energy = forces_.assemble(part_.displacement(), part_.velocity(), lambda, homogeneous_, r, nullptr, &raw);
    FEFaceValues<dim> face_values(part_.mapping(), part_.fe(), part_.face_quadrature(),
                                  update_values | update_quadrature_points | update_JxW_values);
    const FEValuesExtractors::Vector     displacement(0);
    std::vector<Tensor<1, dim>>          d_values(part_.face_quadrature().size());
    for (const auto id : conditions_.report_ids)
      {
        double         area = 0;
        Tensor<1, dim> d_integral, X_integral, force;
        for (const auto &cell : part_.dof_handler().active_cell_iterators())
          if (cell->is_locally_owned())
            for (const unsigned int f : cell->face_indices())
              if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == id)
                {
                  face_values.reinit(cell, f);
                  face_values[displacement].get_function_values(part_.displacement(), d_values);
                  for (unsigned int q = 0; q < face_values.n_quadrature_points; ++q)
                    {
                      area += face_values.JxW(q);
                      d_integral += d_values[q] * face_values.JxW(q);
                      X_integral += face_values.quadrature_point(q) * face_values.JxW(q);
                    }
                }
        for (unsigned int c = 0; c < dim; ++c)
          {
            std::vector<bool> mask(dim, false);
            mask[c] = true;
            const IndexSet on_face = DoFTools::extract_boundary_dofs(part_.dof_handler(), ComponentMask(mask), {id});
            for (const auto i : on_face)
              if (part_.locally_owned_dofs().is_element(i))
                force[c] += raw[i];
          }
        BoundaryReport b;
        b.area = Utilities::MPI::sum(area, part_.comm());
        for (unsigned int c = 0; c < dim; ++c)
          {
            b.force[c]             = Utilities::MPI::sum(force[c], part_.comm());
            b.mean_displacement[c] = Utilities::MPI::sum(d_integral[c], part_.comm()) / b.area;
            b.mean_position[c]     = Utilities::MPI::sum(X_integral[c], part_.comm()) / b.area;
          }
        record.boundaries[id] = b;
      }
  }

  template <int dim>
  std::vector<LoadStepRecord> QuasiStaticSolver<dim>::solve(const std::function<void(const LoadStepRecord &)> &after_step)
  {
    ConditionalOStream          pcout(std::cout, Utilities::MPI::this_mpi_process(part_.comm()) == 0);
    std::vector<LoadStepRecord> records;
    const double                nominal = 1.0 / parameters_.load_steps;
    double lambda = 0, increment = parameters_.initial_increment > 0 ? std::min(parameters_.initial_increment, nominal) : nominal;
    TrilinosWrappers::MPI::Vector start = part_.make_vector();
    for (unsigned int step = 1; lambda < 1.0 - 1e-12; ++step)
      {
        start = part_.displacement();
        LoadStepRecord record;
        record.step = step;
        double target = std::min(1.0, lambda + increment);
        while (!newton(target, record))
          {
            std::ostringstream history;
            for (const double n : record.residual_norms)
              history << ' ' << std::setprecision(3) << n;
            AssertThrow(record.cutbacks < parameters_.max_cutbacks && increment > 1e-6 * nominal,
                        ExcSceneError("Part " + part_.name() + ": Newton's method failed at load factor " +
                                      std::to_string(target) + " after " + std::to_string(record.cutbacks) +
                                      " cut-backs (last residual norms:" + history.str() +
                                      "). Try more Load steps or Max cut-backs, or check the constraints: a part "
                                      "that is free to move rigidly has no equilibrium."));
            part_.set_displacement(start);
            increment = 0.5 * (target - lambda);
            target    = lambda + increment;
            ++record.cutbacks;
            pcout << "  part " << part_.name() << ": cut-back to load factor " << target << '\n';
          }
        record.load_factor = target;
        if (record.cutbacks == 0)
          increment = std::min(nominal, 2.0 * increment);
        record.steps_left = planned_steps(target, increment, nominal);
        report(target, record);
        after_step(record);
        records.push_back(record);
        lambda = target;
      }
    return records;
  }

  template class QuasiStaticSolver<2>;
  template class QuasiStaticSolver<3>;
} // namespace valsalva::structure
