// The assembled forces are consistent with the assembled energy and the tangent with the forces:
// for a random smooth displacement d and direction v, central differences with step h give
//   (E(d + h v) - E(d - h v)) / 2h  =  r(d) . v        (no pressure: the loads are conservative)
//   (r(d + h v) - r(d - h v)) / 2h  =  K(d) v          (with the follower pressure as well)
// to relative errors below 1e-6 (O(h^2) truncation with h = 1e-5 relative, plus round-off). These
// are properties of any correct assembly; they cover the selective reduced integration of the
// volumetric penalty, the tethers, the fibre frames and the follower-load tangent, which the
// homogeneous tests cannot see. Cases: the idealised leaflet as P2 (Driessen fresh, Poisson
// fibres, beta 1 MPa) and a Q2 block with a tether and a stop (neo-Hookean). Also the force density: the
// consistent mass projection reproduces a linear force field exactly; the lumped (HRZ) masses
// are positive, also for P2 tetrahedra, and sum to the volume per component.
#include <valsalva/base/units.h>
#include <valsalva/structure/elastic_forces.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include "../tests.h"

#include <random>

using namespace dealii;
using namespace valsalva;
using namespace valsalva::structure;
using testing::check_range;
using testing::out;

namespace
{
  TrilinosWrappers::MPI::Vector interpolate(const Part<3> &part, const std::string &expressions)
  {
    FunctionParser<3> f(3);
    f.initialize("x,y,z", expressions, {});
    auto v = part.make_vector();
    VectorTools::interpolate(part.mapping(), part.dof_handler(), f, v);
    return v;
  }

  void check(const std::string &name, Part<3> &part, const MaterialMap &materials, const FibreField<3> &fibres,
             PartBoundaryConditions conditions, const std::string &d_expression, const std::string &v_expression)
  {
    const auto d = interpolate(part, d_expression), v = interpolate(part, v_expression);
    const AffineConstraints<double> none;
    auto                            r = part.make_vector(), r_plus = part.make_vector(), r_minus = part.make_vector();
    const double                    h = 1e-5;
    auto                            shifted = d;
    auto energy_and_residual = [&](const double step, TrilinosWrappers::MPI::Vector &residual,
                                   TrilinosWrappers::SparseMatrix *K, const PartBoundaryConditions &c) {
      shifted = d;
      shifted.add(step, v);
      part.set_displacement(shifted);
      const ElasticForces<3> forces(part, materials, fibres, c);
      return forces.assemble(part.displacement(), part.velocity(), 1.0, none, residual, K);
    };

    // Energy against forces, without the (non-conservative) pressure.
    PartBoundaryConditions conservative = conditions;
    for (auto &[id, c] : conservative.conditions)
      c.pressure = 0;
    energy_and_residual(0, r, nullptr, conservative);
    const double dE = (energy_and_residual(h, r_plus, nullptr, conservative) -
                       energy_and_residual(-h, r_minus, nullptr, conservative)) / (2 * h);
    const double rv = r * v;
    check_range(name + ": |dE/dd . v - r . v| / |r . v|", std::abs(dE - rv) / std::abs(rv), 0, 1e-6);

    // Forces against tangent, with the pressure.
    DynamicSparsityPattern dsp(part.locally_relevant_dofs());
    DoFTools::make_sparsity_pattern(part.dof_handler(), dsp);
    SparsityTools::distribute_sparsity_pattern(dsp, part.locally_owned_dofs(), part.comm(), part.locally_relevant_dofs());
    TrilinosWrappers::SparseMatrix K;
    K.reinit(part.locally_owned_dofs(), part.locally_owned_dofs(), dsp, part.comm());
    energy_and_residual(0, r, &K, conditions);
    energy_and_residual(h, r_plus, nullptr, conditions);
    energy_and_residual(-h, r_minus, nullptr, conditions);
    auto Kv = part.make_vector();
    K.vmult(Kv, v);
    auto difference = r_plus;
    difference -= r_minus;
    difference /= 2 * h;
    difference -= Kv;
    check_range(name + ": |dr/dd v - K v| / |K v|", difference.l2_norm() / Kv.l2_norm(), 0, 1e-6);
    std::cerr << name << ": energy " << std::abs(dE - rv) / std::abs(rv) << ", tangent "
              << difference.l2_norm() / Kv.l2_norm() << std::endl;
  }

