#include <valsalva/coupling/lagrangian_points.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values_extractors.h>
#include <deal.II/grid/reference_cell.h>

#include <cmath>

namespace valsalva::coupling
{
  using namespace dealii;

  namespace
  {
    /// n Gauss points per direction; on simplices a 3-point rule on 2^k sub-simplices, with
    /// 3 * 2^k >= n (QIteratedSimplex subdivides by powers of two).
    template <int dim>
    Quadrature<dim> element_rule(const bool simplex, const unsigned int n)
    {
      if (!simplex)
        return QGauss<dim>(n);
      if (n <= 3)
        return QGaussSimplex<dim>(n);
      unsigned int copies = 1;
      while (3 * copies < n)
        copies *= 2;
      return QIteratedSimplex<dim>(QGaussSimplex<dim>(3), copies);
    }
  } // namespace

  template <int dim>
  LagrangianPoints<dim>::LagrangianPoints(const structure::Part<dim> &part, const double point_density,
                                          const unsigned int min_points, const bool nodal)
    : part_(part)
    , point_density_(point_density)
    , min_points_(min_points == 0 ? part.discretisation().degree() + 1 : min_points)
    , nodal_(nodal)
  {
    const ReferenceCell reference = part.triangulation().begin_active()->reference_cell();
    const unsigned int  n_vertices = reference.n_vertices();
    if (reference.is_simplex())
      {
        for (unsigned int a = 0; a < n_vertices; ++a) // every vertex pair of a simplex is an edge
          for (unsigned int b = a + 1; b < n_vertices; ++b)
            edges_.push_back({{a, b}});
      }
    else
      for (unsigned int l = 0; l < GeometryInfo<dim>::lines_per_cell; ++l)
        edges_.push_back({{GeometryInfo<dim>::line_to_cell_vertices(l, 0), GeometryInfo<dim>::line_to_cell_vertices(l, 1)}});
    std::vector<Point<dim>> unit_points;
    for (unsigned int v = 0; v < n_vertices; ++v)
      unit_points.push_back(reference.template vertex<dim>(v));
    for (const auto &e : edges_)
      unit_points.push_back(0.5 * (unit_points[e[0]] + unit_points[e[1]]));
    edge_values_ = std::make_unique<FEValues<dim>>(part.mapping(), part.fe(), Quadrature<dim>(unit_points),
                                                   update_values | update_quadrature_points);
    if (nodal_)
      find_owned_nodes();
  }

  template <int dim>
  void LagrangianPoints<dim>::find_owned_nodes()
  {
    // The DoFs of one node are the dim shape functions with the same index within the base
    // element (FESystem of dim scalar Lagrange elements); each owned node is met on an owned cell.
    const auto        &fe = part_.fe();
    const unsigned int n  = fe.n_dofs_per_cell();
    FEValues<dim>      support(part_.mapping(), fe, Quadrature<dim>(fe.get_unit_support_points()), update_quadrature_points);
    std::vector<types::global_dof_index> dofs(n);
    const IndexSet                      &owned = part_.locally_owned_dofs();
    std::vector<bool>                    seen(owned.n_elements(), false);
    for (const auto &cell : part_.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          support.reinit(cell);
          cell->get_dof_indices(dofs);
          for (unsigned int i = 0; i < n; ++i)
            {
              const auto [component, index] = fe.system_to_component_index(i);
              if (component != 0 || !owned.is_element(dofs[i]) || seen[owned.index_within_set(dofs[i])])
                continue;
              std::array<types::global_dof_index, dim> node;
              for (unsigned int j = 0; j < n; ++j)
                if (fe.system_to_component_index(j).second == index)
                  node[fe.system_to_component_index(j).first] = dofs[j];
              seen[owned.index_within_set(dofs[i])] = true;
              node_dofs_.push_back(node);
              reference_nodes_.push_back(support.quadrature_point(i));
            }
        }
    weights_.assign(node_dofs_.size(), 1.0);
  }

  template <int dim>
  FEValues<dim> &LagrangianPoints<dim>::fe_values(const unsigned int n) const
  {
    auto &slot = fe_values_[n];
    if (!slot)
      slot = std::make_unique<FEValues<dim>>(part_.mapping(), part_.fe(),
                                             element_rule<dim>(part_.discretisation().simplex(), n),
                                             update_values | update_quadrature_points | update_JxW_values);
    return *slot;
  }

  template <int dim>
  std::vector<double> LagrangianPoints<dim>::longest_edges(const TrilinosWrappers::MPI::Vector &d) const
  {
    const FEValuesExtractors::Vector   displacement(0);
    const unsigned int                 n_vertices = edge_values_->n_quadrature_points - edges_.size();
    std::vector<Tensor<1, dim>>        d_values(edge_values_->n_quadrature_points);
    std::vector<double>                result;
    for (const auto &cell : part_.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          edge_values_->reinit(cell);
          (*edge_values_)[displacement].get_function_values(d, d_values);
          auto chi = [&](const unsigned int q) { return edge_values_->quadrature_point(q) + d_values[q]; };
          double longest = 0;
          for (unsigned int e = 0; e < edges_.size(); ++e)
            {
              const Point<dim> mid = chi(n_vertices + e);
              longest = std::max(longest, chi(edges_[e][0]).distance(mid) + mid.distance(chi(edges_[e][1])));
            }
          result.push_back(longest);
        }
    return result;
  }

