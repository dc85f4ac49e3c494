#pragma once
/**
 * What a fluid scene measures each step besides the standard diagnostics: forces, fluxes and
 * mean pressures on boundary ids, point pressures, and the Schäfer-Turek cylinder benchmark
 * quantities (c_D, c_L, Δp; and for periodic flow the Strouhal number and the maxima).
 */
#include <valsalva/fluid/flow_quantities.h>
#include <valsalva/fluid/navier_stokes.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <string>
#include <vector>

namespace valsalva
{
  template <int dim>
  struct DiagnosticsParameters
  {
    std::vector<dealii::types::boundary_id> force_ids, flux_ids, mean_pressure_ids;
    std::vector<dealii::Point<dim>>         pressure_points;
    std::string                             exact_solution; ///< "u; v; [w;] p" or empty
    /// forces from the surface traction instead of the volume form (Force evaluation)
    bool surface_traction_force = false;

    bool                       cylinder_benchmark = false;
    dealii::types::boundary_id cylinder_id        = 2;
    double                     mean_velocity      = 0.2;
    double                     diameter           = 0.1;
    double                     height             = 0.41; ///< 3d only: c = 2 F / (rho U^2 D H)
    dealii::Point<dim>         front, back;

    static void declare_parameters(dealii::ParameterHandler &prm);
    void        parse_parameters(dealii::ParameterHandler &prm);
  };

  /// The measured values of one step, with their column names.
  template <int dim>
  class FluidMeasurements
  {
  public:
    FluidMeasurements(const DiagnosticsParameters<dim> &parameters, const double density);
    std::vector<std::string> column_names() const;
    std::vector<double>      measure(const fluid::NavierStokes<dim> &solver) const;

    /// Benchmark coefficients at the current step (only with the cylinder benchmark).
    struct Coefficients
    {
      double drag = 0, lift = 0, pressure_difference = 0;
    };
    Coefficients cylinder_coefficients(const fluid::NavierStokes<dim> &solver,
                                       const dealii::Tensor<1, dim>   &cylinder_force) const;

  private:
    const DiagnosticsParameters<dim> &parameters_;
    const double                      density_;
    // Measuring does not change what is measured; the probes only remember where their points are.
    mutable std::vector<fluid::PointPressureProbe<dim>> pressure_probes_;
    mutable fluid::PointPressureProbe<dim>              front_probe_, back_probe_;
  };

  /// Strouhal number and maxima of periodic cylinder flow from the time series of c_D and c_L
  /// over the second half of the run (where the shedding has settled).
  struct PeriodicCoefficients
  {
    double strouhal = 0, max_drag = 0, max_lift = 0;
    unsigned int periods = 0;
  };
  PeriodicCoefficients analyse_periodic_coefficients(const std::vector<double> &time,
                                                     const std::vector<double> &drag,
                                                     const std::vector<double> &lift,
                                                     const double               diameter,
                                                     const double               mean_velocity);
} // namespace valsalva
