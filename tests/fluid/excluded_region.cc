// Fluid/Excluded region: the fluid beyond a part's surface is held at rest.
// 1. Geometry (fluid::SurfaceExterior), exact by construction: on a cylindrical shell (inner
//    radius 1, outer 2, length 4, open ends) with its outer surface as the surface, points
//    radially outside it are in the region, points in the wall, in the lumen and past the open
//    ends (beyond the rim, where a vessel's outlet opens into the box) are not.
// 2. Flow (../shared/reference/benchmarks.md, Poiseuille): a 2x2 box, pressure 12 at x = 0 and
//    0 at x = 2, no-slip at y = 0 and y = 2, viscosity 1, with the region y >= 1 excluded
//    (beyond the top of a part [0,2]x[0,1] used only for its surface). The fluid then flows in
//    the channel 0 < y < 1 alone: u = 3 y (1 - y), Q = 0.5, and u = 0 above. Quadratic in a
//    Q2 velocity, so the discrete solution is exact to the solver tolerance (1e-8); without
//    the region the whole box would carry Q = 4. The pressure DoFs that only resting
//    velocities test are held at zero, or the system would be singular: the solve converging
//    shows they are. On 1 and 2 ranks.
// 3. Conditioning (a property): the part's top moved to y = 1.03, 0.03 above the node row
//    y = 1 and below the next (1.0625). The cells above y = 1 then have two thirds of their
//    velocity nodes in the region and the rest 0.03 inside the surface, within the Depth
//    tolerance of 0.05, so the whole cell is held (the rule that keeps GMRES from the weakly
//    tested pressures of nearly resting cells: without it, 120 iterations against 37). So the channel is again 0 < y < 1 (Q = 0.5 exactly), and GMRES needs at most 1.2 times the iterations
//    of the edge on the node row.
// 4. The Schur complement's pressure Laplacian (a property): the same off-row surface held node
//    by node (Depth tolerance 0: the cells above y = 1 keep their bottom row of velocities free
//    and test their pressures weakly), five time steps of 1e-4 from rest (the mass term
//    rho alpha0/dt dominates the viscous one 230 to 1, as in the 3D root: 1e5 to 1), the velocity
//    block by AMG. Linear solver/Pressure Laplacian = algebraic, B D^{-1} B^T, drops the held
//    velocities exactly as the Schur complement B A^{-1} B^T does, so GMRES needs at most 1.2
//    times the iterations of the surface on the node row (measured 1.0 on 1 and 2 ranks; the
//    assembled Laplacian, which keeps the weakly tested cells' full stencil: 2.6).
#include "../tests.h"

#include <valsalva/fluid/excluded_region.h>

#include <deal.II/grid/grid_generator.h>

using namespace valsalva::testing;
using dealii::Point;

