// MomentumCellTerms on a CellGeometryCache (reference shape values, gradients mapped with the
// cached inverse Jacobians) must give the cell matrices and right-hand sides that the terms'
// definitions give when evaluated with deal.II's FEValues on the same mapping. Property tested
// (no recorded value): a curved mesh (a hyper_shell with MappingQ(3), so the Jacobians vary
// inside each cell), Q2/Q1 in 2d and 3d, smooth non-polynomial fields w
// (convecting) and h (BDF history) and a constant body force; every cell's constant terms,
// convection block, Newton terms and right-hand side, written out here from the weak form with
// FEValues views. The largest difference relative to the largest entry must be at round-off
// (below 1e-12), and the diagnostics' quantities (|w|^2 and div w at the points) likewise.
#include <valsalva/fluid/cell_terms.h>

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/numerics/vector_tools.h>

#include "../tests.h"

using namespace dealii;
using valsalva::testing::out;

namespace
{
  template <int dim>
  class Field : public Function<dim>
  {
  public:
    explicit Field(const double phase)
      : Function<dim>(dim + 1)
      , phase_(phase)
    {}
    double value(const Point<dim> &p, const unsigned int c) const override
    {
      return c == dim ? 0.0 : std::sin(2 * p[0] + phase_ * (c + 1)) * std::cos(p[1] - c) + (dim == 3 ? p[dim - 1] * p[0] : 0.0);
    }

  private:
    const double phase_;
  };

  double largest_abs(const FullMatrix<double> &m)
  {
    double v = 0;
    for (unsigned int i = 0; i < m.m(); ++i)
      for (unsigned int j = 0; j < m.n(); ++j)
        v = std::max(v, std::abs(m(i, j)));
    return v;
  }

