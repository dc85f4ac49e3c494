// The thin-wall step limit (coupling/step_limit.h, doc/performance.md "The wall's step limit"):
// the log reports it and warns when dt is above 0.7 of it, and a thin wall below that stays stable.
// The case is bench/explicit_step_limit.py's: a thin neo-Hookean ring (Q1, 256 x 1 cells,
// radius 0.25 cm, thickness t = 0.01 cm, c = 0.3 kPa, IB_3) prestretched 4 % in a closed unit box
// (rho 1, mu 1 cP, h = 1/32), with a small grid-scale perturbation. Expected:
//  - the thickness the log reports, 2 V / S of the 256-gon ring, is cos(pi / 256) t = 0.01 cm;
//  - the dry run at dt = 0.5 dt_max reports the limit without a warning; at 2 dt_max it warns and
//    names the time-step entry and the part;
//  - at 0.5 dt_max the ring runs 300 steps and its total energy (elastic + the fluid's kinetic)
//    never exceeds its initial value by more than 10 %: the box is closed and nothing drives it,
//    so a stable run can only lose energy;
//  - at 2 dt_max the energy grows above 1.1 times its initial value or the run stops (the law's
//    prediction, which bench/explicit_step_limit.py brackets at three grids);
//  - with mu = 0.2 P (nu dt_max / h^2 = 0.11, where the bench found every run up to 8 dt_max
//    stable) the dry run says the limit is not estimated, and does not warn at 2 dt_max.
// With Coupling/Position update = BDF2 the law's constant is 2.0, not 0.55 (step_limit.h: fitted
// to the 3D demo's wall, unstable at 3.6 dt_max; the bench's BDF2 rings,
// doc/explicit-step-limit-bdf2.md, were stable at 4 dt_max and unstable at 5.6 in all five cases).
// Expected: at 2 dt_max the dry run does not warn (2 is 0.55 of the BDF2 estimate) and the ring's
// energy stays within 1.1 of its initial value over the 300 steps (the rings' bracket); at
// 8 dt_max (2.2 times the BDF2 estimate) the dry run warns, and the run grows or stops.
#include "coupled_rings.h"

#include <cmath>

using namespace valsalva::testing;

namespace
{
  const double spacing = 1.0 / 32, thickness = 0.01, modulus = 3000; // cm, cm, dyn/cm^2
  const double dt_max  = 0.55 * std::sqrt(spacing * spacing * spacing / (modulus * thickness));

  std::string thin_ring(const double dt, const double viscosity = 0.01, const std::string &position_update = "midpoint")
  {
    std::ostringstream scene;
    scene << "subsection Scene\n  set Dimension = 2\n  set Effects = fluid, structure, coupling\n"
          << "  set Output directory = output_thin_wall\nend\n"
          << "subsection Time stepping\n  set Mode = unsteady\n  set Time step = " << dt << "\n  set End time = " << 300 * dt
          << "\nend\nsubsection Output\n  set Field output interval = 0\n  set Progress interval = 100\nend\n"
          << "subsection Fluid\n  set Density = 1\n  set Viscosity = " << viscosity << "\n  set Grad-div stabilization = 10\n"
          << "  subsection Mesh\n    set Generator = hyper_cube\n    set Generator arguments = 0 : 1 : true\n"
          << "    set Global refinements = 4\n  end\n  subsection Boundary conditions\n    set Boundary ids = 0, 1, 2, 3\n";
    for (int b = 0; b < 4; ++b)
      scene << "    subsection Boundary " << b << "\n      set Type = no-slip\n    end\n";
    scene << "  end\nend\nsubsection Structure\n  set Parts = ring\n  subsection Part ring\n    set Element = Q1\n"
          << "    subsection Mesh\n      set Generator = hyper_shell\n"
          << "      set Generator arguments = 0.5, 0.5 : 0.25 : 0.26 : 256 : true\n      set Global refinements = 0\n    end\n"
          << "    set Initial displacement = 0.04*(x-0.5) + 1e-4*sin(101*x+37*y); 0.04*(y-0.5) + 1e-4*sin(173*x-211*y)\n"
          << "    set Material ids = 0\n    subsection Material 0\n      set Law = neo-Hookean\n"
          << "      set Shear modulus c = 0.3\n    end\n  end\nend\n"
          << "subsection Coupling\n  set Position update = " << position_update
          << "\n  subsection Part ring\n    set Kernel = IB_3\n  end\nend\n";
    return scene.str();
  }

