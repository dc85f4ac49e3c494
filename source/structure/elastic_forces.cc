#include <valsalva/base/exceptions.h>
#include <valsalva/base/units.h>
#include <valsalva/structure/elastic_forces.h>

#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/precondition.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace valsalva::structure
{
  using namespace dealii;

  namespace
  {
    template <int dim>
    Tensor<2, dim> deformation_gradient(const std::vector<Tensor<1, dim>> &grad_d)
    {
      Tensor<2, dim> F;
      for (unsigned int i = 0; i < dim; ++i)
        {
          F[i]    = grad_d[i];
          F[i][i] += 1.0;
        }
      return F;
    }

    /// Adds the contributions of one law at one quadrature point to the cell residual and
    /// (if @p K) the cell tangent; returns W.
    template <int dim>
    double add_stress_terms(const MaterialLaw &law, const Tensor<2, dim> &F, const FibreFrame &frame,
                            const FEValues<dim> &fe_values, const unsigned int q,
                            const std::vector<unsigned int> &component, Vector<double> &r, FullMatrix<double> *K)
    {
      const Tensor<2, 3> F3 = embed<dim>(F);
      const double       dx = fe_values.JxW(q);
      const unsigned int n  = component.size();
      Tensor<2, 3>       P3;
      Tensor<4, 3>       A3;
      if (K)
        law.stress_and_tangent(F3, frame, P3, A3);
      else
        P3 = law.stress(F3, frame);
      const Tensor<2, dim> P = restrict_stress<dim>(P3);
      for (unsigned int i = 0; i < n; ++i)
        r(i) += P[component[i]] * fe_values.shape_grad(i, q) * dx;
      if (K)
        {
          const Tensor<4, dim> A = restrict_tangent<dim>(A3);
          for (unsigned int j = 0; j < n; ++j)
            {
              const Tensor<1, dim> &g_j = fe_values.shape_grad(j, q);
              Tensor<1, dim>        w[dim]; // w[a][J] = A[a][J][c_j][L] g_j[L]
              for (unsigned int a = 0; a < dim; ++a)
                for (unsigned int J = 0; J < dim; ++J)
                  for (unsigned int L = 0; L < dim; ++L)
                    w[a][J] += A[a][J][component[j]][L] * g_j[L];
              for (unsigned int i = 0; i < n; ++i)
                (*K)(i, j) += (w[component[i]] * fe_values.shape_grad(i, q)) * dx;
            }
        }
      return law.energy(F3, frame) * dx;
    }

    /// The Kelvin-Voigt term at one quadrature point: the viscous Cauchy stress
    /// sigma = 2 eta sym(l), l = dF/dt F^-1, pulled back to P = J sigma F^-T, into the residual.
    /// It dissipates P : dF/dt = 2 eta J |sym(l)|^2 >= 0 and stores no energy.
    template <int dim>
    void add_viscous_terms(const double eta, const Tensor<2, dim> &F, const std::vector<Tensor<1, dim>> &grad_U,
                           const FEValues<dim> &fe_values, const unsigned int q,
                           const std::vector<unsigned int> &component, Vector<double> &r)
    {
      Tensor<2, dim> F_dot;
      for (unsigned int i = 0; i < dim; ++i)
        F_dot[i] = grad_U[i];
      const Tensor<2, dim> F_inv = invert(F);
      const Tensor<2, dim> l     = F_dot * F_inv;
      const Tensor<2, dim> P     = determinant(F) * (eta * (l + transpose(l))) * transpose(F_inv);
      const double         dx    = fe_values.JxW(q);
      for (unsigned int i = 0; i < component.size(); ++i)
        r(i) += P[component[i]] * fe_values.shape_grad(i, q) * dx;
    }

    /// Whether the tether acts in @p cell: everywhere, or in the elements on its boundary ids.
    template <typename Cell>
    bool is_tethered(const PartBoundaryConditions &conditions, const Cell &cell)
    {
      if (conditions.tether_ids.empty())
        return true;
      for (const unsigned int f : cell->face_indices())
        if (cell->face(f)->at_boundary() && conditions.tether_ids.count(cell->face(f)->boundary_id()))
          return true;
      return false;
    }

    /// The one-sided tether (Boundary conditions/Stop) at the quadrature points of one cell: energy
    /// kappa_s/2 min(0, s)^2 with s = d.n + offset(X) (@p offsets: at the cell's quadrature points), its residual (kappa_s s + eta_s U.n) n phi_i and tangent
    /// kappa_s n_a n_b phi_i phi_j where s < 0 (in contact). Returns the cell's energy.
    template <int dim>
    double add_stop_terms(const PartBoundaryConditions &conditions, const std::vector<double> &offsets,
                          const std::vector<Vector<double>> &d_values,
                          const std::vector<Vector<double>> &U_values, const FEValues<dim> &fe_values, const std::vector<unsigned int> &component,
                          Vector<double> &local_r, FullMatrix<double> *K)
    {
      const double   kappa = conditions.stop_stiffness;
      const auto    &n_    = conditions.stop_direction;
      double         energy = 0;
      const unsigned n      = component.size();
      for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
        {
          double s = offsets[q], U_n = 0;
          for (unsigned int c = 0; c < dim; ++c)
            {
              s += d_values[q][c] * n_[c];
              U_n += U_values[q][c] * n_[c];
            }
          if (s >= 0)
            continue;
          const double dx = fe_values.JxW(q);
          energy += 0.5 * kappa * s * s * dx;
          for (unsigned int i = 0; i < n; ++i)
            {
              const double phi_i = fe_values.shape_value(i, q);
              local_r(i) += (kappa * s + conditions.stop_damping * U_n) * n_[component[i]] * phi_i * dx;
              if (K)
                for (unsigned int j = 0; j < n; ++j)
                  (*K)(i, j) += kappa * n_[component[i]] * n_[component[j]] * phi_i * fe_values.shape_value(j, q) * dx;
            }
        }
      return energy;
    }
  } // namespace

  template <int dim>
  ElasticForces<dim>::ElasticForces(const Part<dim> &part, const MaterialMap &materials, const FibreField<dim> &fibres,
                                    const PartBoundaryConditions &conditions)
    : part_(part)
    , materials_(materials)
    , fibres_(fibres)
    , conditions_(conditions)
  {
    std::set<types::material_id> mesh_ids;
    for (const auto &cell : part.triangulation().active_cell_iterators())
      mesh_ids.insert(cell->material_id());
    for (const auto id : mesh_ids)
      {
        AssertThrow(materials.count(id),
                    ExcSceneError("Part " + part.name() + ": its mesh has material id " + std::to_string(id) +
                                  " but the part's Material ids do not list it (add it and a subsection Material " +
                                  std::to_string(id) + ")."));
        AssertThrow(!materials.at(id).isochoric->uses_fibres() || fibres.defined(),
                    ExcSceneError("Part " + part.name() + ": the material of id " + std::to_string(id) + " is " +
                                  materials.at(id).description + ", which needs fibres; set Fibres/Source to constant or Poisson."));
        has_volumetric_ = has_volumetric_ || materials.at(id).volumetric != nullptr;
      }
    if (conditions.stop_stiffness > 0)
      {
        // The offset is an expression of the reference point: evaluated once, not in every assembly.
        FEValues<dim> values(part.mapping(), part.fe(), part.quadrature(), update_quadrature_points);
        stop_offsets_.resize(part.triangulation().n_active_cells());
        for (const auto &cell : part.dof_handler().active_cell_iterators())
          if (cell->is_locally_owned())
            {
              values.reinit(cell);
              for (const auto &X : values.get_quadrature_points())
                stop_offsets_[cell->active_cell_index()].push_back(
                  conditions.stop_offset(X[0], dim > 1 ? X[1] : 0.0, dim > 2 ? X[2] : 0.0));
            }
      }
  }

  template <int dim>
  const Material &ElasticForces<dim>::material_of(const types::material_id id) const
  {
    return materials_.at(id);
  }

  template <int dim>
  double ElasticForces<dim>::assemble(const TrilinosWrappers::MPI::Vector &d, const TrilinosWrappers::MPI::Vector &U,
                                      const double load_factor, const AffineConstraints<double> &constraints,
                                      TrilinosWrappers::MPI::Vector &residual, TrilinosWrappers::SparseMatrix *tangent,
                                      TrilinosWrappers::MPI::Vector *raw_residual) const
  {
    const FiniteElement<dim> &fe = part_.fe();
    const unsigned int        n  = fe.n_dofs_per_cell();
    FEValues<dim>             fe_values(part_.mapping(), fe, part_.quadrature(),
                                        update_values | update_gradients | update_JxW_values);
    FEValues<dim>             reduced(part_.mapping(), fe, part_.reduced_quadrature(), update_gradients | update_JxW_values);
    FEFaceValues<dim>         face_values(part_.mapping(), fe, part_.face_quadrature(),
                                          update_values | update_gradients | update_normal_vectors | update_JxW_values);
    const auto               &frames    = fibres_.frames(part_.quadrature());
    const FibreFrame          no_fibres = FibreFrame::standard();
    const double              kappa = conditions_.tether_stiffness, eta = conditions_.tether_damping;

    std::vector<unsigned int> component(n);
    for (unsigned int i = 0; i < n; ++i)
      component[i] = fe.system_to_component_index(i).first;

    std::vector<std::vector<Tensor<1, dim>>> grad_d(part_.quadrature().size(), std::vector<Tensor<1, dim>>(dim));
    std::vector<std::vector<Tensor<1, dim>>> grad_U(part_.quadrature().size(), std::vector<Tensor<1, dim>>(dim));
    std::vector<Tensor<2, dim>>              F(part_.quadrature().size()); // deformation gradients
    std::vector<std::vector<Tensor<1, dim>>> grad_d_reduced(part_.reduced_quadrature().size(), std::vector<Tensor<1, dim>>(dim));
    std::vector<std::vector<Tensor<1, dim>>> grad_d_face(part_.face_quadrature().size(), std::vector<Tensor<1, dim>>(dim));
    std::vector<Vector<double>>              d_values(part_.quadrature().size(), Vector<double>(dim));
    std::vector<Vector<double>>              U_values(part_.quadrature().size(), Vector<double>(dim));
    Vector<double>                           local_r(n);
    FullMatrix<double>                       local_K(n, n);
    std::vector<types::global_dof_index>     dofs(n);
    const AffineConstraints<double>          no_constraints;
    double                                   energy   = 0;
    bool                                     inverted = false;
    unsigned int                             first_inverted = numbers::invalid_unsigned_int;
    double                                   smallest_J     = std::numeric_limits<double>::infinity();

    residual = 0;
    if (tangent)
      *tangent = 0;
    if (raw_residual)
      *raw_residual = 0;
    for (const auto &cell : part_.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          try
            {
              local_r = 0;
              local_K = 0;
              FullMatrix<double> *K = tangent ? &local_K : nullptr;
              const Material     &material = material_of(cell->material_id());
              fe_values.reinit(cell);
              fe_values.get_function_gradients(d, grad_d);
              for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
                {
                  F[q]              = deformation_gradient<dim>(grad_d[q]);
                  smallest_J        = std::min(smallest_J, determinant(F[q])); // before a law throws on J <= 0
                  const FibreFrame &frame =
                    material.isochoric->uses_fibres() ? frames[cell->active_cell_index()][q] : no_fibres;
                  energy += add_stress_terms<dim>(*material.isochoric, F[q], frame, fe_values, q, component, local_r, K);
                }
              if (material.viscosity > 0)
                {
                  fe_values.get_function_gradients(U, grad_U);
                  for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
                    add_viscous_terms<dim>(material.viscosity, F[q], grad_U[q], fe_values, q, component, local_r);
                }
              if (material.volumetric)
                {
                  reduced.reinit(cell);
                  reduced.get_function_gradients(d, grad_d_reduced);
                  for (unsigned int q = 0; q < reduced.n_quadrature_points; ++q)
                    {
                      // The penalty's own points: a curved P2 element can fold here first, while
                      // det F at the Gauss points above is still well away from 0.
                      const Tensor<2, dim> F_reduced = deformation_gradient<dim>(grad_d_reduced[q]);
                      smallest_J                     = std::min(smallest_J, determinant(F_reduced));
                      energy += add_stress_terms<dim>(*material.volumetric, F_reduced, no_fibres, reduced, q, component,
                                                      local_r, K);
                    }
                }
              if ((kappa > 0 || eta > 0) && is_tethered(conditions_, cell))
                {
                  fe_values.get_function_values(d, d_values);
                  fe_values.get_function_values(U, U_values);
                  for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
                    {
                      const double dx = fe_values.JxW(q);
                      energy += 0.5 * kappa * (d_values[q] * d_values[q]) * dx;
                      for (unsigned int i = 0; i < n; ++i)
                        {
                          const double phi_i = fe_values.shape_value(i, q);
                          local_r(i) += (kappa * d_values[q][component[i]] + eta * U_values[q][component[i]]) * phi_i * dx;
                          if (K)
                            for (unsigned int j = 0; j < n; ++j)
                              if (component[i] == component[j])
                                local_K(i, j) += kappa * phi_i * fe_values.shape_value(j, q) * dx;
                        }
                    }
                }
              if (conditions_.stop_stiffness > 0)
                {
                  fe_values.get_function_values(d, d_values);
                  fe_values.get_function_values(U, U_values);
                  energy += add_stop_terms<dim>(conditions_, stop_offsets_[cell->active_cell_index()], d_values, U_values,
                                                fe_values, component, local_r, K);
                }
              for (const unsigned int f : cell->face_indices())
                if (cell->face(f)->at_boundary())
                  {
                    const auto c = conditions_.conditions.find(cell->face(f)->boundary_id());
                    if (c == conditions_.conditions.end() || c->second.type != "pressure")
                      continue;
                    const double p = load_factor * c->second.pressure;
                    face_values.reinit(cell, f);
                    face_values.get_function_gradients(d, grad_d_face);
                    for (unsigned int q = 0; q < face_values.n_quadrature_points; ++q)
                      {
                        const Tensor<2, dim> F       = deformation_gradient<dim>(grad_d_face[q]);
                        const double         J       = determinant(F);
                        const Tensor<2, dim> F_inv_T = transpose(invert(F));
                        const Tensor<1, dim> n_      = F_inv_T * face_values.normal_vector(q);
                        const double         dA      = face_values.JxW(q);
                        // Traction t = -p J F^-T N; r = internal - external.
                        for (unsigned int i = 0; i < n; ++i)
                          local_r(i) += p * J * n_[component[i]] * face_values.shape_value(i, q) * dA;
                        if (K)
                          for (unsigned int j = 0; j < n; ++j)
                            {
                              const Tensor<1, dim> &g_j   = face_values.shape_grad(j, q);
                              const double          trace = F_inv_T[component[j]] * g_j; // F^-T : grad phi_j
                              const Tensor<1, dim>  dn    = trace * n_ - n_[component[j]] * (F_inv_T * g_j);
                              for (unsigned int i = 0; i < n; ++i)
                                local_K(i, j) += p * J * dn[component[i]] * face_values.shape_value(i, q) * dA;
                            }
                      }
                  }
            }
          catch (ExceptionBase &)
            {
              // An inverted element (J <= 0): the state is unphysical. Keep assembling so that
              // every rank reaches the collective calls, and report it through the energy.
              inverted       = true;
              first_inverted = std::min(first_inverted, cell->active_cell_index());
              continue;
            }
          cell->get_dof_indices(dofs);
          if (raw_residual)
            no_constraints.distribute_local_to_global(local_r, dofs, *raw_residual);
          if (tangent)
            constraints.distribute_local_to_global(local_K, local_r, dofs, *tangent, residual);
          else
            constraints.distribute_local_to_global(local_r, dofs, residual);
        }
    residual.compress(VectorOperation::add);
    if (tangent)
      tangent->compress(VectorOperation::add);
    if (raw_residual)
      raw_residual->compress(VectorOperation::add);
    first_inverted_cell_ = Utilities::MPI::min(first_inverted, part_.comm());
    smallest_jacobian_   = Utilities::MPI::min(smallest_J, part_.comm());
    if (Utilities::MPI::logical_or(inverted, part_.comm()))
      return std::numeric_limits<double>::quiet_NaN();
    return Utilities::MPI::sum(energy, part_.comm());
  }

  template <int dim>
  double ElasticForces<dim>::nodal_forces(const TrilinosWrappers::MPI::Vector &d, const TrilinosWrappers::MPI::Vector &U,
                                          TrilinosWrappers::MPI::Vector &f) const
  {
    const double energy = assemble(d, U, 1.0, AffineConstraints<double>(), f, nullptr);
    if (!std::isfinite(energy))
      {
        // Every rank holds the whole (replicated) mesh: any can say where the element is.
        std::ostringstream where;
        if (first_inverted_cell_ != numbers::invalid_unsigned_int)
          for (const auto &cell : part_.triangulation().active_cell_iterators())
            if (cell->active_cell_index() == first_inverted_cell_)
              where << " (element " << first_inverted_cell_ << ", reference centre " << cell->center()
                    << "; smallest det F " << smallest_jacobian_ << ")";
        AssertThrow(false, ExcSceneError("Part " + part_.name() + ": an element is inverted (J <= 0)" + where.str() +
                                         "; the part has deformed beyond what its mesh can represent (a smaller "
                                         "time step, a finer mesh or a stiffer volumetric penalty may help)."));
      }
    f *= -1.0;
    return energy;
  }

  template <int dim>
  CellQuantities ElasticForces<dim>::cell_quantities(const TrilinosWrappers::MPI::Vector &d) const
  {
    const unsigned int n_cells = part_.triangulation().n_active_cells();
    CellQuantities     result{Vector<float>(n_cells), Vector<float>(n_cells), Vector<float>(n_cells)};
    FEValues<dim>      fe_values(part_.mapping(), part_.fe(), part_.quadrature(), update_gradients | update_JxW_values);
    const auto        &frames    = fibres_.frames(part_.quadrature());
    const FibreFrame   no_fibres = FibreFrame::standard();
    std::vector<std::vector<Tensor<1, dim>>> grad_d(part_.quadrature().size(), std::vector<Tensor<1, dim>>(dim));
    for (const auto &cell : part_.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values.get_function_gradients(d, grad_d);
          const Material &material = material_of(cell->material_id());
          const bool      fibres   = fibres_.defined();
          double          volume = 0, J = 0, stretch = 0, von_mises = 0;
          for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
            {
              const FibreFrame  &frame = fibres ? frames[cell->active_cell_index()][q] : no_fibres;
              const Tensor<2, 3> F     = embed<dim>(deformation_gradient<dim>(grad_d[q]));
              Tensor<2, 3>       P     = material.isochoric->stress(F, frame);
              if (material.volumetric)
                P += material.volumetric->stress(F, frame);
              const double dx = fe_values.JxW(q);
              volume += dx;
              J += determinant(F) * dx;
              stretch += (F * frame.v1).norm() * dx;
              von_mises += von_mises_stress(F, P) * dx;
            }
          const unsigned int index      = cell->active_cell_index();
          result.jacobian(index)        = J / volume;
          result.fibre_stretch(index)   = fibres ? stretch / volume : 0;
          result.von_mises_kPa(index)   = von_mises / volume / units::kPa;
        }
    return result;
  }

  template <int dim>
  double ElasticForces<dim>::largest_stretch_modulus(const TrilinosWrappers::MPI::Vector &d, const double patch) const
  {
    FEValues<dim>    fe_values(part_.mapping(), part_.fe(), part_.quadrature(),
                            update_values | update_gradients | update_quadrature_points | update_JxW_values);
    const auto      &frames    = fibres_.frames(part_.quadrature());
    const FibreFrame no_fibres = FibreFrame::standard();
    const unsigned int n_q = part_.quadrature().size();
    std::vector<std::vector<Tensor<1, dim>>> grad_d(n_q, std::vector<Tensor<1, dim>>(dim));
    std::vector<Vector<double>>              d_values(n_q, Vector<double>(dim));
    // Per patch (the cube of side @p patch the current position falls in): the integrals of
    // the modulus and of the volume, as (i, j, k, integral, volume) records.
    std::map<std::array<long, 3>, std::pair<double, double>> patches;
    double largest_point = 0;
    for (const auto &cell : part_.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values.get_function_gradients(d, grad_d);
          fe_values.get_function_values(d, d_values);
          const MaterialLaw &law = *material_of(cell->material_id()).isochoric;
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const FibreFrame &frame   = fibres_.defined() ? frames[cell->active_cell_index()][q] : no_fibres;
              const double      modulus = equivalent_stretch_modulus(law, embed<dim>(deformation_gradient<dim>(grad_d[q])),
                                                                     frame, dim);
              largest_point = std::max(largest_point, modulus);
              if (patch <= 0)
                continue;
              std::array<long, 3> key{0, 0, 0};
              for (unsigned int c = 0; c < dim; ++c)
                key[c] = static_cast<long>(std::floor((fe_values.quadrature_point(q)[c] + d_values[q][c]) / patch));
              auto &sums = patches[key];
              sums.first += modulus * fe_values.JxW(q);
              sums.second += fe_values.JxW(q);
            }
        }
    if (patch <= 0)
      return Utilities::MPI::max(largest_point, part_.comm());
    // A patch can hold points of several ranks: every rank's sums, merged.
    std::vector<double> records;
    for (const auto &[key, sums] : patches)
      records.insert(records.end(), {double(key[0]), double(key[1]), double(key[2]), sums.first, sums.second});
    std::map<std::array<long, 3>, std::pair<double, double>> merged;
    for (const auto &from_rank : Utilities::MPI::all_gather(part_.comm(), records))
      for (std::size_t r = 0; r + 4 < from_rank.size(); r += 5)
        {
          auto &sums = merged[{long(from_rank[r]), long(from_rank[r + 1]), long(from_rank[r + 2])}];
          sums.first += from_rank[r + 3];
          sums.second += from_rank[r + 4];
        }
    double largest = 0;
    for (const auto &[key, sums] : merged)
      if (sums.second > 0)
        largest = std::max(largest, sums.first / sums.second);
    return largest;
  }

  // ------------------------------------------------------------------ force density
  template <int dim>
  ForceDensityProjection<dim>::ForceDensityProjection(const Part<dim> &part, const bool lumped)
    : lumped_(lumped)
  {
    const DoFHandler<dim> &dofs = part.dof_handler();
    DynamicSparsityPattern dsp(part.locally_relevant_dofs());
    DoFTools::make_sparsity_pattern(dofs, dsp);
    SparsityTools::distribute_sparsity_pattern(dsp, part.locally_owned_dofs(), part.comm(), part.locally_relevant_dofs());
    mass_.reinit(part.locally_owned_dofs(), part.locally_owned_dofs(), dsp, part.comm());
    FEValues<dim>      fe_values(part.mapping(), part.fe(), part.quadrature(), update_values | update_JxW_values);
    const unsigned int n = part.fe().n_dofs_per_cell();
    FullMatrix<double> local(n, n);
    std::vector<types::global_dof_index> indices(n);
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          local = 0;
          for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
            for (unsigned int i = 0; i < n; ++i)
              for (unsigned int j = 0; j < n; ++j)
                if (part.fe().system_to_component_index(i).first == part.fe().system_to_component_index(j).first)
                  local(i, j) += fe_values.shape_value(i, q) * fe_values.shape_value(j, q) * fe_values.JxW(q);
          cell->get_dof_indices(indices);
          mass_.add(indices, local);
        }
    mass_.compress(VectorOperation::add);
    if (lumped)
      {
        // HRZ lumping: the diagonal, scaled so that the lumped mass of each component is the
        // part's volume.
        lumped_mass_ = part.make_vector();
        double diagonal_sum = 0;
        for (const auto i : part.locally_owned_dofs())
          {
            lumped_mass_[i] = mass_.diag_element(i);
            diagonal_sum += lumped_mass_[i];
          }
        lumped_mass_.compress(VectorOperation::insert);
        diagonal_sum = Utilities::MPI::sum(diagonal_sum, part.comm());
        lumped_mass_ *= dim * part.reference_volume() / diagonal_sum;
        inverse_lumped_mass_ = lumped_mass_;
        for (const auto i : part.locally_owned_dofs())
          inverse_lumped_mass_[i] = 1.0 / lumped_mass_[i];
        inverse_lumped_mass_.compress(VectorOperation::insert);
      }
  }

  template <int dim>
  void ForceDensityProjection<dim>::project(const TrilinosWrappers::MPI::Vector &f, TrilinosWrappers::MPI::Vector &F) const
  {
    if (lumped_)
      {
        F = f;
        F.scale(inverse_lumped_mass_);
        return;
      }
    SolverControl                             control(500, 1e-12 * f.l2_norm() + 1e-300);
    SolverCG<TrilinosWrappers::MPI::Vector>   cg(control);
    TrilinosWrappers::PreconditionJacobi      jacobi;
    jacobi.initialize(mass_);
    F = 0;
    cg.solve(mass_, F, f, jacobi);
  }

  template class ElasticForces<2>;
  template class ElasticForces<3>;
  template class ForceDensityProjection<2>;
  template class ForceDensityProjection<3>;
} // namespace valsalva::structure
