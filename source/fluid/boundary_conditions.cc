#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/fluid/boundary_conditions.h>

#include <deal.II/base/numbers.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <cctype>

namespace valsalva::fluid
{
  using namespace dealii;

  template <int dim>
  std::string expression_variables()
  {
    return dim == 2 ? "x,y,t" : "x,y,z,t";
  }

  template <int dim>
  std::shared_ptr<FunctionParser<dim>>
  make_expression(const std::string &entry, const std::string &expression, const unsigned int n_components)
  {
    const auto pieces = Utilities::split_string_list(expression, ';');
    AssertThrow(pieces.size() == n_components,
                ExcInvalidEntry(entry,
                                expression,
                                "expected " + std::to_string(n_components) +
                                  " expression(s) separated by ';', in the variables " +
                                  expression_variables<dim>()));
    auto function = std::make_shared<FunctionParser<dim>>(n_components);
    try
      {
        function->initialize(expression_variables<dim>(),
                             pieces,
                             {{"pi", numbers::PI}},
                             /*time_dependent=*/true);
        // muParser reports undefined variables only on evaluation: evaluate once.
        Vector<double> values(n_components);
        function->vector_value(Point<dim>(), values);
      }
    catch (...)
      {
        AssertThrow(false,
                    ExcInvalidEntry(entry,
                                    expression,
                                    "it is not a valid expression in the variables " +
                                      expression_variables<dim>() + " (constants: pi)"));
      }
    return function;
  }

  namespace
  {
    std::string subsection_name(const types::boundary_id id)
    {
      return "Boundary " + std::to_string(id);
    }

    /// Whether @p expression uses the identifier @p name (not as part of a longer one).
    bool uses_variable(const std::string &expression, const std::string &name)
    {
      auto is_identifier = [](const char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
      std::string token;
      for (const char c : expression + " ")
        if (is_identifier(c))
          token += c;
        else
          {
            if (token == name)
              return true;
            token.clear();
          }
      return false;
    }
  } // namespace

  template <int dim>
  void BoundaryConditions<dim>::declare_parameters(ParameterHandler                    &prm,
                                                   const std::vector<types::boundary_id> &ids)
  {
    prm.enter_subsection("Boundary conditions");
    prm.declare_entry("Boundary ids",
                      "",
                      Patterns::Anything(),
                      "Comma-separated boundary ids that have a condition; each needs a "
                      "subsection 'Boundary <id>'. Together they must cover the mesh's boundary.");
    for (const auto id : ids)
      {
        prm.enter_subsection(subsection_name(id));
        prm.declare_entry("Type",
                          "no-slip",
                          Patterns::Selection("no-slip|velocity|traction|do-nothing|circulation"),
                          "no-slip: u = 0; velocity: u given by 'Velocity'; traction: normal "
                          "traction -P n with P given by 'Pressure'; do-nothing: zero traction; "
                          "circulation: normal traction from the model in Circulation/Boundary <id>.");
        prm.declare_entry("Tangential velocity",
                          "free",
                          Patterns::Selection("free|zero"),
                          "For traction, do-nothing and circulation boundaries: zero also imposes "
                          "u x n = 0 (the flow crosses the boundary normally).");
        prm.declare_entry("Velocity",
                          dim == 2 ? "0; 0" : "0; 0; 0",
                          Patterns::Anything(),
                          "Velocity in cm/s for Type = velocity: one expression per component, "
                          "separated by ';', in " + expression_variables<dim>() + ".");
        prm.declare_entry("Pressure",
                          "0",
                          Patterns::Anything(),
                          "P in dyn/cm^2 for Type = traction (traction -P n), an expression in " +
                            expression_variables<dim>() + ".");
        prm.declare_entry("Backflow stabilization",
                          "0",
                          Patterns::Double(0, 1),
                          "beta in [0, 1] for traction and do-nothing boundaries: adds "
                          "-beta rho min(u.n, 0) u to the traction where flow enters.");
        prm.leave_subsection();
      }
    prm.leave_subsection();
  }

  template <int dim>
  std::vector<types::boundary_id> BoundaryConditions<dim>::read_ids(ParameterHandler &prm)
  {
    prm.enter_subsection("Boundary conditions");
    const auto ids = parse_boundary_ids("Fluid/Boundary conditions/Boundary ids", prm.get("Boundary ids"));
    prm.leave_subsection();
    return ids;
  }

