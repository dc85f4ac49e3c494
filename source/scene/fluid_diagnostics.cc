#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/fluid/flow_quantities.h>
#include <valsalva/scene/fluid_diagnostics.h>

#include <algorithm>
#include <map>
#include <numeric>

namespace valsalva
{
  using namespace dealii;

  template <int dim>
  void DiagnosticsParameters<dim>::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Diagnostics");
    prm.declare_entry("Force boundary ids", "", Patterns::Anything(),
                      "Boundary ids whose force (dyn; dyn/cm in 2d) goes to timeseries.csv.");
    prm.declare_entry("Force evaluation", "volume", Patterns::Selection("volume|surface traction"),
                      "How boundary forces (and c_D, c_L) are computed: 'volume', the momentum "
                      "residual tested with a lifted unit vector (converges at the rate of the "
                      "energy norm squared); 'surface traction', the integral of the Cauchy "
                      "traction over the boundary faces (converges more slowly; a cross-check).");
    prm.declare_entry("Flux boundary ids", "", Patterns::Anything(),
                      "Boundary ids whose outward flux int u.n (ml/s; cm^2/s in 2d) goes to timeseries.csv.");
    prm.declare_entry("Mean pressure boundary ids", "", Patterns::Anything(),
                      "Boundary ids whose mean pressure (dyn/cm^2) goes to timeseries.csv.");
    prm.declare_entry("Pressure points", "", Patterns::Anything(),
                      "Points whose pressure goes to timeseries.csv: coordinates by ',', points by ';' (cm).");
    prm.declare_entry("Exact solution", "", Patterns::Anything(),
                      "For verification: the exact velocity and pressure, dim+1 expressions separated "
                      "by ';' in x, y, z, t. summary.json then reports the L2 errors at the end "
                      "(the pressure error up to a constant).");
    prm.enter_subsection("Cylinder benchmark");
    prm.declare_entry("Enabled", "false", Patterns::Bool(),
                      "Report the Schäfer-Turek quantities c_D, c_L, Δp (and for unsteady runs the "
                      "Strouhal number and the maxima of c_D and c_L).");
    prm.declare_entry("Cylinder boundary id", "2", Patterns::Integer(0, 254), "Boundary id of the cylinder.");
    prm.declare_entry("Mean velocity", "0.2", Patterns::Double(0), "U_mean in c = 2 F / (rho U_mean^2 D).");
    prm.declare_entry("Diameter", "0.1", Patterns::Double(0), "D, the cylinder diameter.");
    prm.declare_entry("Height", "0.41", Patterns::Double(0), "H, the channel height (3d: c = 2 F / (rho U^2 D H)).");
    prm.declare_entry("Front point", "0.15, 0.2", Patterns::Anything(), "Δp = p(front) - p(back).");
    prm.declare_entry("Back point", "0.25, 0.2", Patterns::Anything(), "Δp = p(front) - p(back).");
    prm.leave_subsection();
    prm.leave_subsection();
  }

  template <int dim>
  void DiagnosticsParameters<dim>::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Diagnostics");
    force_ids         = parse_boundary_ids("Diagnostics/Force boundary ids", prm.get("Force boundary ids"));
    surface_traction_force = prm.get("Force evaluation") == "surface traction";
    flux_ids          = parse_boundary_ids("Diagnostics/Flux boundary ids", prm.get("Flux boundary ids"));
    mean_pressure_ids = parse_boundary_ids("Diagnostics/Mean pressure boundary ids", prm.get("Mean pressure boundary ids"));
    pressure_points   = parse_points<dim>("Diagnostics/Pressure points", prm.get("Pressure points"));
    exact_solution    = prm.get("Exact solution");
    if (!exact_solution.empty())
      fluid::make_expression<dim>("Diagnostics/Exact solution", exact_solution, dim + 1);
    prm.enter_subsection("Cylinder benchmark");
    cylinder_benchmark = prm.get_bool("Enabled");
    cylinder_id        = prm.get_integer("Cylinder boundary id");
    mean_velocity      = prm.get_double("Mean velocity");
    diameter           = prm.get_double("Diameter");
    height             = prm.get_double("Height");
    const std::string path = "Diagnostics/Cylinder benchmark/";
    auto point = [&](const std::string &entry) {
      std::string text = prm.get(entry);
      if (dim == 3 && split_and_trim(text, ',').size() == 2)
        text += ", 0.205"; // the benchmark's mid-plane
      const auto points = parse_points<dim>(path + entry, text);
      AssertThrow(points.size() == 1, ExcInvalidEntry(path + entry, text, "give exactly one point"));
      return points[0];
    };
    front = point("Front point");
    back  = point("Back point");
    prm.leave_subsection();
    prm.leave_subsection();
    check_positive(path + "Mean velocity", mean_velocity);
    check_positive(path + "Diameter", diameter);
  }

  template <int dim>
  FluidMeasurements<dim>::FluidMeasurements(const DiagnosticsParameters<dim> &parameters, const double density)
    : parameters_(parameters)
    , density_(density)
    , pressure_probes_(parameters.pressure_points.begin(), parameters.pressure_points.end())
    , front_probe_(parameters.front)
    , back_probe_(parameters.back)
  {}

  template <int dim>
  std::vector<std::string> FluidMeasurements<dim>::column_names() const
  {
    std::vector<std::string> names;
    const char              *axis[] = {"x", "y", "z"};
    for (const auto id : parameters_.force_ids)
      for (unsigned int d = 0; d < dim; ++d)
        names.push_back("force_" + std::string(axis[d]) + "_" + std::to_string(id));
    for (const auto id : parameters_.flux_ids)
      names.push_back("flux_" + std::to_string(id));
    for (const auto id : parameters_.mean_pressure_ids)
      names.push_back("mean_pressure_" + std::to_string(id));
    for (unsigned int i = 0; i < parameters_.pressure_points.size(); ++i)
      names.push_back("pressure_point_" + std::to_string(i));
    if (parameters_.cylinder_benchmark)
      for (const auto *n : {"drag_coefficient", "lift_coefficient", "pressure_difference"})
        names.emplace_back(n);
    return names;
  }

  template <int dim>
  std::vector<double> FluidMeasurements<dim>::measure(const fluid::NavierStokes<dim> &solver) const
  {
    std::vector<double>                                 values;
    std::map<types::boundary_id, Tensor<1, dim>> forces; // each boundary's force once per step
    auto force_on = [&](const types::boundary_id id) -> const Tensor<1, dim> & {
      if (forces.count(id) == 0)
        forces[id] = parameters_.surface_traction_force ?
                       fluid::traction_force(solver.mapping(), solver.dof_handler(), solver.solution(), id,
                                             solver.parameters().viscosity) :
                       solver.boundary_force(id);
      return forces[id];
    };
    for (const auto id : parameters_.force_ids)
      for (unsigned int d = 0; d < dim; ++d)
        values.push_back(force_on(id)[d]);
    for (const auto id : parameters_.flux_ids)
      values.push_back(fluid::integrate_over_boundary(solver.mapping(), solver.dof_handler(), solver.solution(), id).flux);
    for (const auto id : parameters_.mean_pressure_ids)
      values.push_back(
        fluid::integrate_over_boundary(solver.mapping(), solver.dof_handler(), solver.solution(), id).mean_pressure);
    for (auto &probe : pressure_probes_)
      values.push_back(probe.value(solver));
    if (parameters_.cylinder_benchmark)
      {
        const auto c = cylinder_coefficients(solver, force_on(parameters_.cylinder_id));
        values.insert(values.end(), {c.drag, c.lift, c.pressure_difference});
      }
    return values;
  }

  template <int dim>
  typename FluidMeasurements<dim>::Coefficients
  FluidMeasurements<dim>::cylinder_coefficients(const fluid::NavierStokes<dim> &solver,
                                                const Tensor<1, dim>           &force) const
  {
    const double scale = 2.0 / (density_ * parameters_.mean_velocity * parameters_.mean_velocity *
                                parameters_.diameter * (dim == 3 ? parameters_.height : 1.0));
    Coefficients c;
    c.drag = scale * force[0];
    c.lift = scale * force[1];
    c.pressure_difference = front_probe_.value(solver) - back_probe_.value(solver);
    return c;
  }

  PeriodicCoefficients analyse_periodic_coefficients(const std::vector<double> &time,
                                                     const std::vector<double> &drag,
                                                     const std::vector<double> &lift,
                                                     const double               diameter,
                                                     const double               mean_velocity)
  {
    PeriodicCoefficients result;
    if (time.size() < 4)
      return result;
    const std::size_t first = time.size() / 2;
    const double      mean  = std::accumulate(lift.begin() + first, lift.end(), 0.0) / (lift.size() - first);
    // Upward crossings of the mean lift, located by linear interpolation.
    std::vector<double> crossings;
    for (std::size_t i = first + 1; i < time.size(); ++i)
      if (lift[i - 1] < mean && lift[i] >= mean)
        {
          const double s = (mean - lift[i - 1]) / (lift[i] - lift[i - 1]);
          crossings.push_back(time[i - 1] + s * (time[i] - time[i - 1]));
        }
    result.max_drag = *std::max_element(drag.begin() + first, drag.end());
    result.max_lift = *std::max_element(lift.begin() + first, lift.end());
    if (crossings.size() >= 2)
      {
        result.periods       = crossings.size() - 1;
        const double period  = (crossings.back() - crossings.front()) / result.periods;
        result.strouhal      = diameter / (period * mean_velocity);
      }
    return result;
  }

  template struct DiagnosticsParameters<2>;
  template struct DiagnosticsParameters<3>;
  template class FluidMeasurements<2>;
  template class FluidMeasurements<3>;
} // namespace valsalva
