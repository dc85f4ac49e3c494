#pragma once
/**
 * The Lagrangian quadrature points of a part at which the immersed coupling spreads forces and
 * interpolates velocities, chosen per element as IBAMR does: n = max(n_min, ceil(density *
 * h_max / dx)) Gauss points per direction, where h_max is the element's longest edge in the
 * current configuration (for quadratic elements the sum of the edge's two halves) and dx the
 * Eulerian spacing. However much an element stretches, its points stay about dx / density
 * apart, so the structure does not leak. Points and weights are those of the reference
 * configuration (the force density is per reference volume); positions are current.
 *
 * Nodal points (@p nodal): the part's FE nodes, one point per node with weight 1. Point values
 * are then nodal values: evaluate() reads a field's nodal vectors and assemble() writes them, so
 * that spreading a nodal force vector spreads the nodal forces themselves and interpolation gives
 * each node the fluid velocity at its position (no mass matrix in either direction).
 */
#include <valsalva/structure/part.h>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/trilinos_vector.h>

#include <array>
#include <map>
#include <memory>
#include <vector>

namespace valsalva::coupling
{
  template <int dim>
  class LagrangianPoints
  {
  public:
    /// @p min_points 0: 2 for linear, 3 for quadratic elements. @p nodal: the nodes are the
    /// points (@p point_density and @p min_points are then unused).
    LagrangianPoints(const structure::Part<dim> &part, const double point_density, const unsigned int min_points,
                     const bool nodal = false);

    /// Chooses every locally owned element's rule for the displacement @p d (with ghosts) and
    /// the Eulerian spacing @p dx, then computes the points' current positions. Returns true if
    /// the rule of some element (so the number or order of points) changed, on any rank.
    bool update(const dealii::TrilinosWrappers::MPI::Vector &d, const double dx);

    /// This rank's points, in the order of its locally owned elements.
    const std::vector<dealii::Point<dim>> &positions() const { return positions_; }
    /// Their weights: reference JxW.
    const std::vector<double> &weights() const { return weights_; }
    unsigned int               n_points() const { return positions_.size(); }
    /// Points per direction of the finest and coarsest element rule on this rank (1, 1 for nodes).
    std::pair<unsigned int, unsigned int> rule_range() const;
    bool nodal() const { return nodal_; }
    /// Nodal points: the largest distance between neighbouring nodes of an element at the first
    /// update, over all ranks, in Eulerian spacings (above about 0.5 the fluid leaks through).
    double largest_node_gap() const { return largest_node_gap_; }

    /// An FE field of the part (vector valued, with ghosts) at this rank's points.
    std::vector<dealii::Tensor<1, dim>> evaluate(const dealii::TrilinosWrappers::MPI::Vector &field) const;
    /// b_i = sum_l phi_i(X_l) . V_l w_l over all ranks' points (@p b without ghosts, overwritten).
    void assemble(const std::vector<dealii::Tensor<1, dim>> &values, dealii::TrilinosWrappers::MPI::Vector &b) const;

  private:
    /// The element rule with @p n points per direction (cached).
    dealii::FEValues<dim> &fe_values(const unsigned int n) const;
    /// The longest current edge of each locally owned element.
    std::vector<double> longest_edges(const dealii::TrilinosWrappers::MPI::Vector &d) const;
    /// Nodal points: the locally owned nodes' DoFs (one per component) and reference positions.
    void find_owned_nodes();

    const structure::Part<dim>                                     &part_;
    const double                                                    point_density_;
    unsigned int                                                    min_points_;
    const bool                                                      nodal_;
    std::vector<std::array<dealii::types::global_dof_index, dim>>  node_dofs_;
    std::vector<dealii::Point<dim>>                                 reference_nodes_;
    double                                                          largest_node_gap_ = 0;
    std::vector<unsigned int>                                       rule_; ///< per locally owned element
    std::vector<dealii::Point<dim>>                                 positions_;
    std::vector<double>                                             weights_;
    mutable std::map<unsigned int, std::unique_ptr<dealii::FEValues<dim>>> fe_values_;
    /// Vertex pairs of the element's edges, and an FEValues at the vertices then the edge midpoints.
    std::vector<std::array<unsigned int, 2>> edges_;
    std::unique_ptr<dealii::FEValues<dim>>   edge_values_;
  };
} // namespace valsalva::coupling
