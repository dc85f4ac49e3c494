#pragma once
/**
 * The immersed coupling of one Lagrangian part with the Eulerian fluid: interpolation of the
 * fluid velocity to the part's Lagrangian points (then, by an L2 projection, to the part's
 * velocity field) and spreading of the part's force density to the fluid's momentum
 * right-hand side. Both use the same weights, so spreading is the exact adjoint of
 * interpolation: <spread(F), u> = sum_l w_l F(X_l) . interpolate(u)(X_l).
 *
 * Kernels:
 *  - variational: the fluid's shape functions at the points, U(X_l) = sum_i u_i phi_i(X_l);
 *  - IB_3, IB_4, IB_6: a regularized delta between each point and the fluid's quadrature points,
 *    U(X_l) = sum_q u(x_q) K_lq with K_lq = delta_h(x_q - X_l) JxW_q (a_l + b_l . (x_q - X_l)).
 *    The width h is the finest Eulerian node spacing (cell size / velocity degree; the parts
 *    live in the finest band of the mesh). The linear correction (a_l, b_l) makes the discrete
 *    zeroth and first moments exact on the unstructured quadrature points (and where the kernel
 *    is cut by a wall), so total force and torque are kept by spreading and constant and linear
 *    velocities are reproduced by interpolation.
 *
 * Distributed: the part's point positions are gathered on every rank (for the search); each
 * rank works on its own fluid cells and the points they touch. The partial point values are
 * summed at each point's owner and sent back only to the ranks that touch it (PointExchange).
 * The point-to-cell search keeps a margin and is redone only when a point moved more than that
 * margin since the last search.
 */
#include <valsalva/coupling/delta_kernels.h>
#include <valsalva/coupling/lagrangian_points.h>
#include <valsalva/coupling/point_exchange.h>
#include <valsalva/structure/part.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_parallel_block_vector.h>
#include <deal.II/lac/trilinos_vector.h>

#include <array>
#include <limits>
#include <map>
#include <memory>
#include <vector>

