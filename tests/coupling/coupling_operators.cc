// Properties the discrete coupling operators must have, for every kernel (variational, IB_3,
// IB_4, IB_6), on a fluid mesh with hanging nodes (Q2/Q1 Taylor-Hood, 1 and 2 ranks) and a
// deformed Q2 ring in 2D, a deformed Q1 spherical shell in 3D (where the box cells' kernels,
// moments and weights are evaluated as products of 1D factors):
//  1. adjointness: <spread(F), u> = sum_l w_l F_l . interpolate(u)(X_l) for random F and u, to
//     1e-12 relative (the same weights are used both ways), and at FE level
//     <spread(F_h), u> = F_h . b with b the projection right-hand side of interpolate(u);
//  2. total force: the spread force integrates to sum_l w_l F_l (1e-12 relative);
//  3. reproduction: a constant and a linear fluid velocity (exact in Q2) are interpolated
//     exactly at the points (1e-11 relative): the moment-corrected kernels and the fluid's own
//     shape functions both reproduce linear fields;
//  4. the adaptive Lagrangian rule: a Q1 square of side a, stretched by 3 along x, gets
//     n = ceil(2 * 3a / dx) Gauss points per direction (IBAMR's rule with density 2);
//  5. the search is redone only after a point moved more than the margin;
//  6. nodal points (Coupling points = nodes) on the Q2 ring and on a P2 tetrahedral shell: one
//     point per FE node, and properties 1-3 and 5 hold as above (spreading the nodal vector
//     spreads the nodal forces; interpolation gives the nodes the kernel-interpolated velocity).
// All expected values follow from the definitions; nothing is recorded from the code.
#include <valsalva/coupling/immersed_coupling.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/numerics/vector_tools.h>

#include "../tests.h"

#include <random>

using namespace dealii;
using namespace valsalva;
using namespace valsalva::coupling;
using valsalva::testing::out;

namespace
{
  /// The variables of a function expression in @p dim dimensions.
  std::string variables(const int dim) { return dim == 2 ? "x,y" : "x,y,z"; }

  /// The first @p dim of three component expressions, as a vector expression.
  std::string components(const int dim, const std::vector<std::string> &c)
  {
    return dim == 2 ? c[0] + "; " + c[1] : c[0] + "; " + c[1] + "; " + c[2];
  }

  template <int dim>
  struct Fluid
  {
    parallel::distributed::Triangulation<dim> tria{MPI_COMM_WORLD};
    FESystem<dim>                             fe{FE_Q<dim>(2), dim, FE_Q<dim>(1), 1};
    MappingQ<dim>                             mapping{1};
    DoFHandler<dim>                           dofs{tria};
    AffineConstraints<double>                 hanging;
    std::vector<IndexSet>                     owned, relevant;

    Fluid()
    {
      GridGenerator::hyper_cube(tria, 0, 1);
      tria.refine_global(dim == 2 ? 4 : 2);
      for (const auto &cell : tria.active_cell_iterators()) // a finer patch: hanging nodes under the ring
        if (cell->is_locally_owned() && cell->center()[0] < 0.5)
          cell->set_refine_flag();
      tria.execute_coarsening_and_refinement();
      dofs.distribute_dofs(fe);
      std::vector<unsigned int> blocks(dim + 1, 0);
      blocks[dim] = 1;
      DoFRenumbering::component_wise(dofs, blocks);
      const auto per_block = DoFTools::count_dofs_per_fe_block(dofs, blocks);
      owned.push_back(dofs.locally_owned_dofs().get_view(0, per_block[0]));
      owned.push_back(dofs.locally_owned_dofs().get_view(per_block[0], dofs.n_dofs()));
      const IndexSet all_relevant = DoFTools::extract_locally_relevant_dofs(dofs);
      relevant.push_back(all_relevant.get_view(0, per_block[0]));
      relevant.push_back(all_relevant.get_view(per_block[0], dofs.n_dofs()));
      hanging.reinit(all_relevant);
      DoFTools::make_hanging_node_constraints(dofs, hanging);
      hanging.close();
    }

    TrilinosWrappers::MPI::BlockVector velocity(const std::string &expression) const
    {
      FunctionParser<dim> f(dim + 1);
      f.initialize(variables(dim), expression + "; 0", {});
      TrilinosWrappers::MPI::BlockVector owned_vector(owned, MPI_COMM_WORLD), ghosted(owned, relevant, MPI_COMM_WORLD);
      VectorTools::interpolate(mapping, dofs, f, owned_vector);
      hanging.distribute(owned_vector);
      ghosted = owned_vector;
      return ghosted;
    }
  };

  template <int dim>
  TrilinosWrappers::MPI::Vector part_field(const structure::Part<dim> &part, const std::string &expression)
  {
    FunctionParser<dim> f(dim);
    f.initialize(variables(dim), expression, {});
    auto owned = part.make_vector();
    VectorTools::interpolate(part.mapping(), part.dof_handler(), f, owned);
    TrilinosWrappers::MPI::Vector ghosted(part.locally_owned_dofs(), part.locally_relevant_dofs(), part.comm());
    ghosted = owned;
    return ghosted;
  }

