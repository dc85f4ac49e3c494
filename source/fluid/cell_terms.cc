#include <valsalva/fluid/cell_terms.h>

namespace valsalva::fluid
{
  using namespace dealii;

  template <int dim>
  MomentumCellTerms<dim>::MomentumCellTerms(const FESystem<dim> &fe, const CellGeometryCache<dim> &geometry,
                                            const Coefficients &coefficients)
    : coefficients_(coefficients)
    , geometry_(geometry)
    , n_(fe.n_dofs_per_cell())
    , n_q_(geometry.n_quadrature_points())
    , n_scalar_(fe.base_element(0).n_dofs_per_cell())
    , shapes_of_(dim + 1)
    , dofs_(n_)
    , local_values_(dim * n_scalar_)
    , phi_(n_q_, n_)
    , reference_grad_phi_(n_q_, n_)
    , scalar_phi_(n_q_, n_scalar_)
    , scalar_grad_phi_(n_q_, n_scalar_)
    , grad_phi_(n_q_, n_)
    , w_(n_q_)
    , history_(n_q_)
    , grad_w_(n_q_)
    , div_w_(n_q_)
    , convection_reaction_(n_scalar_)
  {
    for (unsigned int c = 0; c < dim; ++c)
      shapes_of_[c].resize(n_scalar_);
    for (unsigned int i = 0; i < n_; ++i)
      {
        const auto [component, base_index] = fe.system_to_component_index(i);
        if (component < dim)
          shapes_of_[component][base_index] = i;
        else
          shapes_of_[dim].push_back(i);
      }
    // Lagrange elements: the mapped values are the reference values; gradients are mapped
    // covariantly in reinit().
    for (unsigned int q = 0; q < n_q_; ++q)
      for (unsigned int k = 0; k < n_; ++k)
        {
          phi_(q, k)                = fe.shape_value(k, geometry.quadrature().point(q));
          reference_grad_phi_(q, k) = fe.shape_grad(k, geometry.quadrature().point(q));
        }
    for (unsigned int q = 0; q < n_q_; ++q)
      for (unsigned int a = 0; a < n_scalar_; ++a)
        scalar_phi_(q, a) = phi_(q, shapes_of_[0][a]);
  }

  namespace
  {
    /// grad phi = J^{-T} grad_ref phi (covariant), with inverse_jacobian[i][j] = d xref_i / d x_j.
    template <int dim>
    Tensor<1, dim> map_gradient(const Tensor<1, dim> &reference_gradient, const DerivativeForm<1, dim, dim> &inverse_jacobian)
    {
      Tensor<1, dim> g;
      for (unsigned int i = 0; i < dim; ++i)
        g += reference_gradient[i] * inverse_jacobian[i];
      return g;
    }
  } // namespace

  template <int dim>
  void MomentumCellTerms<dim>::reinit(const typename DoFHandler<dim>::active_cell_iterator &cell,
                                      const TrilinosWrappers::MPI::BlockVector              *convecting,
                                      const TrilinosWrappers::MPI::BlockVector              *history)
  {
    cell->get_dof_indices(dofs_);
    JxW_               = geometry_.JxW(*cell);
    points_            = geometry_.points(*cell);
    inverse_jacobians_ = geometry_.inverse_jacobians(*cell);
    // Each scalar function's gradient once: it is the same for every velocity component.
    for (unsigned int q = 0; q < n_q_; ++q)
      for (unsigned int a = 0; a < n_scalar_; ++a)
        scalar_grad_phi_(q, a) = map_gradient(reference_grad_phi_(q, shapes_of_[0][a]), inverse_jacobians_[q]);
    system_gradients_filled_ = false;
    has_convecting_ = convecting != nullptr;
    if (has_convecting_)
      {
        evaluate(*convecting, w_, &grad_w_);
        for (unsigned int q = 0; q < n_q_; ++q)
          div_w_[q] = trace(grad_w_[q]);
      }
    has_history_ = history != nullptr;
    if (has_history_)
      evaluate(*history, history_, nullptr);
  }

  template <int dim>
  void MomentumCellTerms<dim>::evaluate(const TrilinosWrappers::MPI::BlockVector &field,
                                        std::vector<Tensor<1, dim>>              &values,
                                        std::vector<Tensor<2, dim>>              *gradients) const
  {
    // The velocity DoF values once (FEValues views would read them once per quantity).
    for (unsigned int c = 0; c < dim; ++c)
      for (unsigned int a = 0; a < n_scalar_; ++a)
        local_values_[c * n_scalar_ + a] = field(dofs_[shapes_of_[c][a]]);
    for (unsigned int q = 0; q < n_q_; ++q)
      {
        Tensor<1, dim> value;
        for (unsigned int a = 0; a < n_scalar_; ++a)
          for (unsigned int c = 0; c < dim; ++c)
            value[c] += local_values_[c * n_scalar_ + a] * scalar_phi_(q, a);
        values[q] = value;
        if (gradients != nullptr)
          {
            Tensor<2, dim> gradient;
            for (unsigned int a = 0; a < n_scalar_; ++a)
              for (unsigned int c = 0; c < dim; ++c)
                gradient[c] += local_values_[c * n_scalar_ + a] * scalar_grad_phi_(q, a);
            (*gradients)[q] = gradient;
          }
      }
  }