  template <int dim>
  void check(const unsigned int refinements)
  {
    const MPI_Comm                            comm = MPI_COMM_WORLD;
    parallel::distributed::Triangulation<dim> mesh(comm);
    GridGenerator::hyper_shell(mesh, Point<dim>(), 0.5, 1.0);
    mesh.refine_global(refinements);
    const MappingQ<dim> mapping(3);
    const FESystem<dim> fe(FE_Q<dim>(2), dim, FE_Q<dim>(1), 1);
    DoFHandler<dim>     dofs(mesh);
    dofs.distribute_dofs(fe);
    std::vector<unsigned int> block_of_component(dim + 1, 0);
    block_of_component[dim] = 1;
    DoFRenumbering::component_wise(dofs, block_of_component);
    const auto           per_block = DoFTools::count_dofs_per_fe_block(dofs, block_of_component);
    const IndexSet       owned     = dofs.locally_owned_dofs();
    const IndexSet       relevant  = DoFTools::extract_locally_relevant_dofs(dofs);
    const std::vector<IndexSet> owned_blocks    = {owned.get_view(0, per_block[0]), owned.get_view(per_block[0], dofs.n_dofs())};
    const std::vector<IndexSet> relevant_blocks = {relevant.get_view(0, per_block[0]),
                                                   relevant.get_view(per_block[0], dofs.n_dofs())};
    auto interpolated = [&](const double phase) {
      TrilinosWrappers::MPI::BlockVector v(owned_blocks, comm), ghosted(owned_blocks, relevant_blocks, comm);
      VectorTools::interpolate(mapping, dofs, Field<dim>(phase), v);
      ghosted = v;
      return ghosted;
    };
    const auto w = interpolated(0.3), h = interpolated(1.1);

    const QGauss<dim>                                      quadrature(3);
    const valsalva::fluid::CellGeometryCache<dim>          geometry(mapping, dofs, quadrature);
    typename valsalva::fluid::MomentumCellTerms<dim>::Coefficients coefficients;
    coefficients.rho   = 1.3;
    coefficients.mu    = 0.7;
    coefficients.gamma = 0.2;
    coefficients.mass  = 5.0;
    valsalva::fluid::MomentumCellTerms<dim> terms(fe, geometry, coefficients);
    Vector<double> force_value(dim);
    for (unsigned int d = 0; d < dim; ++d)
      force_value[d] = 1.5 - d;
    const Functions::ConstantFunction<dim> body_force(force_value);
    Tensor<1, dim>                         f;
    for (unsigned int d = 0; d < dim; ++d)
      f[d] = force_value[d];

    FEValues<dim> fe_values(mapping, fe, quadrature, update_values | update_gradients | update_JxW_values);
    const FEValuesExtractors::Vector velocity(0);
    const FEValuesExtractors::Scalar pressure(dim), velocity_x(0);
    const unsigned int n = fe.n_dofs_per_cell(), n_q = quadrature.size();
    std::vector<Tensor<1, dim>> w_q(n_q), h_q(n_q);
    std::vector<Tensor<2, dim>> grad_w_q(n_q);
    std::vector<double>         div_w_q(n_q);

    double largest[4] = {}, difference[4] = {}, diagnostics_difference = 0;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          terms.reinit(cell, &w, &h);
          FullMatrix<double> cached(n, n), block(terms.n_scalar(), terms.n_scalar()), newton(n, n);
          Vector<double>     cached_rhs(n);
          terms.add_constant(cached);
          terms.add_convection(block);
          terms.add_newton(newton);
          terms.add_rhs(cached_rhs, &body_force, true);

          fe_values.reinit(cell);
          fe_values[velocity].get_function_values(w, w_q);
          fe_values[velocity].get_function_gradients(w, grad_w_q);
          fe_values[velocity].get_function_divergences(w, div_w_q);
          fe_values[velocity].get_function_values(h, h_q);
          FullMatrix<double> direct(n, n), direct_block(terms.n_scalar(), terms.n_scalar()), direct_newton(n, n);
          Vector<double>     direct_rhs(n);
          const double       rho = coefficients.rho;
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double JxW = fe_values.JxW(q);
              for (unsigned int i = 0; i < n; ++i)
                {
                  const auto   v = fe_values[velocity].value(i, q);
                  const auto   grad_v = fe_values[velocity].gradient(i, q);
                  const double div_v = fe_values[velocity].divergence(i, q), p_test = fe_values[pressure].value(i, q);
                  for (unsigned int j = 0; j < n; ++j)
                    {
                      const auto   u      = fe_values[velocity].value(j, q);
                      const auto   grad_u = fe_values[velocity].gradient(j, q);
                      const double div_u = fe_values[velocity].divergence(j, q), p = fe_values[pressure].value(j, q);
                      direct(i, j) += (coefficients.mass * u * v + coefficients.mu * scalar_product(grad_u, grad_v) +
                                       coefficients.gamma * div_u * div_v - div_v * p - p_test * div_u) * JxW;
                      direct_newton(i, j) += rho * ((grad_w_q[q] * u) * v + 0.5 * div_u * (w_q[q] * v)) * JxW;
                    }
                  direct_rhs(i) += (f + rho * h_q[q] + rho * (grad_w_q[q] * w_q[q] + 0.5 * div_w_q[q] * w_q[q])) * v * JxW;
                }
              const auto &shapes = terms.component_shapes(0);
              for (unsigned int a = 0; a < terms.n_scalar(); ++a)
                for (unsigned int b = 0; b < terms.n_scalar(); ++b)
                  direct_block(a, b) += (rho * w_q[q] * fe_values[velocity_x].gradient(shapes[b], q) +
                                         0.5 * rho * div_w_q[q] * fe_values[velocity_x].value(shapes[b], q)) *
                                        fe_values[velocity_x].value(shapes[a], q) * JxW;
              diagnostics_difference =
                std::max({diagnostics_difference, std::abs(terms.convecting_values()[q].norm_square() - w_q[q].norm_square()),
                          std::abs(terms.convecting_divergence()[q] - div_w_q[q]), std::abs(terms.JxW(q) - JxW) / JxW});
            }
          const FullMatrix<double> *pairs[3][2] = {{&cached, &direct}, {&block, &direct_block}, {&newton, &direct_newton}};
          for (unsigned int k = 0; k < 3; ++k)
            {
              largest[k] = std::max(largest[k], largest_abs(*pairs[k][1]));
              FullMatrix<double> d(*pairs[k][0]);
              d.add(-1.0, *pairs[k][1]);
              difference[k] = std::max(difference[k], largest_abs(d));
            }
          largest[3] = std::max(largest[3], direct_rhs.linfty_norm());
          cached_rhs -= direct_rhs;
          difference[3] = std::max(difference[3], cached_rhs.linfty_norm());
        }
    const char *names[4] = {"constant terms", "convection block", "Newton terms", "right-hand side"};
    for (unsigned int k = 0; k < 4; ++k)
      {
        const double relative = Utilities::MPI::max(difference[k], comm) / Utilities::MPI::max(largest[k], comm);
        out() << dim << "d " << names[k] << ": cached equals direct to 1e-12: " << valsalva::testing::yes_no(relative < 1e-12)
              << std::endl;
        if (valsalva::testing::is_root())
          std::cerr << dim << "d " << names[k] << ": relative difference " << relative << std::endl;
      }
    out() << dim << "d |w|^2, div w and JxW at the points equal to 1e-12: "
          << valsalva::testing::yes_no(Utilities::MPI::max(diagnostics_difference, comm) < 1e-12) << std::endl;
  }
} // namespace

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  check<2>(2);
  check<3>(0);
}
