// Pressure-driven flow in a 2d channel with traction (pressure) conditions at both ends and
// no-slip walls. Exact solution (Poiseuille; ../shared/reference/benchmarks.md): u = ΔP/(2 μ L)
// y (h - y), Q = h^3 ΔP / (12 μ L) per unit depth; here h = 1, L = 2, μ = 1, ΔP = 12, so
// Q = 0.5, and the mean pressures are 12 and 0. The velocity is quadratic and the pressure
// linear, so Taylor-Hood Q2/Q1 represents them exactly: the test asks for agreement to 1e-8
// (the solver tolerance). The same in Navier-Stokes form (convection vanishes for parallel flow)
// on 1 and 2 ranks. The outlet has backflow stabilisation on: with no backflow it must not
// change the solution.
#include "../tests.h"

using namespace valsalva::testing;

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string scene = R"(
subsection Scene
  set Output directory = poiseuille_output
end
subsection Time stepping
  set Mode = steady
end
subsection Fluid
  set Viscosity = 1
  subsection Mesh
    set Generator           = subdivided_hyper_rectangle
    set Generator arguments = 4, 2 : 0, 0 : 2, 1 : true
    set Global refinements  = 2
  end
  subsection Boundary conditions
    set Boundary ids = 0, 1, 2, 3
    subsection Boundary 0
      set Type     = traction
      set Pressure = 12
    end
    subsection Boundary 1
      set Type = do-nothing
      set Backflow stabilization = 1
    end
    subsection Boundary 2
      set Type = no-slip
    end
    subsection Boundary 3
      set Type = no-slip
    end
  end
end
subsection Diagnostics
  set Flux boundary ids          = 0, 1
  set Mean pressure boundary ids = 0, 1
  set Exact solution             = 3*y*(1-y); 0; 12 - 6*x
end
)";
  run_scene_reporting_status(scene, "poiseuille.prm");
  auto csv = read_csv_columns("poiseuille_output/timeseries.csv");
  check_range("inflow through boundary 0 (-Q)", csv["flux_0"].back(), -0.5 - 1e-8, -0.5 + 1e-8);
  check_range("outflow through boundary 1 (Q)", csv["flux_1"].back(), 0.5 - 1e-8, 0.5 + 1e-8);
  check_range("mean pressure at the inlet", csv["mean_pressure_0"].back(), 12 - 1e-7, 12 + 1e-7);
  check_range("mean pressure at the outlet", csv["mean_pressure_1"].back(), -1e-7, 1e-7);
  check_range("velocity L2 error", summary_value("poiseuille_output/summary.json", "velocity_l2_error"), 0, 1e-8);
}
