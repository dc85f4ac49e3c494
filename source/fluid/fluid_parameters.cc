#include <valsalva/base/exceptions.h>
#include <valsalva/base/parameters.h>
#include <valsalva/fluid/navier_stokes.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

// The Fluid section of a scene: its entries, their documentation and their checks.
namespace valsalva::fluid
{
  using namespace dealii;

  void FluidParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Fluid");
    prm.declare_entry("Model",
                      "navier-stokes",
                      Patterns::Selection("navier-stokes|stokes"),
                      "navier-stokes, or stokes (no convection).");
    prm.declare_entry("Density", "1", Patterns::Double(0), "Mass density rho in g/cm^3 (blood: 1).");
    prm.declare_entry("Viscosity", "0.04", Patterns::Double(0), "Dynamic viscosity mu in poise (blood: 0.04 = 4 cP).");
    prm.declare_entry("Velocity degree",
                      "2",
                      Patterns::Integer(2, 5),
                      "Degree k+1 of the Taylor-Hood velocity Q(k+1); the pressure is Q(k).");
    prm.declare_entry("Grad-div stabilization",
                      "0",
                      Patterns::Double(0),
                      "gamma (poise) of the term gamma (div u, div v); 0 switches it off.");
    prm.declare_entry("Initial velocity",
                      "0; 0; 0",
                      Patterns::Anything(),
                      "Initial velocity in cm/s, one expression per component (the first dim are "
                      "used), in x, y, z, t.");
    prm.declare_entry("Body force",
                      "0; 0; 0",
                      Patterns::Anything(),
                      "Body force density in dyn/cm^3, one expression per component (the first dim "
                      "are used), in x, y, z, t.");
    ExcludedRegionParameters::declare_parameters(prm);
    prm.enter_subsection("Linear solver");
    prm.declare_entry("Tolerance", "1e-8", Patterns::Double(0, 1), "GMRES tolerance relative to the right-hand side.");
    prm.declare_entry("Maximum iterations", "1000", Patterns::Integer(1), "GMRES iteration limit; more is a diverged solve.");
    prm.declare_entry("Velocity block solver",
                      "automatic",
                      Patterns::Selection("automatic|amg|ilu|direct"),
                      "Inside the block preconditioner: amg (one AMG cycle, scalable), ilu (one "
                      "ILU(0) sweep: cheap, good while the mass term dominates the velocity block), "
                      "direct (sparse LU of the velocity block, robust but costly in 3d), or "
                      "automatic (direct for steady 2d solves; for time steps ilu while the "
                      "diffusion number (mu + gamma) dt / (rho alpha0 h^2) on the shortest cell edge h "
                      "(gamma: Grad-div stabilization) is at most ILU diffusion number limit, amg "
                      "otherwise).");
    prm.declare_entry("ILU diffusion number limit",
                      "0.5",
                      Patterns::Double(0),
                      "Velocity block solver = automatic: the largest diffusion number (mu + gamma) dt / "
                      "(rho alpha0 h^2) at which a time step's velocity block is preconditioned by ILU(0) rather "
                      "than AMG (doc/fluid.md, Preconditioner).");
    prm.declare_entry("Pressure Laplacian",
                      "automatic",
                      Patterns::Selection("automatic|assembled|algebraic"),
                      "The pressure Laplacian L_p of the Schur complement approximation mu M_p^{-1} + "
                      "rho alpha0/dt L_p^{-1}: assembled (the finite-element Laplacian of the pressure space, "
                      "zero pressure on traction boundaries), algebraic (B D^{-1} B^T from the divergence "
                      "and the lumped velocity mass D: it sees every velocity held by a constraint, so an "
                      "excluded region's ragged edge enters as the no-slip wall it is; a wider stencil, dearer to "
                      "set up), or automatic (algebraic with an Excluded region, assembled otherwise; "
                      "doc/fluid.md, Preconditioner).");
    prm.declare_entry("Preconditioner refresh interval",
                      "100",
                      Patterns::Integer(1),
                      "Time-dependent runs: rebuild the velocity-block preconditioner at the latest every "
                      "this many time steps; sooner when the GMRES iterations it has cost beyond those "
                      "right after the last rebuild add up to Preconditioner rebuild cost, or when a "
                      "solve needs more than twice those iterations (the matrix changes slowly from step "
                      "to step). Steady solves rebuild it at every Newton/Picard iteration.");
    prm.declare_entry("Preconditioner rebuild cost",
                      "40",
                      Patterns::Integer(1),
                      "What a rebuild of the velocity-block AMG costs, in GMRES iterations: once the "
                      "iterations beyond those right after the last rebuild add up to this, it is rebuilt. "
                      "About 40 on the 3D demo (2.5 s of ML set-up against 0.06 s per iteration); less in "
                      "2D. A count, not a time, so that runs repeat exactly.");
    prm.leave_subsection();
    prm.enter_subsection("Nonlinear solver");
    prm.declare_entry("Method", "newton", Patterns::Selection("newton|picard"), "Steady Navier-Stokes iteration.");
    prm.declare_entry("Tolerance", "1e-10", Patterns::Double(0, 1), "Stop when the nonlinear residual |b - A(u) u| <= tolerance |b| (l2 norms over unconstrained DoFs).");
    prm.declare_entry("Maximum iterations", "50", Patterns::Integer(1), "Steady iteration limit.");
    prm.leave_subsection();
    prm.leave_subsection();
  }

  void FluidParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Fluid");
    stokes           = prm.get("Model") == "stokes";
    density          = prm.get_double("Density");
    viscosity        = prm.get_double("Viscosity");
    velocity_degree  = prm.get_integer("Velocity degree");
    grad_div         = prm.get_double("Grad-div stabilization");
    initial_velocity = prm.get("Initial velocity");
    body_force       = prm.get("Body force");
    excluded_region.parse_parameters(prm);
    check_positive("Fluid/Density", density);
    // Units: the commonest slip is SI (kg/m^3) in a CGS program.
    AssertThrow(density <= 30, ExcInvalidEntry("Fluid/Density", Utilities::to_string(density),
                                               "no liquid is denser than about 25 g/cm^3: Valsalva works in CGS "
                                               "units (blood: 1.06 g/cm^3); divide a density in kg/m^3 by 1000"));
    check_positive("Fluid/Viscosity", viscosity);
    prm.enter_subsection("Linear solver");
    linear_tolerance       = prm.get_double("Tolerance");
    linear_max_iterations  = prm.get_integer("Maximum iterations");
    preconditioner_refresh = prm.get_integer("Preconditioner refresh interval");
    rebuild_cost_iterations = prm.get_integer("Preconditioner rebuild cost");
    velocity_solver        = prm.get("Velocity block solver");
    ilu_diffusion_number   = prm.get_double("ILU diffusion number limit");
    pressure_laplacian     = prm.get("Pressure Laplacian");
    prm.leave_subsection();
    prm.enter_subsection("Nonlinear solver");
    newton                   = prm.get("Method") == "newton";
    nonlinear_tolerance      = prm.get_double("Tolerance");
    nonlinear_max_iterations = prm.get_integer("Maximum iterations");
    prm.leave_subsection();
    prm.leave_subsection();
  }
} // namespace valsalva::fluid