  template <int dim>
  bool LagrangianPoints<dim>::update(const TrilinosWrappers::MPI::Vector &d, const double dx)
  {
    if (nodal_)
      {
        const bool first = Utilities::MPI::logical_or(positions_.empty() && !node_dofs_.empty(), part_.comm());
        if (first)
          {
            // The gap is reported once, at the start; neighbouring nodes of a quadratic
            // element's edge are half an edge apart.
            double largest = 0;
            for (const double e : longest_edges(d))
              largest = std::max(largest, e / part_.discretisation().degree());
            largest_node_gap_ = Utilities::MPI::max(largest, part_.comm()) / dx;
          }
        positions_.resize(node_dofs_.size());
        for (unsigned int k = 0; k < node_dofs_.size(); ++k)
          for (unsigned int c = 0; c < dim; ++c)
            positions_[k][c] = reference_nodes_[k][c] + d[node_dofs_[k][c]];
        return first;
      }
    const std::vector<double> edges = longest_edges(d);
    std::vector<unsigned int> rule(edges.size());
    for (unsigned int c = 0; c < edges.size(); ++c)
      rule[c] = std::max(min_points_, static_cast<unsigned int>(std::ceil(point_density_ * edges[c] / dx - 1e-12)));
    const bool changed = Utilities::MPI::logical_or(rule != rule_, part_.comm());
    rule_              = rule;

    positions_.clear();
    weights_.clear();
    const FEValuesExtractors::Vector displacement(0);
    std::vector<Tensor<1, dim>>      d_values;
    unsigned int                     c = 0;
    for (const auto &cell : part_.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          auto &values = fe_values(rule_[c++]);
          values.reinit(cell);
          d_values.resize(values.n_quadrature_points);
          values[displacement].get_function_values(d, d_values);
          for (unsigned int q = 0; q < values.n_quadrature_points; ++q)
            {
              positions_.push_back(values.quadrature_point(q) + d_values[q]);
              weights_.push_back(values.JxW(q));
            }
        }
    return changed;
  }

  template <int dim>
  std::pair<unsigned int, unsigned int> LagrangianPoints<dim>::rule_range() const
  {
    if (nodal_)
      return {1, 1};
    unsigned int lo = rule_.empty() ? 0 : *std::min_element(rule_.begin(), rule_.end());
    unsigned int hi = rule_.empty() ? 0 : *std::max_element(rule_.begin(), rule_.end());
    return {Utilities::MPI::min(rule_.empty() ? 1000u : lo, part_.comm()), Utilities::MPI::max(hi, part_.comm())};
  }

  template <int dim>
  std::vector<Tensor<1, dim>> LagrangianPoints<dim>::evaluate(const TrilinosWrappers::MPI::Vector &field) const
  {
    const FEValuesExtractors::Vector vector(0);
    std::vector<Tensor<1, dim>>      result, cell_values;
    if (nodal_)
      {
        result.resize(node_dofs_.size());
        for (unsigned int k = 0; k < node_dofs_.size(); ++k)
          for (unsigned int c = 0; c < dim; ++c)
            result[k][c] = field[node_dofs_[k][c]];
        return result;
      }
    result.reserve(positions_.size());
    unsigned int c = 0;
    for (const auto &cell : part_.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          auto &values = fe_values(rule_[c++]);
          values.reinit(cell);
          cell_values.resize(values.n_quadrature_points);
          values[vector].get_function_values(field, cell_values);
          result.insert(result.end(), cell_values.begin(), cell_values.end());
        }
    return result;
  }

  template <int dim>
  void LagrangianPoints<dim>::assemble(const std::vector<Tensor<1, dim>> &point_values,
                                       TrilinosWrappers::MPI::Vector     &b) const
  {
    AssertDimension(point_values.size(), positions_.size());
    b = 0;
    if (nodal_)
      {
        for (unsigned int k = 0; k < node_dofs_.size(); ++k)
          for (unsigned int c = 0; c < dim; ++c)
            b[node_dofs_[k][c]] = point_values[k][c];
        b.compress(VectorOperation::insert);
        return;
      }
    const FEValuesExtractors::Vector             vector(0);
    const unsigned int                           n = part_.fe().n_dofs_per_cell();
    Vector<double>                               cell_b(n);
    std::vector<types::global_dof_index>         dofs(n);
    unsigned int                                 c = 0, l = 0;
    for (const auto &cell : part_.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          auto &values = fe_values(rule_[c++]);
          values.reinit(cell);
          cell_b = 0;
          for (unsigned int q = 0; q < values.n_quadrature_points; ++q, ++l)
            for (unsigned int i = 0; i < n; ++i)
              cell_b(i) += values[vector].value(i, q) * point_values[l] * weights_[l];
          cell->get_dof_indices(dofs);
          b.add(dofs, cell_b);
        }
    b.compress(VectorOperation::add);
  }

  template class LagrangianPoints<2>;
  template class LagrangianPoints<3>;
} // namespace valsalva::coupling