  template <int dim>
  void BoundaryConditions<dim>::parse_parameters(ParameterHandler &prm)
  {
    const auto ids = read_ids(prm);
    conditions_.clear();
    prm.enter_subsection("Boundary conditions");
    for (const auto id : ids)
      {
        const std::string path = "Fluid/Boundary conditions/" + subsection_name(id) + "/";
        prm.enter_subsection(subsection_name(id));
        BoundaryCondition<dim> bc;
        const std::string      type = prm.get("Type");
        if (type == "no-slip")
          bc.type = BoundaryType::no_slip;
        else if (type == "velocity")
          bc.type = BoundaryType::velocity;
        else if (type == "traction")
          bc.type = BoundaryType::traction;
        else if (type == "circulation")
          bc.type = BoundaryType::circulation;
        else
          bc.type = BoundaryType::do_nothing;
        bc.zero_tangential_velocity = !bc.is_dirichlet() && prm.get("Tangential velocity") == "zero";
        bc.externally_controlled    = bc.type == BoundaryType::circulation;

        const std::string zero_velocity = dim == 2 ? "0; 0; 0" : "0; 0; 0; 0";
        bc.velocity_depends_on_time = bc.type == BoundaryType::velocity && uses_variable(prm.get("Velocity"), "t");
        bc.velocity = make_expression<dim>(path + "Velocity",
                                           bc.type == BoundaryType::velocity ?
                                             prm.get("Velocity") + "; 0" :
                                             zero_velocity,
                                           dim + 1);
        bc.pressure = make_expression<dim>(path + "Pressure",
                                           bc.type == BoundaryType::traction ? prm.get("Pressure") : "0",
                                           1);
        bc.backflow_stabilization = prm.get_double("Backflow stabilization");
        conditions_[id]           = bc;
        prm.leave_subsection();
      }
    prm.leave_subsection();
  }

  template <int dim>
  void BoundaryConditions<dim>::check_against_mesh(const std::set<types::boundary_id> &mesh_ids) const
  {
    std::set<types::boundary_id> given;
    for (const auto &[id, bc] : conditions_)
      given.insert(id);
    for (const auto id : given)
      AssertThrow(mesh_ids.count(id) == 1,
                  ExcInvalidEntry("Fluid/Boundary conditions/Boundary ids",
                                  format_boundary_ids(given),
                                  "the mesh has no boundary id " + std::to_string(id) +
                                    "; its boundary ids are: " + format_boundary_ids(mesh_ids)));
    for (const auto id : mesh_ids)
      AssertThrow(given.count(id) == 1,
                  ExcInvalidEntry("Fluid/Boundary conditions/Boundary ids",
                                  format_boundary_ids(given),
                                  "the mesh's boundary id " + std::to_string(id) +
                                    " has no condition; give one for each of: " + format_boundary_ids(mesh_ids)));
  }

  template <int dim>
  void BoundaryConditions<dim>::set_time(const double time)
  {
    for (auto &[id, bc] : conditions_)
      {
        bc.velocity->set_time(time);
        bc.pressure->set_time(time);
      }
  }

  template <int dim>
  BoundaryCondition<dim> &BoundaryConditions<dim>::operator[](const types::boundary_id id)
  {
    AssertThrow(conditions_.count(id) == 1,
                ExcSceneError("No boundary condition is given for boundary id " + std::to_string(id)));
    return conditions_.at(id);
  }

  template <int dim>
  const BoundaryCondition<dim> &BoundaryConditions<dim>::operator[](const types::boundary_id id) const
  {
    AssertThrow(conditions_.count(id) == 1,
                ExcSceneError("No boundary condition is given for boundary id " + std::to_string(id)));
    return conditions_.at(id);
  }

  template <int dim>
  double BoundaryConditions<dim>::traction_pressure(const types::boundary_id id, const Point<dim> &p) const
  {
    const auto &bc = (*this)[id];
    if (bc.externally_controlled)
      return bc.external_pressure;
    return bc.type == BoundaryType::traction ? bc.pressure->value(p) : 0.0;
  }

  template <int dim>
  std::set<types::boundary_id>
  BoundaryConditions<dim>::ids_where(const std::function<bool(const BoundaryCondition<dim> &)> &predicate) const
  {
    std::set<types::boundary_id> ids;
    for (const auto &[id, bc] : conditions_)
      if (predicate(bc))
        ids.insert(id);
    return ids;
  }

  template <int dim>
  std::set<types::boundary_id> BoundaryConditions<dim>::dirichlet_ids() const
  {
    return ids_where([](const auto &bc) { return bc.is_dirichlet(); });
  }

  template <int dim>
  bool BoundaryConditions<dim>::dirichlet_data_depend_on_time() const
  {
    return std::any_of(conditions_.begin(), conditions_.end(),
                       [](const auto &id_and_bc) { return id_and_bc.second.velocity_depends_on_time; });
  }

  template <int dim>
  std::set<types::boundary_id> BoundaryConditions<dim>::traction_ids() const
  {
    return ids_where([](const auto &bc) { return !bc.is_dirichlet(); });
  }

  template <int dim>
  std::set<types::boundary_id> BoundaryConditions<dim>::ids_of_type(const BoundaryType type) const
  {
    return ids_where([type](const auto &bc) { return bc.type == type; });
  }

  template <int dim>
  std::set<types::boundary_id> BoundaryConditions<dim>::tangentially_constrained_ids() const
  {
    return ids_where([](const auto &bc) { return bc.zero_tangential_velocity; });
  }

  template class BoundaryConditions<2>;
  template class BoundaryConditions<3>;
  template std::string expression_variables<2>();
  template std::string expression_variables<3>();
  template std::shared_ptr<FunctionParser<2>> make_expression<2>(const std::string &, const std::string &, const unsigned int);
  template std::shared_ptr<FunctionParser<3>> make_expression<3>(const std::string &, const std::string &, const unsigned int);
} // namespace valsalva::fluid
