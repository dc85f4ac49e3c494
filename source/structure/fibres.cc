#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/structure/fibres.h>

#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/numerics/vector_tools.h>

namespace valsalva::structure
{
  using namespace dealii;

  namespace
  {
    Tensor<1, 3> parse_direction(const std::string &entry, const std::string &value)
    {
      const auto   parts = split_and_trim(value, ',');
      Tensor<1, 3> v;
      try
        {
          AssertThrow(parts.size() == 3, ExcMessage(""));
          for (unsigned int i = 0; i < 3; ++i)
            v[i] = std::stod(parts[i]);
        }
      catch (...)
        {
          AssertThrow(false, ExcInvalidEntry(entry, value, "give three numbers x, y, z"));
        }
      AssertThrow(v.norm() > 0, ExcInvalidEntry(entry, value, "the direction must not be zero"));
      return v / v.norm();
    }

    std::set<types::boundary_id> id_set(const std::string &entry, const std::string &value)
    {
      const auto ids = parse_boundary_ids(entry, value);
      return {ids.begin(), ids.end()};
    }
  } // namespace

  void FibreParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("Source", "none", Patterns::Selection("none|constant|Poisson"),
                      "none (no fibre law), constant (the directions below) or Poisson (the paper's "
                      "rule-based construction on the ids below).");
    prm.declare_entry("Mean fibre direction", "1, 0, 0", Patterns::Anything(), "Constant fibres: v1.");
    prm.declare_entry("In-layer normal", "0, 1, 0", Patterns::Anything(),
                      "Constant fibres: v2 (made orthogonal to v1); v3 = v1 x v2.");
    prm.declare_entry("Attachment ids", "1", Patterns::Anything(), "Poisson: u = 0 on these boundary ids.");
    prm.declare_entry("Free edge ids", "2", Patterns::Anything(), "Poisson: u = 1 on these boundary ids.");
    prm.declare_entry("Ventricular face ids", "3", Patterns::Anything(), "Poisson: v = 0 on these boundary ids.");
    prm.declare_entry("Aortic face ids", "4", Patterns::Anything(), "Poisson: v = 1 on these boundary ids.");
  }

  void FibreParameters::parse_parameters(ParameterHandler &prm, const std::string &path)
  {
    source = prm.get("Source");
    if (source == "constant")
      {
        mean_direction  = parse_direction(path + "/Mean fibre direction", prm.get("Mean fibre direction"));
        in_layer_normal = parse_direction(path + "/In-layer normal", prm.get("In-layer normal"));
        in_layer_normal -= (in_layer_normal * mean_direction) * mean_direction;
        AssertThrow(in_layer_normal.norm() > 1e-6,
                    ExcInvalidEntry(path + "/In-layer normal", prm.get("In-layer normal"), "it must not be parallel to the mean fibre direction"));
        in_layer_normal /= in_layer_normal.norm();
      }
    if (source == "Poisson")
      {
        attachment_ids  = id_set(path + "/Attachment ids", prm.get("Attachment ids"));
        free_edge_ids   = id_set(path + "/Free edge ids", prm.get("Free edge ids"));
        ventricular_ids = id_set(path + "/Ventricular face ids", prm.get("Ventricular face ids"));
        aortic_ids      = id_set(path + "/Aortic face ids", prm.get("Aortic face ids"));
      }
  }

  FibreParameters FibreParameters::idealised_leaflet()
  {
    FibreParameters p;
    p.source          = "Poisson";
    p.attachment_ids  = {1};
    p.free_edge_ids   = {2};
    p.ventricular_ids = {3};
    p.aortic_ids      = {4};
    return p;
  }

  template <int dim>
  FibreField<dim>::FibreField(const Part<dim> &part, const FibreParameters &parameters)
    : part_(part)
    , parameters_(parameters)
    , scalar_dofs_(part.triangulation())
  {
    if (parameters.source != "Poisson")
      return;
    AssertThrow(dim == 3, ExcSceneError("Poisson fibres need a 3d part (part " + part.name() + ")."));
    const std::set<types::boundary_id> mesh_ids = collect_boundary_ids(part.triangulation());
    for (const auto *ids : {&parameters.attachment_ids, &parameters.free_edge_ids, &parameters.ventricular_ids,
                            &parameters.aortic_ids})
      for (const auto id : *ids)
        AssertThrow(mesh_ids.count(id),
                    ExcSceneError("Part " + part.name() + ", Fibres: the boundary id " + std::to_string(id) +
                                  " is not on the part's mesh (its ids: " + format_boundary_ids(mesh_ids) + ")."));
    scalar_fe_ = part.scalar_fe();
    scalar_dofs_.distribute_dofs(*scalar_fe_);
    u_ = solve_laplace(parameters.attachment_ids, parameters.free_edge_ids);
    v_ = solve_laplace(parameters.ventricular_ids, parameters.aortic_ids);
  }

  template <int dim>
  TrilinosWrappers::MPI::Vector FibreField<dim>::solve_laplace(const std::set<types::boundary_id> &zero_ids,
                                                               const std::set<types::boundary_id> &one_ids)
  {
    const MPI_Comm  comm     = part_.comm();
    const IndexSet  owned    = scalar_dofs_.locally_owned_dofs();
    const IndexSet  relevant = DoFTools::extract_locally_relevant_dofs(scalar_dofs_);
    AffineConstraints<double> constraints(relevant);
    for (const auto id : zero_ids)
      VectorTools::interpolate_boundary_values(part_.mapping(), scalar_dofs_, id, Functions::ZeroFunction<dim>(), constraints);
    for (const auto id : one_ids)
      VectorTools::interpolate_boundary_values(part_.mapping(), scalar_dofs_, id, Functions::ConstantFunction<dim>(1.0), constraints);
    constraints.close();

    DynamicSparsityPattern dsp(relevant);
    DoFTools::make_sparsity_pattern(scalar_dofs_, dsp, constraints, false);
    SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant);
    TrilinosWrappers::SparseMatrix matrix;
    matrix.reinit(owned, owned, dsp, comm);
    TrilinosWrappers::MPI::Vector rhs(owned, comm), solution(owned, comm);

    FEValues<dim>      fe_values(part_.mapping(), *scalar_fe_, part_.quadrature(), update_gradients | update_JxW_values);
    const unsigned int n = scalar_fe_->n_dofs_per_cell();
    FullMatrix<double> local(n, n);
    Vector<double>     local_rhs(n);
    std::vector<types::global_dof_index> dofs(n);
    for (const auto &cell : scalar_dofs_.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          local = 0;
          local_rhs = 0;
          for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
            for (unsigned int i = 0; i < n; ++i)
              for (unsigned int j = 0; j < n; ++j)
                local(i, j) += fe_values.shape_grad(i, q) * fe_values.shape_grad(j, q) * fe_values.JxW(q);
          cell->get_dof_indices(dofs);
          constraints.distribute_local_to_global(local, local_rhs, dofs, matrix, rhs);
        }
    matrix.compress(VectorOperation::add);
    rhs.compress(VectorOperation::add);

    TrilinosWrappers::PreconditionAMG amg;
    amg.initialize(matrix);
    SolverControl                           control(1000, 1e-12 * rhs.l2_norm());
    SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
    cg.solve(matrix, solution, rhs, amg);
    constraints.distribute(solution);
    TrilinosWrappers::MPI::Vector ghosted(owned, relevant, comm);
    ghosted = solution;
    return ghosted;
  }

  template <int dim>
  const std::vector<std::vector<FibreFrame>> &FibreField<dim>::frames(const Quadrature<dim> &quadrature) const
  {
    for (const auto &entry : cache_)
      if (entry.first == &quadrature)
        return entry.second;
    std::vector<std::vector<FibreFrame>> table(part_.triangulation().n_active_cells());
    if (parameters_.source == "constant")
      {
        const FibreFrame frame{parameters_.mean_direction, parameters_.in_layer_normal,
                               cross_product_3d(parameters_.mean_direction, parameters_.in_layer_normal)};
        for (const auto &cell : part_.triangulation().active_cell_iterators())
          if (cell->is_locally_owned())
            table[cell->active_cell_index()].assign(quadrature.size(), frame);
      }
    else if (parameters_.source == "Poisson")
      {
        FEValues<dim> fe_values(part_.mapping(), *scalar_fe_, quadrature, update_gradients);
        std::vector<Tensor<1, dim>> grad_u(quadrature.size()), grad_v(quadrature.size());
        for (const auto &cell : scalar_dofs_.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              fe_values.reinit(cell);
              fe_values.get_function_gradients(u_, grad_u);
              fe_values.get_function_gradients(v_, grad_v);
              auto &frames = table[cell->active_cell_index()];
              frames.resize(quadrature.size());
              for (unsigned int q = 0; q < quadrature.size(); ++q)
                {
                  Tensor<1, 3> gu, gv;
                  for (unsigned int d = 0; d < dim; ++d)
                    {
                      gu[d] = grad_u[q][d];
                      gv[d] = grad_v[q][d];
                    }
                  Tensor<1, 3> v1 = cross_product_3d(gu, gv);
                  AssertThrow(v1.norm() > 1e-12 * gu.norm() * gv.norm() && gv.norm() > 0,
                              ExcSceneError("Part " + part_.name() + ": grad u and grad v are parallel at a point of cell " +
                                            std::to_string(cell->active_cell_index()) +
                                            "; check the fibre boundary ids (the attachment/free edge and the two faces)."));
                  v1 /= v1.norm();
                  const Tensor<1, 3> v3 = gv / gv.norm();
                  frames[q]             = {v1, cross_product_3d(v3, v1), v3};
                }
            }
      }
    cache_.emplace_back(&quadrature, std::move(table));
    return cache_.back().second;
  }

  template <int dim>
  FibreFrame FibreField<dim>::cell_average(const unsigned int index) const
  {
    const auto  &frames = this->frames(part_.quadrature())[index];
    Tensor<1, 3> v1, v3;
    for (const auto &f : frames)
      {
        v1 += f.v1;
        v3 += f.v3;
      }
    v1 /= v1.norm();
    v3 -= (v3 * v1) * v1;
    v3 /= v3.norm();
    return {v1, cross_product_3d(v3, v1), v3};
  }

  template class FibreField<2>;
  template class FibreField<3>;
} // namespace valsalva::structure
