#include <valsalva/fluid/cell_terms.h>

#include <deal.II/fe/fe_values_extractors.h>

namespace valsalva::fluid
{
  using namespace dealii;

  template <int dim>
  MomentumCellTerms<dim>::MomentumCellTerms(const Mapping<dim> &mapping, const FESystem<dim> &fe,
                                            const Quadrature<dim> &quadrature, const Coefficients &coefficients)
    : coefficients_(coefficients)
    , fe_values_(mapping, fe, quadrature, update_values | update_gradients | update_quadrature_points | update_JxW_values)
    , n_(fe.n_dofs_per_cell())
    , n_q_(quadrature.size())
    , n_scalar_(fe.base_element(0).n_dofs_per_cell())
    , shapes_of_(dim + 1)
    , phi_(n_q_, n_)
    , grad_phi_(n_q_, n_)
    , w_(n_q_)
    , u_n_(n_q_)
    , u_nm1_(n_q_)
    , grad_w_(n_q_)
    , div_w_(n_q_)
    , scalar_block_(n_scalar_, n_scalar_)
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
    for (unsigned int c = 0; c < dim; ++c)
      velocity_shapes_.insert(velocity_shapes_.end(), shapes_of_[c].begin(), shapes_of_[c].end());
  }

  template <int dim>
  void MomentumCellTerms<dim>::reinit(const typename DoFHandler<dim>::active_cell_iterator &cell,
                                      const TrilinosWrappers::MPI::BlockVector              *convecting,
                                      const TrilinosWrappers::MPI::BlockVector              *u_n,
                                      const TrilinosWrappers::MPI::BlockVector              *u_nm1)
  {
    fe_values_.reinit(cell);
    for (unsigned int q = 0; q < n_q_; ++q)
      for (unsigned int k = 0; k < n_; ++k)
        {
          phi_(q, k)      = fe_values_.shape_value(k, q);
          grad_phi_(q, k) = fe_values_.shape_grad(k, q);
        }
    const FEValuesExtractors::Vector velocities(0);
    has_convecting_ = convecting != nullptr;
    if (has_convecting_)
      {
        fe_values_[velocities].get_function_values(*convecting, w_);
        fe_values_[velocities].get_function_gradients(*convecting, grad_w_);
        fe_values_[velocities].get_function_divergences(*convecting, div_w_);
      }
    has_history_ = u_n != nullptr;
    if (has_history_)
      {
        fe_values_[velocities].get_function_values(*u_n, u_n_);
        fe_values_[velocities].get_function_values(*u_nm1, u_nm1_);
      }
  }

  template <int dim>
  void MomentumCellTerms<dim>::add_constant(FullMatrix<double> &matrix) const
  {
    const double mass = coefficients_.mass, mu = coefficients_.mu, gamma = coefficients_.gamma;
    for (unsigned int q = 0; q < n_q_; ++q)
      {
        const double JxW = fe_values_.JxW(q);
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
  void MomentumCellTerms<dim>::add_convection(FullMatrix<double> &velocity_matrix) const
  {
    Assert(has_convecting_, ExcMessage("add_convection needs the convecting velocity in reinit()"));
    const double rho    = coefficients_.rho;
    const auto  &shapes = shapes_of_[0]; // the scalar base functions, through component 0
    scalar_block_       = 0;
    for (unsigned int q = 0; q < n_q_; ++q)
      {
        const double         JxW      = fe_values_.JxW(q);
        const double         reaction = 0.5 * rho * div_w_[q];
        const Tensor<1, dim> rho_w    = rho * w_[q];
        for (unsigned int b = 0; b < n_scalar_; ++b)
          convection_reaction_[b] = reaction * phi_(q, shapes[b]) + rho_w * grad_phi_(q, shapes[b]);
        for (unsigned int a = 0; a < n_scalar_; ++a)
          {
            const double v   = phi_(q, shapes[a]) * JxW;
            double      *row = &scalar_block_(a, 0);
            for (unsigned int b = 0; b < n_scalar_; ++b)
              row[b] += convection_reaction_[b] * v;
          }
      }
    for (unsigned int c = 0; c < dim; ++c)
      for (unsigned int a = 0; a < n_scalar_; ++a)
        for (unsigned int b = 0; b < n_scalar_; ++b)
          velocity_matrix(c * n_scalar_ + a, c * n_scalar_ + b) += scalar_block_(a, b);
  }

  template <int dim>
  void MomentumCellTerms<dim>::add_newton(FullMatrix<double> &matrix) const
  {
    Assert(has_convecting_, ExcMessage("add_newton needs the convecting velocity in reinit()"));
    const double rho = coefficients_.rho;
    for (unsigned int q = 0; q < n_q_; ++q)
      {
        const double JxW = fe_values_.JxW(q);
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
    Vector<double> force(dim);
    for (unsigned int q = 0; q < n_q_; ++q)
      {
        Tensor<1, dim> f;
        if (body_force != nullptr)
          {
            body_force->vector_value(fe_values_.quadrature_point(q), force);
            for (unsigned int d = 0; d < dim; ++d)
              f[d] = force[d];
          }
        if (has_history_)
          f += rho * (coefficients_.history_n * u_n_[q] + coefficients_.history_nm1 * u_nm1_[q]);
        if (newton)
          f += rho * (grad_w_[q] * w_[q] + 0.5 * div_w_[q] * w_[q]);
        const double JxW = fe_values_.JxW(q);
        for (unsigned int ci = 0; ci < dim; ++ci)
          for (const unsigned int i : shapes_of_[ci])
            rhs(i) += f[ci] * phi_(q, i) * JxW;
      }
  }

  template <int dim>
  void MomentumCellTerms<dim>::add_velocity_part(const FullMatrix<double> &velocity_matrix,
                                                 FullMatrix<double>       &matrix) const
  {
    for (unsigned int k = 0; k < velocity_shapes_.size(); ++k)
      for (unsigned int l = 0; l < velocity_shapes_.size(); ++l)
        matrix(velocity_shapes_[k], velocity_shapes_[l]) += velocity_matrix(k, l);
  }

  template class MomentumCellTerms<2>;
  template class MomentumCellTerms<3>;
} // namespace valsalva::fluid
