#include <valsalva/base/exceptions.h>
#include <valsalva/base/mesh.h>
#include <valsalva/base/parameters.h>
#include <valsalva/coupling/immersed_coupling.h>
#include <valsalva/coupling/nearby_points.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/fe_values_extractors.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/full_matrix.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace valsalva::coupling
{
  using namespace dealii;

  namespace
  {
    /// sum_q a_q b_q in four interleaved partial sums: independent additions that proceed in
    /// parallel, where a single running sum waits on each addition before the next.
    double dot_product(const double *a, const double *b, const unsigned int n)
    {
      double       s0 = 0, s1 = 0, s2 = 0, s3 = 0;
      unsigned int q  = 0;
      for (; q + 4 <= n; q += 4)
        {
          s0 += a[q] * b[q];
          s1 += a[q + 1] * b[q + 1];
          s2 += a[q + 2] * b[q + 2];
          s3 += a[q + 3] * b[q + 3];
        }
      for (; q < n; ++q)
        s0 += a[q] * b[q];
      return (s0 + s1) + (s2 + s3);
    }

    /// The weights of a 3D box cell, x fastest: w(i, j, k) = f_x(i) f_y(j) f_z(k) (t_x(i) + t_y(j)
    /// + t_z(k)), with f = (f_x, f_y, f_z) n apiece. With the line's length a constant
    /// (n_fixed; 0: n) the compiler unrolls the rows; Q2 cells have 4 points per line.
    template <unsigned int n_fixed>
    void box_weights_3d(const double *f, const std::array<std::array<double, 8>, 3> &t, const unsigned int n,
                        double *w)
    {
      const unsigned int m = n_fixed != 0 ? n_fixed : n;
      for (unsigned int kz = 0; kz < m; ++kz)
        for (unsigned int j = 0; j < m; ++j)
          {
            const double f_yz = f[m + j] * f[2 * m + kz], t_yz = t[1][j] + t[2][kz];
            for (unsigned int i = 0; i < m; ++i)
              *w++ = f[i] * f_yz * (t[0][i] + t_yz);
          }
    }

    /// m += the moments 1, s, s s^T of a kernel that is a product of 1D factors f[d][i] at the
    /// offsets s[d][i] (n per axis): each is a product of 1D sums, prod_d sum_i f_di s_di^k_d.
    template <int dim>
    void add_separable_moments(const std::array<std::array<double, 8>, dim> &f,
                               const std::array<std::array<double, 8>, dim> &s, const unsigned int n, double *m)
    {
      std::array<std::array<double, 3>, dim> sums{}; // sum_i f s^k, k = 0, 1, 2
      for (unsigned int d = 0; d < dim; ++d)
        for (unsigned int i = 0; i < n; ++i)
          {
            sums[d][0] += f[d][i];
            sums[d][1] += f[d][i] * s[d][i];
            sums[d][2] += f[d][i] * s[d][i] * s[d][i];
          }
      // The moment with powers k_d along the axes.
      auto moment = [&](const std::array<unsigned int, dim> &k) {
        double product = 1;
        for (unsigned int d = 0; d < dim; ++d)
          product *= sums[d][k[d]];
        return product;
      };
      std::array<unsigned int, dim> k{};
      m[0] += moment(k);
      for (unsigned int a = 0; a < dim; ++a)
        {
          k.fill(0);
          k[a] = 1;
          m[1 + a] += moment(k);
          for (unsigned int b = 0; b < dim; ++b)
            {
              k.fill(0);
              k[a] += 1;
              k[b] += 1;
              m[1 + dim + a * dim + b] += moment(k);
            }
        }
    }
  } // namespace

  void CouplingParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.declare_entry("Kernel", "IB_4", Patterns::Selection(kernel_names()),
                      "How the part is coupled to the fluid: variational (the fluid's shape functions at the "
                      "Lagrangian points) or a regularized delta kernel IB_3, IB_4, IB_6 of width one Eulerian "
                      "node spacing. The paper uses IB_3 for the wall and IB_6 for the leaflets.");
    prm.declare_entry("Coupling points", "quadrature", Patterns::Selection("quadrature|nodes"),
                      "Where the part meets the fluid: quadrature (Gauss points per element, chosen by Point "
                      "density and Minimum points; the force density is spread) or nodes (one point per FE "
                      "node: the nodal forces themselves are spread and each node moves with the fluid "
                      "velocity interpolated there, as IBAMR's nodal quadrature; no mass matrix, and for P2 "
                      "elements 5 to 10 times fewer points). With nodes the node spacing must stay below "
                      "about half the Eulerian spacing, or the fluid leaks between them; the log reports it.");
    prm.declare_entry("Point density", "2", Patterns::Double(0),
                      "Lagrangian quadrature points per Eulerian node spacing along the longest deformed edge "
                      "of each element (IBAMR's rule; 2 keeps points about half a spacing apart).");
    prm.declare_entry("Minimum points", "0", Patterns::Integer(0),
                      "Fewest Gauss points per direction of an element's coupling rule; 0: degree + 1.");
    prm.declare_entry("Search margin", "0.5", Patterns::Double(0),
                      "How far (in Eulerian node spacings) points may move before the point-to-cell search "
                      "is redone.");
  }

  void CouplingParameters::parse_parameters(ParameterHandler &prm, const std::string &path)
  {
    kernel        = parse_kernel(path + "/Kernel", prm.get("Kernel"));
    point_density = prm.get_double("Point density");
    check_positive(path + "/Point density", point_density);
    min_points    = prm.get_integer("Minimum points");
    nodal         = prm.get("Coupling points") == "nodes";
    search_margin = prm.get_double("Search margin");
    check_positive(path + "/Search margin", search_margin);
  }

  template <int dim>
  ImmersedCoupling<dim>::ImmersedCoupling(const CouplingParameters &parameters, const structure::Part<dim> &part,
                                          const DoFHandler<dim> &fluid_dofs, const Mapping<dim> &fluid_mapping,
                                          const AffineConstraints<double> &hanging_node_constraints)
    : parameters_(parameters)
    , part_(part)
    , fluid_dofs_(fluid_dofs)
    , fluid_mapping_(fluid_mapping)
    , hanging_node_constraints_(hanging_node_constraints)
    , comm_(part.comm())
    , points_(part, parameters.point_density, parameters.min_points, parameters.nodal)
  {
    reinit();
  }

  template <int dim>
  void ImmersedCoupling<dim>::reinit()
  {
    const unsigned int degree = fluid_dofs_.get_fe().base_element(0).degree;
    spacing_                  = shortest_cell_edge(fluid_dofs_.get_triangulation()) / degree;
    search_valid_ = false;
    candidates_.clear();
  }

  template <int dim>
  void ImmersedCoupling<dim>::move_points(const TrilinosWrappers::MPI::Vector &d)
  {
    const bool rules_changed = points_.update(d, spacing_);
    const auto &owned        = points_.positions();
    bool        redo         = rules_changed || !search_valid_ || searched_positions_.size() != owned.size();
    for (unsigned int k = 0; k < owned.size() && !redo; ++k)
      redo = owned[k].distance(searched_positions_[k]) > parameters_.search_margin * spacing_;
    if (Utilities::MPI::logical_or(redo, comm_))
      search();
    else
      {
        // The touched points' new positions, from their owners.
        unflatten<dim>(exchange_.send_to_touching(flatten<dim>(owned), dim), touched_positions_);
      }
    compute_weights();
  }

  template <int dim>
  void ImmersedCoupling<dim>::search()
  {
    std::tie(first_local_, n_global_) = first_and_total(points_.n_points(), comm_);
    const double reach = (half_support(parameters_.kernel) + parameters_.search_margin) * spacing_ * (1 + 1e-10);
    std::vector<std::pair<CellId, BoundingBox<dim>>> cell_boxes;
    for (const auto &cell : fluid_dofs_.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          auto box = fluid_mapping_.get_bounding_box(cell);
          box.extend(reach);
          cell_boxes.emplace_back(cell->id(), box);
        }
    // Only the points within reach of this rank's cells come here (numbered among them, in
    // the order of their global numbers).
    PointsByCell<dim>        by_cell = points_in_cell_boxes(cell_boxes, points_.positions(), first_local_, comm_);
    const NearbyPoints<dim> &nearby  = by_cell.nearby;
    candidates_.clear();
    unsigned int k = 0;
    for (const auto &cell : fluid_dofs_.active_cell_iterators())
      if (cell->is_locally_owned())
        if (auto &found = by_cell.in_cell[k++]; !found.empty())
          candidates_.push_back({cell, std::move(found), {}, {}, {}, {}, {}, {}, {}});
    // From here on a candidate's points are numbered among the points this rank touches.
    std::vector<unsigned int> touched_nearby;
    for (const auto &c : candidates_)
      touched_nearby.insert(touched_nearby.end(), c.points.begin(), c.points.end());
    std::sort(touched_nearby.begin(), touched_nearby.end());
    touched_nearby.erase(std::unique(touched_nearby.begin(), touched_nearby.end()), touched_nearby.end());
    for (auto &c : candidates_)
      for (auto &l : c.points)
        l = std::lower_bound(touched_nearby.begin(), touched_nearby.end(), l) - touched_nearby.begin();
    touched_.clear();
    touched_positions_.clear();
    for (const unsigned int i : touched_nearby)
      {
        touched_.push_back(nearby.ids[i]);
        touched_positions_.push_back(nearby.positions[i]);
      }
    exchange_.reinit(n_global_, first_local_, points_.n_points(), touched_, {1, dim, 1 + dim, 1 + dim + dim * dim},
                     comm_);
    if (parameters_.kernel != Kernel::variational)
      find_box_cells();
    searched_positions_ = points_.positions();
    const unsigned int counts[2] = {static_cast<unsigned int>(nearby.ids.size()), static_cast<unsigned int>(touched_.size())};
    unsigned int       most[2];
    Utilities::MPI::max(ArrayView<const unsigned int>(counts, 2), comm_, ArrayView<unsigned int>(most, 2));
    most_received_ = most[0];
    most_touched_  = most[1];
    search_valid_       = true;
    ++n_searches_;
  }

  template <int dim>
  void ImmersedCoupling<dim>::add_cell_loads(std::map<CellId, unsigned int> &loads) const
  {
    for (const auto &c : candidates_)
      loads[c.cell->id()] += c.points.size();
  }

  template <int dim>
  QGauss<dim> ImmersedCoupling<dim>::kernel_quadrature() const
  {
    return QGauss<dim>(fluid_dofs_.get_fe().base_element(0).degree + 2);
  }

  template <int dim>
  void ImmersedCoupling<dim>::find_box_cells()
  {
    // A cell is a box when its mapped quadrature points are the tensor product of their
    // coordinates along the axes (QGauss orders them with x running fastest) and JxW_q the
    // product of the 1D weights scaled by the cell's extents.
    const QGauss<1>     line(fluid_dofs_.get_fe().base_element(0).degree + 2);
    const unsigned int  n = line.size();
    const QGauss<dim>   quadrature = kernel_quadrature();
    FEValues<dim>       values(fluid_mapping_, fluid_dofs_.get_fe(), quadrature,
                               update_quadrature_points | update_JxW_values);
    for (auto &c : candidates_)
      {
        values.reinit(c.cell);
        const auto                           extent = c.cell->bounding_box();
        std::array<std::vector<double>, dim> axes, weights;
        for (unsigned int d = 0, stride = 1; d < dim; ++d, stride *= n)
          for (unsigned int i = 0; i < n; ++i)
            {
              axes[d].push_back(values.quadrature_point(i * stride)[d]);
              weights[d].push_back(line.weight(i) * extent.side_length(d));
            }
        const double tolerance = 1e-12 * c.cell->diameter();
        bool         box       = true;
        for (unsigned int q = 0; q < quadrature.size() && box; ++q)
          {
            double product = 1;
            for (unsigned int d = 0, stride = 1; d < dim && box; ++d, stride *= n)
              {
                box = std::abs(values.quadrature_point(q)[d] - axes[d][(q / stride) % n]) <= tolerance;
                product *= weights[d][(q / stride) % n];
              }
            box = box && std::abs(product - values.JxW(q)) <= 1e-10 * values.JxW(q);
          }
        if (box)
          {
            c.axis_coordinates = axes;
            c.axis_weights     = weights;
          }
      }
  }

  template <int dim>
  bool ImmersedCoupling<dim>::axis_factors(const CellCandidates &c, const unsigned int l, PointLines &lines,
                                           AxisFactors &factors) const
  {
    const Point<dim>  &X       = position(l);
    const unsigned int n       = c.axis_coordinates[0].size();
    const unsigned int n_slots = lines.slots.size() / dim;
    Assert(n <= 8, ExcInternalError());
    for (unsigned int d = 0; d < dim; ++d)
      {
        const auto &x = c.axis_coordinates[d];
        for (unsigned int i = 0; i < n; ++i)
          factors.s[d][i] = (x[i] - X[d]) / spacing_;
        // Neighbouring cells share their quadrature lines: a point meets the same line of
        // x_i in every cell of a row, so the kernel is evaluated once per point and line.
        LineSlot *slots = &lines.slots[d * n_slots];
        LineSlot *slot  = std::find_if(slots, slots + n_slots, [&](const LineSlot &s) {
          return s.first == x[0] && s.last == x[n - 1];
        });
        if (slot == slots + n_slots)
          {
            slot        = slots + lines.next[d]++ % n_slots;
            slot->first = x[0];
            slot->last  = x[n - 1];
            slot->any   = false;
            for (unsigned int i = 0; i < n; ++i)
              {
                slot->f[i] = phi(parameters_.kernel, factors.s[d][i]) / spacing_ * c.axis_weights[d][i];
                slot->any  = slot->any || slot->f[i] != 0;
              }
          }
        if (!slot->any)
          return false;
        factors.f[d] = slot->f;
      }
    return true;
  }

  template <int dim>
  unsigned int ImmersedCoupling<dim>::n_line_slots() const
  {
    // A reach of r spacings spans 2 r / degree cells, and meets one more where it is not aligned.
    const double reach = half_support(parameters_.kernel) + parameters_.search_margin;
    return static_cast<unsigned int>(2 * reach / fluid_dofs_.get_fe().base_element(0).degree) + 2;
  }

  template <int dim>
  bool ImmersedCoupling<dim>::kernel_values(const FEValues<dim> &values, const unsigned int l, std::vector<double> &K) const
  {
    const unsigned int n_q = values.n_quadrature_points;
    K.resize(n_q);
    bool any = false;
    for (unsigned int q = 0; q < n_q; ++q)
      {
        K[q] = delta<dim>(parameters_.kernel, values.quadrature_point(q) - position(l), spacing_) * values.JxW(q);
        any  = any || K[q] != 0;
      }
    return any;
  }

  template <int dim>
  bool ImmersedCoupling<dim>::curved_cell_weights(const FEValues<dim> &values, const unsigned int l,
                                                  std::vector<double> &W) const
  {
    if (!kernel_values(values, l, W))
      return false;
    for (unsigned int q = 0; q < values.n_quadrature_points; ++q)
      if (W[q] != 0)
        W[q] *= correction(l, values.quadrature_point(q) - position(l));
    return true;
  }

  template <int dim>
  void ImmersedCoupling<dim>::box_cell_weights(const CellCandidates &c, const unsigned int k,
                                               std::vector<double> &W) const
  {
    // W at quadrature point (i, j, k) = f_x(i) f_y(j) f_z(k) (t_x(i) + t_y(j) + t_z(k)): the
    // kernel is the product of the cached 1D factors f, the correction a + b . s the sum of 1D
    // terms t_d = b_d s_d (a in the first axis). x runs fastest, as in QGauss.
    const unsigned int l      = c.reached[k];
    const unsigned int n      = c.axis_coordinates[0].size();
    const double      *f      = &c.reached_factors[k * dim * n];
    const double       a      = correction_a_[l];
    const auto        &b      = correction_b_[l];
    const auto        &X      = position(l);
    const double       scale  = 1 / spacing_;
    std::array<std::array<double, 8>, dim> t;
    for (unsigned int d = 0; d < dim; ++d)
      for (unsigned int i = 0; i < n; ++i)
        t[d][i] = (d == 0 ? a : 0.0) + b[d] * (c.axis_coordinates[d][i] - X[d]) * scale;
    W.resize(Utilities::fixed_power<dim>(n));
    double *w = W.data();
    if constexpr (dim == 2)
      for (unsigned int j = 0; j < n; ++j)
        for (unsigned int i = 0; i < n; ++i)
          *w++ = f[i] * f[n + j] * (t[0][i] + t[1][j]);
    else if (n == 4)
      box_weights_3d<4>(f, t, n, w);
    else
      box_weights_3d<0>(f, t, n, w);
  }

  template <int dim>
  template <typename Visit>
  void ImmersedCoupling<dim>::for_each_weighted_point(const CellCandidates &c, const FEValues<dim> &values,
                                                      std::vector<double> &W, const Visit &visit) const
  {
    if (is_box(c))
      for (unsigned int k = 0; k < c.reached.size(); ++k)
        {
          box_cell_weights(c, k, W);
          visit(c.reached[k], W);
        }
    else
      for (const unsigned int l : c.points)
        if (curved_cell_weights(values, l, W))
          visit(l, W);
  }

  template <int dim>
  void ImmersedCoupling<dim>::add_box_cell_moments(std::vector<double> &moments)
  {
    // Point by point (each point's line cache then stays in the first-level cache; cell by cell
    // it was a table of all points' lines, tens of MB, met in random order), and for each point
    // its box cells in candidate order, as before: the reached lists and the moments' sums
    // come out in the same order.
    const unsigned int        n     = touched_.size();
    const unsigned int        width = 1 + dim + dim * dim;
    std::vector<unsigned int> first_cell(n + 1, 0), cells;
    for (const auto &c : candidates_)
      if (is_box(c))
        for (const unsigned int l : c.points)
          ++first_cell[l + 1];
    std::partial_sum(first_cell.begin(), first_cell.end(), first_cell.begin());
    cells.resize(first_cell[n]);
    std::vector<unsigned int> filled(first_cell.begin(), first_cell.end() - 1);
    for (unsigned int k = 0; k < candidates_.size(); ++k)
      if (auto &c = candidates_[k]; is_box(c))
        {
          c.reached.clear();
          c.reached_factors.clear();
          for (const unsigned int l : c.points)
            cells[filled[l]++] = k;
        }
    const unsigned int n_slots = dim * n_line_slots();
    PointLines         lines;
    AxisFactors        factors;
    for (unsigned int l = 0; l < n; ++l)
      {
        lines.slots.assign(n_slots, LineSlot());
        lines.next.fill(0);
        double *m = &moments[l * width];
        for (unsigned int i = first_cell[l]; i < first_cell[l + 1]; ++i)
          {
            CellCandidates &c = candidates_[cells[i]];
            if (!axis_factors(c, l, lines, factors))
              continue;
            const unsigned int n_axis = c.axis_coordinates[0].size();
            c.reached.push_back(l);
            for (unsigned int d = 0; d < dim; ++d)
              c.reached_factors.insert(c.reached_factors.end(), factors.f[d].begin(), factors.f[d].begin() + n_axis);
            add_separable_moments<dim>(factors.f, factors.s, n_axis, m);
          }
      }
  }

  template <int dim>
  void ImmersedCoupling<dim>::compute_weights()
  {
    const unsigned int n = touched_.size();
    if (parameters_.kernel == Kernel::variational)
      {
        // Each point is held by the cells that contain it; a point that has drifted just outside
        // the fluid mesh (a part touching the boundary) by the cells it is nearest to, within
        // the search margin, which extrapolate the velocity a little.
        // claim(): marks the points of each cell inside it (within @p tolerance in unit
        // coordinates) and counts them in @p counts; with @p held, only points nobody holds.
        auto claim = [&](const double tolerance, std::vector<double> &counts, const std::vector<double> *held) {
          for (auto &c : candidates_)
            {
              if (!held)
                c.unit_points.assign(c.points.size(), Point<dim>::unit_vector(0) * (-1.0)); // -1: not held
              for (unsigned int k = 0; k < c.points.size(); ++k)
                {
                  const unsigned int l = c.points[k];
                  if (held && (*held)[l] != 0)
                    continue;
                  try
                    {
                      const Point<dim> unit = fluid_mapping_.transform_real_to_unit_cell(c.cell, position(l));
                      if (c.cell->reference_cell().contains_point(unit, tolerance))
                        {
                          c.unit_points[k] = unit;
                          counts[l] += 1;
                        }
                    }
                  catch (const typename Mapping<dim>::ExcTransformationFailed &)
                    {}
                }
            }
        };
        std::vector<double> holders(n, 0.0), near_holders(n, 0.0);
        claim(1e-10, holders, nullptr);
        std::vector<double> owned_holders = exchange_.sum_at_owners(holders, 1);
        // only points no cell holds exactly are claimed again with the margin
        const std::vector<double> held_anywhere = exchange_.send_to_touching(owned_holders, 1);
        claim(parameters_.search_margin, near_holders, &held_anywhere);
        const std::vector<double> owned_near = exchange_.sum_at_owners(near_holders, 1);
        for (unsigned int k = 0; k < owned_holders.size(); ++k)
          if (owned_holders[k] == 0)
            owned_holders[k] = owned_near[k];
        check_every_point_reached(owned_holders, 1);
        // a point on a face is shared by its cells
        for (auto &h : owned_holders)
          h = 1.0 / h;
        correction_a_ = exchange_.send_to_touching(owned_holders, 1);
        correction_b_.assign(n, Tensor<1, dim>());
        for (auto &c : candidates_)
          {
            c.held.clear();
            c.held_unit_points.clear();
            for (unsigned int k = 0; k < c.points.size(); ++k)
              if (c.unit_points[k][0] >= -0.5)
                {
                  c.held.push_back(c.points[k]);
                  c.held_unit_points.push_back(c.unit_points[k]);
                }
          }
        return;
      }

    // Moments of the kernel over the fluid quadrature points: 1, y, y y^T (y in units of h).
    const unsigned int  width = 1 + dim + dim * dim;
    std::vector<double> moments(n * width, 0.0);
    const QGauss<dim>   quadrature = kernel_quadrature();
    FEValues<dim>       fe_values(fluid_mapping_, fluid_dofs_.get_fe(), quadrature,
                                  update_quadrature_points | update_JxW_values);
    add_box_cell_moments(moments);
    std::vector<double> K;
    for (auto &c : candidates_)
      {
        if (is_box(c))
          continue;
        fe_values.reinit(c.cell);
        for (const unsigned int l : c.points)
          {
            if (!kernel_values(fe_values, l, K))
              continue;
            for (unsigned int q = 0; q < quadrature.size(); ++q)
            {
              const double k = K[q];
              if (k == 0)
                continue;
              const Tensor<1, dim> y = fe_values.quadrature_point(q) - position(l);
              const Tensor<1, dim> s = y / spacing_;
              double              *m = &moments[l * width];
              m[0] += k;
              for (unsigned int i = 0; i < dim; ++i)
                {
                  m[1 + i] += k * s[i];
                  for (unsigned int j = 0; j < dim; ++j)
                    m[1 + dim + i * dim + j] += k * s[i] * s[j];
                }
            }
          }
      }
    // The owners solve for their points' corrections and send them to the ranks touching them.
    const std::vector<double> owned_moments = exchange_.sum_at_owners(moments, width);
    check_every_point_reached(owned_moments, width);
    const unsigned int  n_owned = exchange_.n_owned();
    std::vector<double> owned_corrections(n_owned * (1 + dim));
    FullMatrix<double>  A(dim + 1, dim + 1), A_inverse(dim + 1, dim + 1);
    for (unsigned int k = 0; k < n_owned; ++k)
      {
        const double *m = &owned_moments[k * width];
        double       *r = &owned_corrections[k * (1 + dim)];
        // Solve [M0 M1^T; M1 M2] (a, b) = (1, 0).
        A(0, 0) = m[0];
        for (unsigned int i = 0; i < dim; ++i)
          {
            A(0, 1 + i) = A(1 + i, 0) = m[1 + i];
            for (unsigned int j = 0; j < dim; ++j)
              A(1 + i, 1 + j) = m[1 + dim + i * dim + j];
          }
        const double scale = std::pow(m[0], dim + 1);
        if (std::abs(A.determinant()) > 1e-10 * scale)
          {
            A_inverse.invert(A);
            for (unsigned int i = 0; i < 1 + dim; ++i)
              r[i] = A_inverse(i, 0);
          }
        else
          r[0] = 1.0 / m[0]; // too few fluid points for the linear correction
      }
    const std::vector<double> corrections = exchange_.send_to_touching(owned_corrections, 1 + dim);
    correction_a_.resize(n);
    correction_b_.resize(n);
    for (unsigned int l = 0; l < n; ++l)
      {
        correction_a_[l] = corrections[l * (1 + dim)];
        for (unsigned int i = 0; i < dim; ++i)
          correction_b_[l][i] = corrections[l * (1 + dim) + 1 + i];
      }
  }

  template <int dim>
  void ImmersedCoupling<dim>::check_every_point_reached(const std::vector<double> &owned_values,
                                                        const unsigned int         width) const
  {
    // Every rank stops with the same message: the first point (over all ranks) no fluid cell
    // reached, its position sent from its owner.
    unsigned int first = n_global_;
    for (unsigned int k = 0; k < exchange_.n_owned() && first == n_global_; ++k)
      if (!(owned_values[k * width] > 0))
        first = first_local_ + k;
    first = Utilities::MPI::min(first, comm_);
    if (first < n_global_)
      {
        Point<dim> unreached;
        if (first >= first_local_ && first < first_local_ + exchange_.n_owned())
          unreached = points_.positions()[first - first_local_];
        unreached = Point<dim>(Utilities::MPI::sum(static_cast<const Tensor<1, dim> &>(unreached), comm_));
        std::ostringstream s;
        s << "Part " << part_.name() << ": the Lagrangian point " << unreached
          << " is outside the fluid domain (no fluid cell within the reach of the coupling kernel "
          << kernel_name(parameters_.kernel) << "). Keep the parts inside the fluid mesh, away from its boundary.";
        AssertThrow(false, ExcSceneError(s.str()));
      }
  }

  template <int dim>
  void ImmersedCoupling<dim>::spread_point_values(const std::vector<Tensor<1, dim>> &F,
                                                  TrilinosWrappers::MPI::Vector     &rhs) const
  {
    AssertDimension(F.size(), points_.n_points());
    // The weighted point forces, from their owners to the ranks whose cells they touch.
    std::vector<Tensor<1, dim>> weighted(F.size());
    for (unsigned int k = 0; k < F.size(); ++k)
      weighted[k] = F[k] * points_.weights()[k];
    std::vector<Tensor<1, dim>> all_F(touched_.size());
    unflatten<dim>(exchange_.send_to_touching(flatten<dim>(weighted), dim), all_F);

    const auto                          &fe = fluid_dofs_.get_fe();
    std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell()), velocity_dofs;
    std::vector<unsigned int>            velocity_shapes, velocity_components;
    for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
      if (fe.system_to_component_index(i).first < dim)
        {
          velocity_shapes.push_back(i);
          velocity_components.push_back(fe.system_to_component_index(i).first);
        }
    Vector<double>                   cell_rhs(velocity_shapes.size());
    const FEValuesExtractors::Vector velocity(0);

    auto add_cell = [&](const typename DoFHandler<dim>::active_cell_iterator &cell) {
      cell->get_dof_indices(dofs);
      velocity_dofs.resize(velocity_shapes.size());
      for (unsigned int k = 0; k < velocity_shapes.size(); ++k)
        velocity_dofs[k] = dofs[velocity_shapes[k]];
      hanging_node_constraints_.distribute_local_to_global(cell_rhs, velocity_dofs, rhs);
    };

    if (parameters_.kernel == Kernel::variational)
      for (const auto &c : candidates_)
        {
          if (c.held.empty())
            continue;
          const auto   &held = c.held;
          FEValues<dim> values(fluid_mapping_, fe, Quadrature<dim>(c.held_unit_points), update_values);
          values.reinit(c.cell);
          cell_rhs = 0;
          for (unsigned int p = 0; p < held.size(); ++p)
            for (unsigned int k = 0; k < velocity_shapes.size(); ++k)
              cell_rhs(k) += correction_a_[held[p]] * (values[velocity].value(velocity_shapes[k], p) * all_F[held[p]]);
          add_cell(c.cell);
        }
    else
      {
        const QGauss<dim> quadrature = kernel_quadrature();
        FEValues<dim>     values(fluid_mapping_, fe, quadrature, update_values | update_quadrature_points | update_JxW_values);
        std::vector<Tensor<1, dim>> g(quadrature.size());
        std::vector<double>         K;
        for (const auto &c : candidates_)
          {
            if (is_box(c) && c.reached.empty())
              continue;
            values.reinit(c.cell);
            std::fill(g.begin(), g.end(), Tensor<1, dim>());
            bool touched = false;
            for_each_weighted_point(c, values, K, [&](const unsigned int l, const std::vector<double> &W) {
              for (unsigned int q = 0; q < quadrature.size(); ++q)
                g[q] += W[q] * all_F[l];
              touched = true;
            });
            if (!touched)
              continue;
            // Taylor-Hood is primitive: each velocity shape function has one nonzero component.
            cell_rhs = 0;
            for (unsigned int k = 0; k < velocity_shapes.size(); ++k)
              {
                const unsigned int component = velocity_components[k];
                double             sum       = 0;
                for (unsigned int q = 0; q < quadrature.size(); ++q)
                  sum += values.shape_value(velocity_shapes[k], q) * g[q][component];
                cell_rhs(k) = sum;
              }
            add_cell(c.cell);
          }
      }
    rhs.compress(VectorOperation::add);
  }

  template <int dim>
  std::vector<Tensor<1, dim>>
  ImmersedCoupling<dim>::interpolate_point_values(const TrilinosWrappers::MPI::BlockVector &solution) const
  {
    const auto                      &fe = fluid_dofs_.get_fe();
    const FEValuesExtractors::Vector velocity(0);
    std::vector<double>              sums(touched_.size() * dim, 0.0);
    std::vector<Tensor<1, dim>>      u;
    if (parameters_.kernel == Kernel::variational)
      for (const auto &c : candidates_)
        {
          if (c.held.empty())
            continue;
          const auto   &held = c.held;
          FEValues<dim> values(fluid_mapping_, fe, Quadrature<dim>(c.held_unit_points), update_values);
          values.reinit(c.cell);
          u.resize(held.size());
          values[velocity].get_function_values(solution, u);
          for (unsigned int p = 0; p < held.size(); ++p)
            for (unsigned int d = 0; d < dim; ++d)
              sums[held[p] * dim + d] += correction_a_[held[p]] * u[p][d];
        }
    else
      {
        const QGauss<dim> quadrature = kernel_quadrature();
        FEValues<dim>     values(fluid_mapping_, fe, quadrature, update_values | update_quadrature_points | update_JxW_values);
        const unsigned int n_q = quadrature.size();
        u.resize(n_q);
        // The cell's velocity by component (u_d[q]), so that each point's sums run over
        // contiguous weights and values.
        std::array<std::vector<double>, dim> u_components;
        for (auto &component : u_components)
          component.resize(n_q);
        std::vector<double> W;
        for (const auto &c : candidates_)
          {
            if (is_box(c) && c.reached.empty())
              continue;
            values.reinit(c.cell);
            bool evaluated = false; // the velocity is evaluated only on cells that a kernel reaches
            for_each_weighted_point(c, values, W, [&](const unsigned int l, const std::vector<double> &weights) {
              if (!evaluated)
                {
                  values[velocity].get_function_values(solution, u);
                  for (unsigned int q = 0; q < n_q; ++q)
                    for (unsigned int d = 0; d < dim; ++d)
                      u_components[d][q] = u[q][d];
                  evaluated = true;
                }
              for (unsigned int d = 0; d < dim; ++d)
                sums[l * dim + d] += dot_product(weights.data(), u_components[d].data(), n_q);
            });
          }
      }
    std::vector<Tensor<1, dim>> result(points_.n_points());
    unflatten<dim>(exchange_.sum_at_owners(sums, dim), result);
    return result;
  }

  template <int dim>
  void ImmersedCoupling<dim>::spread(const TrilinosWrappers::MPI::Vector &F, TrilinosWrappers::MPI::Vector &rhs) const
  {
    spread_point_values(points_.evaluate(F), rhs);
  }

  template <int dim>
  void ImmersedCoupling<dim>::interpolate(const TrilinosWrappers::MPI::BlockVector &solution,
                                          TrilinosWrappers::MPI::Vector             &b) const
  {
    points_.assemble(interpolate_point_values(solution), b);
  }

  template class ImmersedCoupling<2>;
  template class ImmersedCoupling<3>;
} // namespace valsalva::coupling
