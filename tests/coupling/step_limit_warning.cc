// The thin-wall step limit's warning (coupling/step_limit.h) for the two kinds of part, without
// a run: a neo-Hookean wall and fibre-reinforced leaflets (ThinWallStepLimit::fibre_reinforced).
// Expected, from the law dt_max = C sqrt(rho h^3 / (c t)) written out here (C = 0.55 for the
// midpoint positions, 2.0 for BDF2; rho 1 g/cm^3, h 0.229 cm, c 100 kPa, t 0.15 cm: the demo's
// wall at n = 12) and the warning's threshold, 0.7 of it:
//  - no warning at 0.69 dt_max, a warning at 0.71 dt_max, with either position update;
//  - every warning names the time-step entry and the part, and the dt that would be below
//    0.7 dt_max (printed to 3 digits);
//  - the neo-Hookean wall's predicts the growth (every 3D wall and 2D ring above 0.7 of it
//    grew, doc/performance.md) and gives the c that would be below;
//  - the leaflets' does not predict a growth (3D leaflets ran stably far above their estimate,
//    doc/performance.md, "The leaflets' limit"): it names their energy and velocity columns to
//    watch and offers no shear modulus (their law has none).
#include <valsalva/base/units.h>
#include <valsalva/coupling/step_limit.h>

#include "../tests.h"

#include <cmath>

using namespace valsalva;
using valsalva::testing::out;

namespace
{
  bool contains(const std::string &text, const std::string &word) { return text.find(word) != std::string::npos; }
  const char *yes_no(const bool b) { return b ? "yes" : "no"; }

  std::string three_digits(const double x)
  {
    std::ostringstream s;
    s.precision(3);
    s << x;
    return s.str();
  }
} // namespace

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const double rho = 1, h = 0.229, c = 100 * units::kPa, t = 0.15;
  for (const bool bdf2 : {false, true})
    for (const bool fibres : {false, true})
      {
        coupling::ThinWallStepLimit limit;
        limit.density          = rho;
        limit.viscosity        = 0.04;
        limit.spacing          = h;
        limit.modulus          = c;
        limit.thickness        = t;
        limit.bdf2_positions   = bdf2;
        limit.fibre_reinforced = fibres;
        if (fibres)
          limit.modulus_origin = "where it is stiffest at step 10, t = 0.1 s";
        const std::string part    = fibres ? "leaflet-1" : "wall";
        const double      dt_max  = (bdf2 ? 2.0 : 0.55) * std::sqrt(rho * h * h * h / (c * t));
        const std::string heading = std::string(bdf2 ? "BDF2" : "midpoint") + ", " + (fibres ? "fibre-reinforced" : "neo-Hookean");
        out() << heading << ": estimate within 1e-12 of the law: " << yes_no(std::abs(limit.estimate() - dt_max) < 1e-12 * dt_max)
              << "\n";
        out() << heading << ": warns at 0.69 dt_max: " << yes_no(!limit.warning(part, 0.69 * dt_max).empty()) << "\n";
        const std::string warning = limit.warning(part, 0.71 * dt_max);
        out() << heading << ": warns at 0.71 dt_max naming the entry, the part and the dt below 0.7 dt_max: "
              << yes_no(contains(warning, "Time stepping/Time step") && contains(warning, "part " + part) &&
                        contains(warning, "below " + three_digits(0.7 * dt_max) + " s"))
              << "\n";
        out() << heading << ": predicts the growth: " << yes_no(contains(warning, "expect its elastic energy to grow"))
              << ", offers a shear modulus: " << yes_no(contains(warning, "Shear modulus c"))
              << ", names the columns to watch: "
              << yes_no(contains(warning, part + "_elastic_energy") && contains(warning, part + "_max_velocity")) << "\n";
      }
}
