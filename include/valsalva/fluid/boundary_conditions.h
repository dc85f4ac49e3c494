#pragma once
/**
 * Boundary conditions of the fluid, one per boundary id, read from the scene:
 *
 *   subsection Boundary conditions
 *     set Boundary ids = 0, 1, 2
 *     subsection Boundary 0
 *       set Type     = velocity        # no-slip | velocity | traction | do-nothing | circulation
 *       set Velocity = 4*y*(1-y); 0     # cm/s, function of x, y, z, t
 *     end
 *     ...
 *   end
 *
 * "traction" imposes the normal traction -P n with P an expression in dyn/cm^2 (zero tangential
 * traction); "do-nothing" is traction with P = 0; "circulation" is traction with P set by the
 * circulation effect's model on that id. On the three, "Tangential velocity = zero" also
 * constrains u x n = 0 (fully developed in- and outflow, as the paper's software imposes). Every boundary id of the mesh needs a
 * condition and every condition needs a boundary id of the mesh (check_against_mesh).
 */
#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/types.h>

#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace valsalva::fluid
{
  enum class BoundaryType
  {
    no_slip,
    velocity,
    traction,
    do_nothing,
    circulation
  };

  template <int dim>
  struct BoundaryCondition
  {
    BoundaryType type = BoundaryType::no_slip;
    /// Velocity for type velocity: dim+1 components (the last, for the pressure, is zero).
    std::shared_ptr<dealii::FunctionParser<dim>> velocity;
    /// Whether the velocity expression uses the variable t.
    bool velocity_depends_on_time = false;
    /// Normal traction -P n for type traction: P in dyn/cm^2.
    std::shared_ptr<dealii::FunctionParser<dim>> pressure;
    /// Backflow stabilisation factor beta in [0, 1] on traction and do-nothing boundaries.
    double backflow_stabilization = 0.0;
    /// u x n = 0 on this (non-Dirichlet) boundary.
    bool zero_tangential_velocity = false;
    /// A pressure set by another effect (a Windkessel, say) that replaces the expression:
    /// P = external_pressure + external_resistance * (flux of u.n), the second term implicit.
    bool   externally_controlled = false;
    double external_pressure     = 0.0; ///< dyn/cm^2
    double external_resistance   = 0.0; ///< dyn s/cm^5

    bool is_dirichlet() const
    {
      return type == BoundaryType::no_slip || type == BoundaryType::velocity;
    }
  };

  template <int dim>
  class BoundaryConditions
  {
  public:
    /// Declares "Boundary ids" and one subsection per id in @p ids.
    static void declare_parameters(dealii::ParameterHandler                      &prm,
                                   const std::vector<dealii::types::boundary_id> &ids);
    /// The ids listed in "Boundary ids" (a first pass over a scene needs only this).
    static std::vector<dealii::types::boundary_id> read_ids(dealii::ParameterHandler &prm);

    void parse_parameters(dealii::ParameterHandler &prm);

    /// Throws unless the conditions cover exactly the boundary ids of the mesh.
    void check_against_mesh(const std::set<dealii::types::boundary_id> &mesh_ids) const;

    /// Time for all expressions.
    void set_time(const double time);

    const std::map<dealii::types::boundary_id, BoundaryCondition<dim>> &conditions() const
    {
      return conditions_;
    }
    BoundaryCondition<dim>       &operator[](const dealii::types::boundary_id id);
    const BoundaryCondition<dim> &operator[](const dealii::types::boundary_id id) const;

    /// The pressure P of the traction -P n on boundary @p id at the current time and point.
    double traction_pressure(const dealii::types::boundary_id id, const dealii::Point<dim> &p) const;

    std::set<dealii::types::boundary_id> dirichlet_ids() const;
    /// Whether a prescribed velocity changes with time (else the constraints of one mesh hold
    /// at every step).
    bool dirichlet_data_depend_on_time() const;
    std::set<dealii::types::boundary_id> traction_ids() const;
    std::set<dealii::types::boundary_id> ids_of_type(const BoundaryType type) const;
    /// Non-Dirichlet ids with zero tangential velocity.
    std::set<dealii::types::boundary_id> tangentially_constrained_ids() const;

  private:
    std::set<dealii::types::boundary_id>
    ids_where(const std::function<bool(const BoundaryCondition<dim> &)> &predicate) const;

    std::map<dealii::types::boundary_id, BoundaryCondition<dim>> conditions_;
  };

  /// "x,y,t" or "x,y,z,t": the variables of every expression in a scene.
  template <int dim>
  std::string expression_variables();

  /// Builds a time-dependent FunctionParser; on a syntax error throws ExcInvalidEntry for @p entry.
  template <int dim>
  std::shared_ptr<dealii::FunctionParser<dim>> make_expression(const std::string &entry,
                                                               const std::string &expression,
                                                               const unsigned int n_components);
} // namespace valsalva::fluid
