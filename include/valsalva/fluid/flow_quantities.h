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

  /// The diagnostics of @p solver's current solution (one pass over the cells, on the solver's
  /// cached cell geometry).
  template <int dim>
  FlowDiagnostics compute_flow_diagnostics(const NavierStokes<dim> &solver);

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

  /// Force exerted by the fluid on boundary @p id (dyn, or dyn/cm in 2D) from the surface
  /// traction: int (p n - mu (grad u + grad u^T) n) over the boundary faces, n the fluid's outward
  /// normal. An independent check of NavierStokes::boundary_force (the volume form, which
  /// converges faster); the two agree as the mesh is refined.
  template <int dim>
  dealii::Tensor<1, dim> traction_force(const dealii::Mapping<dim>      &mapping,
                                        const dealii::DoFHandler<dim>   &dof_handler,
                                        const BlockVector               &solution,
                                        const dealii::types::boundary_id id,
                                        const double                     viscosity);

  /// The pressure at a fixed point, measured at every step: the cell around the point (on
  /// whichever rank owns it) and the pressure shape functions' values there are found once per
  /// mesh (NavierStokes::mesh_generation()), so that a step only sums DoF values.
  template <int dim>
  class PointPressureProbe
  {
  public:
    explicit PointPressureProbe(const dealii::Point<dim> &point);
    /// The pressure of @p solver's solution at the point, on every rank; NaN if the point is
    /// outside the mesh. Collective.
    double value(const NavierStokes<dim> &solver);

  private:
    void locate(const NavierStokes<dim> &solver);

    dealii::Point<dim> point_;
    unsigned int       generation_ = dealii::numbers::invalid_unsigned_int;
    /// Global pressure DoFs of the point's cell and their shape functions' values at the point
    /// (empty on the ranks that do not own the cell).
    std::vector<dealii::types::global_dof_index> dofs_;
    std::vector<double>                          weights_;
  };

  /// L2 errors of velocity and pressure against an exact (u, p) with dim+1 components; the
  /// pressure error is taken after removing the mean difference (pressure is defined up to a
  /// constant in enclosed flows).
  template <int dim>
  std::pair<double, double> compute_l2_errors(const dealii::Mapping<dim>    &mapping,
                                              const dealii::DoFHandler<dim> &dof_handler,
                                              const BlockVector             &solution,
                                              const dealii::Function<dim>   &exact);
} // namespace valsalva::fluid
