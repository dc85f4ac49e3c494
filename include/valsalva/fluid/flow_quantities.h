#pragma once
/**
 * Quantities of a flow field (u, p) on a Taylor-Hood DoFHandler: global diagnostics and
 * boundary integrals. Free functions: each takes all it needs and returns the value on every
 * MPI rank.
 */
#include <valsalva/fluid/navier_stokes.h>

#include <deal.II/base/point.h>

namespace valsalva::fluid
{
  struct FlowDiagnostics
  {
    double kinetic_energy = 0; ///< 1/2 rho int |u|^2 (erg, or erg/cm in 2D)
    double max_velocity   = 0; ///< max |u| over the quadrature points (cm/s)
    /// max over cells of max |u| / (shortest edge of the cell), 1/s: times dt, the cell CFL number
    double max_speed_per_length = 0;
    double divergence_l2  = 0; ///< || div u ||_L2
    double volume         = 0; ///< measure of the domain
  };

  template <int dim>
  FlowDiagnostics compute_flow_diagnostics(const dealii::Mapping<dim>    &mapping,
                                           const dealii::DoFHandler<dim> &dof_handler,
                                           const BlockVector             &solution,
                                           const double                   density);

  struct BoundaryIntegrals
  {
    double area          = 0; ///< measure of the boundary part (cm^2, or cm in 2D)
    double flux          = 0; ///< int u.n (outward), ml/s (or cm^2/s in 2D)
    double mean_pressure = 0; ///< int p / area, dyn/cm^2
  };

  template <int dim>
  BoundaryIntegrals integrate_over_boundary(const dealii::Mapping<dim>      &mapping,
                                            const dealii::DoFHandler<dim>   &dof_handler,
                                            const BlockVector               &solution,
                                            const dealii::types::boundary_id id);

  /// The pressure at @p point (found on whichever rank owns it); NaN if outside the mesh.
  template <int dim>
  double point_pressure(const dealii::Mapping<dim>    &mapping,
                        const dealii::DoFHandler<dim> &dof_handler,
                        const BlockVector             &solution,
                        const dealii::Point<dim>      &point);

  /// L2 errors of velocity and pressure against an exact (u, p) with dim+1 components; the
  /// pressure error is taken after removing the mean difference (pressure is defined up to a
  /// constant in enclosed flows).
  template <int dim>
  std::pair<double, double> compute_l2_errors(const dealii::Mapping<dim>    &mapping,
                                              const dealii::DoFHandler<dim> &dof_handler,
                                              const BlockVector             &solution,
                                              const dealii::Function<dim>   &exact);
} // namespace valsalva::fluid