  /// The velocity block without ghosts (for dot products with owned vectors).
  template <int dim>
  TrilinosWrappers::MPI::Vector owned_velocity(const Fluid<dim> &fluid, const TrilinosWrappers::MPI::BlockVector &u)
  {
    TrilinosWrappers::MPI::Vector v(fluid.owned[0], MPI_COMM_WORLD);
    v = u.block(0);
    return v;
  }

  double sum_over_ranks(const double x) { return Utilities::MPI::sum(x, MPI_COMM_WORLD); }

  std::string yes(const bool b) { return b ? "yes" : "no"; }

  template <int dim>
  void check_kernel(const Fluid<dim> &fluid, structure::Part<dim> &part, const Kernel kernel, const bool nodal = false)
  {
    CouplingParameters parameters;
    parameters.kernel        = kernel;
    parameters.nodal         = nodal;
    parameters.point_density = dim == 2 ? 2 : 1; // fewer points in 3D: the properties do not depend on it
    ImmersedCoupling<dim> coupling(parameters, part, fluid.dofs, fluid.mapping, fluid.hanging);
    const std::string moved_z = "0.03*sin(4*z)";
    const auto d = part_field(part, components(dim, {"0.05*sin(6*y)", "0.04*cos(5*x)", moved_z}));
    coupling.move_points(d);
    const unsigned int n = coupling.points().n_points();

    // Random point forces (different on each rank) and a random smooth fluid velocity.
    std::mt19937                           random(17 + Utilities::MPI::this_mpi_process(MPI_COMM_WORLD));
    std::uniform_real_distribution<double> uniform(-1, 1);
    std::vector<Tensor<1, dim>>            F(n);
    for (auto &f : F)
      for (unsigned int c = 0; c < dim; ++c)
        f[c] = uniform(random);
    const auto u = fluid.velocity(components(dim, {"sin(7*x+1)*cos(3*y) + x*y", "exp(x)*sin(5*y) - y*y", "cos(2*z)*x"}));

    TrilinosWrappers::MPI::Vector rhs(fluid.owned[0], MPI_COMM_WORLD);
    coupling.spread_point_values(F, rhs);
    const auto   U           = coupling.interpolate_point_values(u);
    const double eulerian    = rhs * owned_velocity(fluid, u);
    double       lagrangian  = 0, scale = 0;
    Tensor<1, dim> total_lagrangian;
    for (unsigned int l = 0; l < n; ++l)
      {
        const double w = coupling.points().weights()[l];
        lagrangian += w * F[l] * U[l];
        scale += w * F[l].norm() * U[l].norm();
        total_lagrangian += w * F[l];
      }
    lagrangian = sum_over_ranks(lagrangian);
    scale      = sum_over_ranks(scale);

    // FE level: F_h a smooth field of the part.
    const auto                    F_h = part_field(part, components(dim, {"cos(3*x)*y", "x - 2*y*y", "z*x"}));
    TrilinosWrappers::MPI::Vector rhs_h(fluid.owned[0], MPI_COMM_WORLD), b(part.locally_owned_dofs(), MPI_COMM_WORLD);
    coupling.spread(F_h, rhs_h);
    coupling.interpolate(u, b);
    TrilinosWrappers::MPI::Vector F_owned = part.make_vector();
    F_owned                               = F_h;
    const double fe_eulerian = rhs_h * owned_velocity(fluid, u), fe_lagrangian = F_owned * b;

    // Total force: rhs . (constant unit velocity), per component.
    double force_defect = 0, force_scale = 0;
    for (unsigned int c = 0; c < dim; ++c)
      {
        const auto   e     = fluid.velocity(components(dim, {c == 0 ? "1" : "0", c == 1 ? "1" : "0", c == 2 ? "1" : "0"}));
        const double total = sum_over_ranks(total_lagrangian[c]);
        force_defect       = std::max(force_defect, std::abs(rhs * owned_velocity(fluid, e) - total));
        force_scale        = std::max(force_scale, std::abs(total));
      }

    // Reproduction of constant and linear velocities.
    auto reproduction_error = [&](const std::string &expression, auto exact) {
      const auto values = coupling.interpolate_point_values(fluid.velocity(expression));
      double     error  = 0;
      for (unsigned int l = 0; l < n; ++l)
        error = std::max(error, (values[l] - exact(coupling.points().positions()[l])).norm());
      return Utilities::MPI::max(error, MPI_COMM_WORLD);
    };
    // The first dim of three components.
    auto first_components = [](const std::array<double, 3> &c) {
      Tensor<1, dim> v;
      for (unsigned int i = 0; i < dim; ++i)
        v[i] = c[i];
      return v;
    };
    const double constant_error = reproduction_error(components(dim, {"0.3", "-1.2", "0.7"}), [&](const Point<dim> &) {
      return first_components({{0.3, -1.2, 0.7}});
    });
    const double linear_error =
      reproduction_error(components(dim, {"1 + 2*x - y", "3*y + 0.5*x", "z - x + 0.2"}), [&](const Point<dim> &p) {
        return first_components({{1 + 2 * p[0] - p[1], 3 * p[1] + 0.5 * p[0], dim == 3 ? p[dim - 1] - p[0] + 0.2 : 0}});
      });

    out() << dim << "D " << kernel_name(kernel) << (nodal ? " at the nodes of " + part.discretisation().element : "")
          << " (" << coupling.n_global_points() << " points, h = " << coupling.spacing() << "):\n";
    if (nodal)
      out() << "  one point per node (DoFs / dim = " << part.n_dofs() / dim
            << "): " << yes(coupling.n_global_points() == part.n_dofs() / dim) << "\n";
    out()
          << "  adjoint at the points, relative defect < 1e-12: " << yes(std::abs(eulerian - lagrangian) < 1e-12 * scale) << "\n"
          << "  adjoint at FE level, relative defect < 1e-12: "
          << yes(std::abs(fe_eulerian - fe_lagrangian) < 1e-12 * std::abs(fe_lagrangian)) << "\n"
          << "  total force kept, relative defect < 1e-12: " << yes(force_defect < 1e-12 * force_scale) << "\n"
          << "  constant velocity reproduced (< 1e-11): " << yes(constant_error < 1e-11) << "\n"
          << "  linear velocity reproduced (< 1e-11): " << yes(linear_error < 1e-11) << "\n";
    std::cerr << kernel_name(kernel) << " defects: adjoint " << std::abs(eulerian - lagrangian) / scale << " fe "
              << std::abs(fe_eulerian - fe_lagrangian) / std::abs(fe_lagrangian) << " force " << force_defect / force_scale
              << " constant " << constant_error << " linear " << linear_error << std::endl;

    // The search is kept for small moves and redone after a move beyond the margin.
    const unsigned int searches = coupling.n_searches();
    const std::string h = std::to_string(coupling.spacing());
    coupling.move_points(part_field(part, components(dim, {"0.05*sin(6*y) + 0.1*" + h, "0.04*cos(5*x)", moved_z})));
    const bool kept = coupling.n_searches() == searches;
    coupling.move_points(part_field(part, components(dim, {"0.05*sin(6*y) + " + h, "0.04*cos(5*x)", moved_z})));
    out() << "  search kept after a move of 0.1 h: " << yes(kept)
          << ", redone after a move of 1 h: " << yes(coupling.n_searches() == searches + 1) << "\n";
  }
} // namespace

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  constexpr int                    dim = 2;
  Fluid<dim>                       fluid;
  structure::Part<dim> ring("ring", structure::PartDiscretisation::generated("Q2", "hyper_shell", "0.5, 0.5 : 0.2 : 0.3 : 8 : true", 1),
                            MPI_COMM_WORLD);
  for (const auto kernel : {Kernel::variational, Kernel::ib3, Kernel::ib4, Kernel::ib6})
    check_kernel(fluid, ring, kernel);
  check_kernel(fluid, ring, Kernel::ib4, true);
  {
    // 3D: a Q1 spherical shell (6 cells) in the unit cube; every fluid cell is a box.
    Fluid<3>           fluid_3d;
    structure::Part<3> shell("shell",
                             structure::PartDiscretisation::generated("Q1", "hyper_shell", "0.5, 0.5, 0.5 : 0.15 : 0.25 : 6 : true", 0),
                             MPI_COMM_WORLD);
    for (const auto kernel : {Kernel::ib4, Kernel::ib6})
      check_kernel(fluid_3d, shell, kernel);
    // The same shell in tetrahedra with P2 elements, coupled at its nodes.
    structure::Part<3> p2_shell("shell",
                                structure::PartDiscretisation::generated("P2", "hyper_shell", "0.5, 0.5, 0.5 : 0.15 : 0.25 : 6 : true", 0),
                                MPI_COMM_WORLD);
    check_kernel(fluid_3d, p2_shell, Kernel::ib6, true);
  }

  // The adaptive rule on a Q1 square of side a = 0.1, stretched by 3 along x.
  structure::Part<dim> square("square", structure::PartDiscretisation::generated("Q1", "hyper_cube", "0.4 : 0.5 : false"),
                              MPI_COMM_WORLD);
  LagrangianPoints<dim> points(square, 2.0, 0);
  const double          dx = 1.0 / 64;
  points.update(part_field(square, "2*(x-0.4); 0"), dx);
  const auto         range    = points.rule_range();
  const unsigned int expected = static_cast<unsigned int>(std::ceil(2 * 0.3 / dx));
  out() << "stretched square: " << range.second << " points per direction, expected ceil(2 * 0.3 / dx) = " << expected
        << ": " << yes(range.first == expected && range.second == expected) << "\n";
  const bool changed_again = points.update(part_field(square, "2*(x-0.4); 0"), dx);
  const bool changed_back  = points.update(part_field(square, "0; 0"), dx);
  out() << "the rule changes only when the stretch does: " << yes(!changed_again && changed_back) << "\n";
}