  void check_force_density(const std::string &name, const Part<3> &part)
  {
    // Nodal forces of the field G = (1 + x, 2 - y, z): f_i = int G . phi_i dX.
    FunctionParser<3> G(3);
    G.initialize("x,y,z", "1 + x; 2 - y; z", {});
    auto                                 f = part.make_vector();
    FEValues<3>                          fe_values(part.mapping(), part.fe(), part.quadrature(),
                                                   update_values | update_quadrature_points | update_JxW_values);
    std::vector<types::global_dof_index> dofs(part.fe().n_dofs_per_cell());
    Vector<double>                       local(dofs.size()), value(3);
    for (const auto &cell : part.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          local = 0;
          for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
            {
              G.vector_value(fe_values.quadrature_point(q), value);
              for (unsigned int i = 0; i < dofs.size(); ++i)
                local(i) += value(part.fe().system_to_component_index(i).first) * fe_values.shape_value(i, q) *
                            fe_values.JxW(q);
            }
          cell->get_dof_indices(dofs);
          f.add(dofs, local);
        }
    f.compress(VectorOperation::add);
    const auto exact = interpolate(part, "1 + x; 2 - y; z");

    auto                                 density = part.make_vector();
    const ForceDensityProjection<3>      consistent(part, false);
    consistent.project(f, density);
    density -= exact;
    check_range(name + ": consistent projection of a linear field, max error", density.linfty_norm(), 0, 1e-8);

    // HRZ lumping: every lumped mass positive (row sums would be zero or negative at the
    // vertices of P2 tetrahedra), and the masses of each component sum to the part's volume.
    const ForceDensityProjection<3> lumped(part, true);
    auto ones = interpolate(part, "1; 1; 1"), inverse_mass = part.make_vector();
    lumped.project(ones, inverse_mass); // F of unit nodal forces = 1 / m_i
    double min_mass = 1e300, total_mass = 0;
    for (const auto i : part.locally_owned_dofs())
      {
        min_mass = std::min(min_mass, 1.0 / inverse_mass[i]);
        total_mass += 1.0 / inverse_mass[i];
      }
    min_mass   = Utilities::MPI::min(min_mass, part.comm());
    total_mass = Utilities::MPI::sum(total_mass, part.comm());
    out() << name << ": lumped masses all positive: " << (min_mass > 0 ? "yes" : "NO") << std::endl;
    check_range(name + ": lumped mass / (3 x volume)", total_mass / (3 * part.reference_volume()), 1 - 1e-12, 1 + 1e-12);
  }
} // namespace

int main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  {
    Part<3> leaflet("leaflet", PartDiscretisation::generated("P2", "idealised_leaflet", "1.2 : 1.4 : 0.25 : 0.05 : 57 : 6, 4, 1"), MPI_COMM_WORLD);
    const FibreParameters fp = FibreParameters::idealised_leaflet();
    const FibreField<3> fibres(leaflet, fp);
    MaterialMap         materials;
    Material            m;
    m.isochoric  = std::make_unique<DriessenLeaflet>(DriessenParameters::named("fresh"), MatrixSubtraction::stress_free);
    m.volumetric = std::make_unique<VolumetricPenalty>(1000 * units::kPa);
    materials.emplace(0, std::move(m));
    PartBoundaryConditions conditions;
    conditions.conditions[4].type     = "pressure";
    conditions.conditions[4].pressure = units::mmHg_to_cgs(80);
    check("P2 leaflet", leaflet, materials, fibres, conditions, "0.05*x*y; 0.04*x*x - 0.02*z; -0.06*y*y + 0.03*x",
          "0.3*y - 0.2*z*x; 0.1 + 0.2*x*y; 0.4*x*z - 0.1*y");
    check_force_density("P2 leaflet", leaflet);
  }
  {
    Part<3> block("block", PartDiscretisation::generated("Q2", "hyper_rectangle", "0, 0, 0 : 1, 0.5, 0.5 : true"), MPI_COMM_WORLD);
    FibreParameters     none;
    const FibreField<3> fibres(block, none);
    MaterialMap         materials;
    Material            m;
    m.isochoric = std::make_unique<IsochoricNeoHookean>(100 * units::kPa);
    materials.emplace(0, std::move(m));
    PartBoundaryConditions conditions;
    conditions.tether_stiffness        = 50 * units::kPa;
    conditions.stop_stiffness          = 30 * units::kPa; // one-sided: s = d.n changes sign in the block
    conditions.stop_direction          = {{0, 0.6, 0.8}};
    conditions.conditions[1].type     = "pressure";
    conditions.conditions[1].pressure = units::mmHg_to_cgs(80);
    check("Q2 block with tethers and a stop", block, materials, fibres, conditions, "0.1*x*y; 0.05*x*x; -0.08*y*z + 0.02*x",
          "0.2*y*z; 0.1 - 0.3*x*y; 0.2*x");
    check_force_density("Q2 block", block);
  }
}