  template <int dim>
  void MomentumCellTerms<dim>::fill_system_gradients() const
  {
    if (system_gradients_filled_)
      return;
    for (unsigned int q = 0; q < n_q_; ++q)
      {
        for (unsigned int a = 0; a < n_scalar_; ++a)
          for (unsigned int c = 0; c < dim; ++c)
            grad_phi_(q, shapes_of_[c][a]) = scalar_grad_phi_(q, a);
        for (const unsigned int k : shapes_of_[dim])
          grad_phi_(q, k) = map_gradient(reference_grad_phi_(q, k), inverse_jacobians_[q]);
      }
    system_gradients_filled_ = true;
  }

  template <int dim>
  void MomentumCellTerms<dim>::add_constant(FullMatrix<double> &matrix) const
  {
    fill_system_gradients();
    const double mass = coefficients_.mass, mu = coefficients_.mu, gamma = coefficients_.gamma;
    for (unsigned int q = 0; q < n_q_; ++q)
      {
        const double JxW = JxW_[q];
        for (unsigned int ci = 0; ci < dim; ++ci)
          for (const unsigned int i : shapes_of_[ci])
            {
              const double         v      = phi_(q, i) * JxW;
              const Tensor<1, dim> grad_v = grad_phi_(q, i) * JxW;
              double              *row    = &matrix(i, 0); // FullMatrix rows are contiguous
              for (const unsigned int j : shapes_of_[ci])
                row[j] += mass * phi_(q, j) * v + mu * (grad_phi_(q, j) * grad_v);
              if (gamma != 0)
                for (unsigned int cj = 0; cj < dim; ++cj)
                  for (const unsigned int j : shapes_of_[cj])
                    row[j] += gamma * grad_v[ci] * grad_phi_(q, j)[cj];
              for (const unsigned int j : shapes_of_[dim]) // -p div v
                row[j] -= grad_v[ci] * phi_(q, j);
            }
        for (const unsigned int i : shapes_of_[dim]) // continuity row: -q div u
          {
            const double q_JxW = phi_(q, i) * JxW;
            double      *row   = &matrix(i, 0);
            for (unsigned int cj = 0; cj < dim; ++cj)
              for (const unsigned int j : shapes_of_[cj])
                row[j] -= q_JxW * grad_phi_(q, j)[cj];
          }
      }
  }

  template <int dim>
  void MomentumCellTerms<dim>::add_convection(FullMatrix<double> &scalar_block) const
  {
    Assert(has_convecting_, ExcMessage("add_convection needs the convecting velocity in reinit()"));
    const double rho    = coefficients_.rho;
    for (unsigned int q = 0; q < n_q_; ++q)
      {
        const double         JxW      = JxW_[q];
        const double         reaction = 0.5 * rho * div_w_[q];
        const Tensor<1, dim> rho_w    = rho * w_[q];
        for (unsigned int b = 0; b < n_scalar_; ++b)
          convection_reaction_[b] = reaction * scalar_phi_(q, b) + rho_w * scalar_grad_phi_(q, b);
        for (unsigned int a = 0; a < n_scalar_; ++a)
          {
            const double v   = scalar_phi_(q, a) * JxW;
            double      *row = &scalar_block(a, 0);
            for (unsigned int b = 0; b < n_scalar_; ++b)
              row[b] += convection_reaction_[b] * v;
          }
      }
  }

  template <int dim>
  void MomentumCellTerms<dim>::add_newton(FullMatrix<double> &matrix) const
  {
    Assert(has_convecting_, ExcMessage("add_newton needs the convecting velocity in reinit()"));
    fill_system_gradients();
    const double rho = coefficients_.rho;
    for (unsigned int q = 0; q < n_q_; ++q)
      {
        const double JxW = JxW_[q];
        for (unsigned int ci = 0; ci < dim; ++ci)
          for (const unsigned int i : shapes_of_[ci])
            {
              const double v   = phi_(q, i) * JxW;
              double      *row = &matrix(i, 0);
              for (unsigned int cj = 0; cj < dim; ++cj)
                for (const unsigned int j : shapes_of_[cj])
                  row[j] += rho * (grad_w_[q][ci][cj] * phi_(q, j) + 0.5 * grad_phi_(q, j)[cj] * w_[q][ci]) * v;
            }
      }
  }

  template <int dim>
  void MomentumCellTerms<dim>::add_rhs(Vector<double> &rhs, const Function<dim> *body_force, const bool newton) const
  {
    const double   rho = coefficients_.rho;
    Vector<double> force(body_force != nullptr ? dim : 0); // no allocation per cell without one
    for (unsigned int q = 0; q < n_q_; ++q)
      {
        Tensor<1, dim> f;
        if (body_force != nullptr)
          {
            body_force->vector_value(points_[q], force);
            for (unsigned int d = 0; d < dim; ++d)
              f[d] = force[d];
          }
        if (has_history_)
          f += rho * history_[q];
        if (newton)
          f += rho * (grad_w_[q] * w_[q] + 0.5 * div_w_[q] * w_[q]);
        const Tensor<1, dim> f_JxW = f * JxW_[q];
        for (unsigned int a = 0; a < n_scalar_; ++a)
          for (unsigned int ci = 0; ci < dim; ++ci)
            rhs(shapes_of_[ci][a]) += f_JxW[ci] * scalar_phi_(q, a);
      }
  }

  template <int dim>
  void MomentumCellTerms<dim>::add_to_components(const FullMatrix<double> &scalar_block, FullMatrix<double> &matrix) const
  {
    for (unsigned int c = 0; c < dim; ++c)
      for (unsigned int a = 0; a < n_scalar_; ++a)
        for (unsigned int b = 0; b < n_scalar_; ++b)
          matrix(shapes_of_[c][a], shapes_of_[c][b]) += scalar_block(a, b);
  }

  template class MomentumCellTerms<2>;
  template class MomentumCellTerms<3>;
} // namespace valsalva::fluid