namespace
{
  void check_cylinder_exterior()
  {
    dealii::Triangulation<3> shell;
    dealii::GridGenerator::cylinder_shell(shell, 4, 1, 2, 24, 8);
    for (const auto &cell : shell.active_cell_iterators())
      for (const auto &face : cell->face_iterators())
        if (face->at_boundary())
          {
            const auto   c = face->center();
            const double r = std::hypot(c[0], c[1]);
            face->set_boundary_id(r > 1.5 && c[2] > 1e-6 && c[2] < 4 - 1e-6 ? 4 : 0);
          }
    const valsalva::fluid::SurfaceExterior<3> exterior(shell, {4}, "test");
    const std::vector<std::pair<std::string, std::pair<Point<3>, bool>>> cases = {
      {"outside the wall, r = 2.5", {Point<3>(2.5, 0, 2), true}},
      {"outside the wall, r = 3.5, another angle", {Point<3>(-2.4, 2.4, 1), true}},
      {"in the wall, r = 1.8", {Point<3>(0, 1.8, 3), false}},
      {"in the lumen, r = 0.5", {Point<3>(0.5, 0, 2), false}},
      {"on the axis", {Point<3>(0, 0, 0.1), false}},
      {"past the open end, r = 2.5, 1 above the rim", {Point<3>(2.5, 0, 5), false}},
      {"past the open end, in line with the lumen", {Point<3>(0.5, 0, 4.5), false}}};
    for (const auto &[what, point_and_expected] : cases)
      out() << what << ": " << (exterior.contains(point_and_expected.first) == point_and_expected.second ? "as expected" : "WRONG")
            << std::endl;
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  check_cylinder_exterior();
  const std::string scene = R"(
subsection Scene
  set Effects          = fluid
  set Output directory = excluded_output
end
subsection Time stepping
  set Mode = steady
end
subsection Fluid
  set Viscosity = 1
  subsection Mesh
    set Generator           = subdivided_hyper_rectangle
    set Generator arguments = 2, 2 : 0, 0 : 2, 2 : true
    set Global refinements  = 3
  end
  subsection Excluded region
    set Part                 = channel
    set Surface boundary ids = 3
    set Depth tolerance      = 0.05
  end
  subsection Boundary conditions
    set Boundary ids = 0, 1, 2, 3
    subsection Boundary 0
      set Type     = traction
      set Pressure = 12
    end
    subsection Boundary 1
      set Type = traction
    end
    subsection Boundary 2
      set Type = no-slip
    end
    subsection Boundary 3
      set Type = no-slip
    end
  end
end
subsection Structure
  set Parts = channel
  subsection Part channel
    set Element = Q1
    subsection Mesh
      # Boundary id 3: its top, y = 1.
      set Generator           = subdivided_hyper_rectangle
      set Generator arguments = 4, 2 : 0, 0 : 2, 1 : true
    end
  end
end
subsection Diagnostics
  set Flux boundary ids = 0, 1
  set Exact solution    = (y < 1 ? 3*y*(1-y) : 0); 0; 12 - 6*x
end
)";
  run_scene_reporting_status(scene, "excluded.prm");
  auto csv = read_csv_columns("excluded_output/timeseries.csv");
  check_range("inflow through boundary 0 (-Q)", csv["flux_0"].back(), -0.5 - 1e-8, -0.5 + 1e-8);
  check_range("outflow through boundary 1 (Q)", csv["flux_1"].back(), 0.5 - 1e-8, 0.5 + 1e-8);
  check_range("velocity L2 error", summary_value("excluded_output/summary.json", "velocity_l2_error"), 0, 1e-8);

  const std::string off_row = replace(replace(scene, "0, 0 : 2, 1 : true", "0, 0 : 2, 1.03 : true"), "excluded_output",
                                      "off_row_output");
  run_scene_reporting_status(off_row, "off_row.prm");
  auto off = read_csv_columns("off_row_output/timeseries.csv");
  check_range("surface off the node row: outflow (Q)", off["flux_1"].back(), 0.5 - 1e-8, 0.5 + 1e-8);
  check_range("surface off the node row: GMRES iterations / on the row", off["linear_iterations"].back() /
                                                                            csv["linear_iterations"].back(),
              0, 1.2);

  const auto unsteady = [&](const std::string &text, const std::string &name, const std::string &laplacian) {
    const std::string edited =
      replace(replace(replace(replace(text, "set Depth tolerance      = 0.05", "set Depth tolerance      = 0"),
                              "  set Mode = steady\n", "  set Mode = unsteady\n  set Time step = 1e-4\n  set End time = 5e-4\n"),
                      "subsection Fluid\n",
                      "subsection Fluid\n  subsection Linear solver\n    set Velocity block solver = amg\n"
                      "    set Pressure Laplacian = " + laplacian + "\n  end\n"),
              "excluded_output", name + "_output");
    run_scene_reporting_status(edited, name + ".prm");
    double iterations = 0;
    for (const double i : read_csv_columns(name + "_output/timeseries.csv")["linear_iterations"])
      iterations += i;
    return iterations;
  };
  const double on_row_iterations  = unsteady(scene, "on_row_algebraic", "algebraic");
  const double off_row_iterations = unsteady(replace(scene, "0, 0 : 2, 1 : true", "0, 0 : 2, 1.03 : true"),
                                             "off_row_algebraic", "algebraic");
  check_range("time steps, held node by node off the row, algebraic L_p: GMRES iterations / on the row",
              off_row_iterations / on_row_iterations, 0, 1.2);
}