namespace valsalva::coupling
{
  struct CouplingParameters
  {
    Kernel       kernel        = Kernel::ib4;
    double       point_density = 2;   ///< Lagrangian points per Eulerian spacing
    unsigned int min_points    = 0;   ///< per direction; 0: element degree + 1
    bool         nodal         = false; ///< the part's FE nodes are the points (Coupling points = nodes)
    double       search_margin = 0.5; ///< in Eulerian spacings: movement allowed between searches

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm, const std::string &path);
  };

  template <int dim>
  class ImmersedCoupling
  {
  public:
    /// @p hanging_node_constraints of the fluid: spread forces on hanging nodes go to their masters.
    ImmersedCoupling(const CouplingParameters &parameters, const structure::Part<dim> &part,
                     const dealii::DoFHandler<dim> &fluid_dofs, const dealii::Mapping<dim> &fluid_mapping,
                     const dealii::AffineConstraints<double> &hanging_node_constraints);

    /// After the fluid mesh changed: recomputes the spacing and forgets the search.
    void reinit();
    /// Places the points in the configuration X + @p d (with ghosts): adapts the element
    /// rules, searches again if needed and computes the kernel weights.
    void move_points(const dealii::TrilinosWrappers::MPI::Vector &d);

    /// rhs += the spread of the force density @p F (FE field of the part, with ghosts); @p rhs
    /// has the layout of the fluid's velocity block (without ghosts).
    void spread(const dealii::TrilinosWrappers::MPI::Vector &F, dealii::TrilinosWrappers::MPI::Vector &rhs) const;
    /// b_i = int phi_i . U dX with U the fluid velocity of @p solution (with ghosts) at the points:
    /// the right-hand side of the L2 projection to the part's velocity field.
    void interpolate(const dealii::TrilinosWrappers::MPI::BlockVector &solution,
                     dealii::TrilinosWrappers::MPI::Vector             &b) const;

    /// The same at point level (this rank's points, LagrangianPoints order).
    void spread_point_values(const std::vector<dealii::Tensor<1, dim>> &F,
                             dealii::TrilinosWrappers::MPI::Vector     &rhs) const;
    std::vector<dealii::Tensor<1, dim>>
    interpolate_point_values(const dealii::TrilinosWrappers::MPI::BlockVector &solution) const;

    /// Adds to @p loads, per locally owned fluid cell, the number of points whose kernel may
    /// reach it (from the last search; nothing before the first): the cell's share of the work
    /// of weights, interpolation and spreading, for a weighted partition of the fluid mesh.
    void add_cell_loads(std::map<dealii::CellId, unsigned int> &loads) const;

    const LagrangianPoints<dim> &points() const { return points_; }
    /// The Eulerian spacing dx (and kernel width h).
    double       spacing() const { return spacing_; }
    unsigned int n_searches() const { return n_searches_; }
    /// At the last search, over the ranks: the most points a rank received (those near its
    /// cells' cover) and the most its cells touch (within the kernel's reach and the margin).
    unsigned int most_points_received() const { return most_received_; }
    unsigned int most_points_touched() const { return most_touched_; }
    /// The points of all ranks (as of the last search).
    unsigned int n_global_points() const { return n_global_; }
    const CouplingParameters &parameters() const { return parameters_; }

  private:
    /// Fluid cells of this rank with the (global) points that may touch them.
    struct CellCandidates
    {
      typename dealii::DoFHandler<dim>::active_cell_iterator cell;
      std::vector<unsigned int>                              points;
      /// variational: the unit coordinates of every candidate (x < -0.5: not in this cell), and
      /// the points the cell holds with their unit coordinates.
      std::vector<dealii::Point<dim>> unit_points;
      std::vector<unsigned int>       held;
      std::vector<dealii::Point<dim>> held_unit_points;
      /// Kernels: for a cell that is an axis-aligned box, the coordinates of its quadrature
      /// points along each axis and their 1D weights (JxW_q is their product); empty otherwise.
      /// The kernel, its moments and the weights then factor into dim 1D products.
      std::array<std::vector<double>, dim> axis_coordinates;
      std::array<std::vector<double>, dim> axis_weights;
      /// Box cells: the points whose kernel reaches a quadrature point of the cell, and their
      /// kernel factors f[d][i] (dim x n per point), kept from compute_weights() so that
      /// spreading and interpolation at the same positions do not evaluate the kernel again.
      std::vector<unsigned int> reached;
      std::vector<double>       reached_factors;
    };

    /// A point's kernel on a box cell, axis by axis: f[d][i] = phi(s) / h times the 1D weight
    /// and s[d][i] = (x_i - X_d) / h at the cell's i-th quadrature coordinate along axis d.
    struct AxisFactors
    {
      std::array<std::array<double, 8>, dim> f, s;
    };

    static bool is_box(const CellCandidates &c) { return !c.axis_coordinates[0].empty(); }
    void search();
    /// The position of the @p l-th touched point.
    const dealii::Point<dim> &position(const unsigned int l) const { return touched_positions_[l]; }
    /// Stops every rank if an owned point has no fluid cell within its kernel's reach
    /// (@p owned_values: @p width per owned point, the first its zeroth moment or holder count).
    void check_every_point_reached(const std::vector<double> &owned_values, const unsigned int width) const;
    /// Kernels: the moment corrections of every point; variational: which points each cell holds.
    void compute_weights();
    /// Finds the axis coordinates of the box cells among the candidates.
    void find_box_cells();
    /// A point's 1D kernel factors on one quadrature line (x_0 .. x_n-1) of box cells.
    struct LineSlot
    {
      double                first = std::numeric_limits<double>::quiet_NaN(), last = first;
      bool                  any   = false;
      std::array<double, 8> f{};
    };
    /// The lines one point met on the box cells so far: n_line_slots() per axis (axis d's from
    /// d n_line_slots()), replaced round-robin (next[d]).
    struct PointLines
    {
      std::vector<LineSlot>          slots;
      std::array<unsigned int, dim> next{};
    };
    /// Lines kept per point and axis: as many as cells a candidate's reach meets along an axis.
    unsigned int n_line_slots() const;
    /// The axis factors of point @p l on the box cell @p c (@p lines: the point's, as met on the
    /// cells before); false if the kernel misses the cell.
    bool axis_factors(const CellCandidates &c, const unsigned int l, PointLines &lines, AxisFactors &factors) const;
    /// Box cells: finds each one's reached points and their factors, and adds each point's
    /// kernel moments over them to @p moments (1 + dim + dim^2 per point, as compute_weights()).
    void add_box_cell_moments(std::vector<double> &moments);
    /// delta(x_q - X_l) JxW_q at the quadrature points of a candidate cell that is not a box
    /// (@p values reinit on it) into @p K; false if all are zero (the point's kernel does not
    /// reach the cell). Box cells take the axis factors instead.
    bool kernel_values(const dealii::FEValues<dim> &values, const unsigned int l, std::vector<double> &K) const;
    /// The same times the moment correction: the weights K_lq (a_l + b_l . y_q / h) that both
    /// spreading and interpolation use.
    bool curved_cell_weights(const dealii::FEValues<dim> &values, const unsigned int l, std::vector<double> &W) const;
    /// The same weights on a box cell for its @p k-th reached point, from the cached factors.
    void box_cell_weights(const CellCandidates &c, const unsigned int k, std::vector<double> &W) const;
    /// Calls visit(l, W) for every point l whose kernel reaches cell @p c, with its weights W
    /// (@p values reinit on the cell; box cells do not need it).
    template <typename Visit>
    void for_each_weighted_point(const CellCandidates &c, const dealii::FEValues<dim> &values, std::vector<double> &W,
                                 const Visit &visit) const;
    /// The moment correction a_l + b_l . y / h of point @p l at offset @p y.
    double correction(const unsigned int l, const dealii::Tensor<1, dim> &y) const
    {
      return correction_a_[l] + correction_b_[l] * (y / spacing_);
    }
    /// The quadrature of the kernels' fluid integrals: Gauss with degree + 2 points per direction.
    dealii::QGauss<dim> kernel_quadrature() const;

    const CouplingParameters                &parameters_;
    const structure::Part<dim>              &part_;
    const dealii::DoFHandler<dim>           &fluid_dofs_;
    const dealii::Mapping<dim>              &fluid_mapping_;
    const dealii::AffineConstraints<double> &hanging_node_constraints_;
    MPI_Comm                                 comm_;
    LagrangianPoints<dim>                    points_;
    double                                   spacing_ = 0;

    unsigned int                    first_local_ = 0; ///< the global number of this rank's first point
    unsigned int                    n_global_    = 0; ///< the points of all ranks
    std::vector<dealii::Point<dim>> searched_positions_; ///< this rank's points at the last search
    std::vector<CellCandidates>     candidates_;
    /// The points this rank's candidate cells touch (global indices, sorted): the candidates'
    /// point numbers, the corrections and the partial sums are numbered among these.
    std::vector<unsigned int>       touched_;
    std::vector<dealii::Point<dim>> touched_positions_;
    PointExchange                   exchange_;
    bool                            search_valid_ = false;
    unsigned int                    n_searches_   = 0;
    unsigned int                    most_received_ = 0, most_touched_ = 0;
    /// Kernels: a_l and b_l of the linear moment correction; variational: 1 / (cells holding l).
    std::vector<double>                 correction_a_;
    std::vector<dealii::Tensor<1, dim>> correction_b_;
  };
} // namespace valsalva::coupling