  bool contains(const std::string &text, const std::string &word) { return text.find(word) != std::string::npos; }

  /// max over the steps of (elastic + kinetic energy) / its initial value.
  double energy_growth()
  {
    auto         c       = read_csv_columns("output_thin_wall/timeseries.csv");
    const double initial = c["ring_elastic_energy"][0] + c["kinetic_energy"][0];
    double       largest = 0;
    for (unsigned int i = 0; i < c["step"].size(); ++i)
      largest = std::max(largest, (c["ring_elastic_energy"][i] + c["kinetic_energy"][i]) / initial);
    return largest;
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);

  const auto below = run_scene(thin_ring(0.5 * dt_max), "thin_wall.prm", {"--dry-run"});
  out() << "dry run at 0.5 dt_max: reports the limit: " << (contains(below.log, "thin-wall step limit") ? "yes" : "NO")
        << ", warns: " << (contains(below.log, "Warning") ? "YES" : "no") << std::endl;
  std::smatch m;
  if (std::regex_search(below.log, m, std::regex("t = ([0-9.e-]+) cm from its volume")))
    check_range("reported thickness (cm)", std::stod(m[1]), 0.00995, 0.01005);
  else
    out() << "reported thickness: NOT FOUND" << std::endl;

  const auto above = run_scene(thin_ring(2 * dt_max), "thin_wall.prm", {"--dry-run"});
  out() << "dry run at 2 dt_max: warns naming the time step and the part: "
        << (contains(above.log, "Warning: Time stepping/Time step") && contains(above.log, "part ring") ? "yes" : "NO")
        << std::endl;

  const auto viscous = run_scene(thin_ring(2 * dt_max, 0.2), "thin_wall.prm", {"--dry-run"});
  out() << "dry run at mu = 0.2 P: not estimated: " << (contains(viscous.log, "not estimated") ? "yes" : "NO")
        << ", warns: " << (contains(viscous.log, "Warning") ? "YES" : "no") << std::endl;

  out() << "run at 0.5 dt_max: ";
  if (run_scene_reporting_status(thin_ring(0.5 * dt_max), "thin_wall.prm").status == 0)
    check_range("max energy / initial", energy_growth(), 0, 1.1);

  const auto fast = run_scene(thin_ring(2 * dt_max), "thin_wall.prm");
  const bool grew = fast.status != 0 || energy_growth() > 1.1;
  out() << "run at 2 dt_max grows or stops: " << (grew ? "yes" : "NO") << std::endl;
  if (!grew && is_root())
    std::cerr << "energy growth at 2 dt_max: " << energy_growth() << std::endl;

  const auto bdf2_below = run_scene(thin_ring(2 * dt_max, 0.01, "BDF2"), "thin_wall.prm", {"--dry-run"});
  out() << "BDF2 positions, dry run at 2 dt_max: reports the BDF2 law: "
        << (contains(bdf2_below.log, "2 sqrt(rho h^3 / (c t)) for BDF2 positions") ? "yes" : "NO")
        << ", warns: " << (contains(bdf2_below.log, "Warning") ? "YES" : "no") << std::endl;
  const auto bdf2_above = run_scene(thin_ring(8 * dt_max, 0.01, "BDF2"), "thin_wall.prm", {"--dry-run"});
  out() << "BDF2 positions, dry run at 8 dt_max: warns: " << (contains(bdf2_above.log, "Warning: Time stepping") ? "yes" : "NO")
        << std::endl;
  out() << "BDF2 positions, run at 2 dt_max: ";
  if (run_scene_reporting_status(thin_ring(2 * dt_max, 0.01, "BDF2"), "thin_wall.prm").status == 0)
    check_range("max energy / initial", energy_growth(), 0, 1.1);
  const auto bdf2_fast = run_scene(thin_ring(8 * dt_max, 0.01, "BDF2"), "thin_wall.prm");
  out() << "BDF2 positions, run at 8 dt_max grows or stops: "
        << (bdf2_fast.status != 0 || energy_growth() > 1.1 ? "yes" : "NO") << std::endl;
}
