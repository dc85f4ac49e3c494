#pragma once
/**
 * The explicit coupling's time-step limit for a thin stiff wall (doc/performance.md, "The
 * wall's step limit"):
 *
 *     dt_max = 0.55 sqrt(rho h^3 / (c t))
 *
 * rho the fluid's density, h the Eulerian node spacing, c the wall's neo-Hookean modulus, t its
 * thickness. For other laws (the Driessen leaflets), and for any part once it deforms, c is the
 * equivalent stretch modulus (structure::equivalent_stretch_modulus) averaged over patches of
 * the fluid's node spacing, where the part is stiffest (ElasticForces::largest_stretch_modulus):
 * the fibres stiffen exponentially with stretch, so a loaded leaflet's limit is far below its
 * limit at rest, and the run re-estimates it as the parts deform (the <part>_step_limit column). An undamped explicit step needs omega dt < 2 for the stiffest mode the fluid sees;
 * for a wall thinner than the kernel that is its membrane mode at the shortest wavelength the
 * kernel passes (k ~ 1 / h), whose stiffness c t k^2 per unit area works against an added mass
 * of fluid of about rho / k: omega^2 ~ c t k^3 / rho. The constant is fitted to the 3D demo's
 * runs at three grids and two moduli; bench/explicit_step_limit.py checks it on a 2D ring.
 * It holds where the fluid's viscosity is too weak to damp those modes within a step
 * (nu dt_max / h^2 small). An estimate to choose dt by, not a bound; for the leaflets it is the
 * wall's law with their stiffness, checked against the runs in doc/explicit-step-limit.md.
 *
 * The constant 0.55 is the midpoint position update's. That rule grows every oscillation by
 * (omega dt)^2 / 4 per step (doc/coupling.md, "Position update"), and the limit is where this
 * growth of the grid-scale modes outruns the fluid's damping. BDF2 positions damp them instead:
 * on the same rings (bench/explicit_step_limit.py --position-update BDF2,
 * doc/explicit-step-limit-bdf2.md) every case was stable at 4 times the midpoint law's dt_max
 * and unstable at 5.6, at three grids, two moduli and two thicknesses. The 3D demo's wall
 * (n = 8, bench/demo_3d_beat.py --position-update BDF2, doc/performance.md) goes unstable
 * sooner: stable at 3.0 times the midpoint law, unstable at 3.6. As the midpoint constant, the
 * BDF2 constant is fitted to the 3D wall: 0.55 x 3.6 = 2.0, so the 3D limit lies at 0.83-1.0 of
 * the estimate and the warning (0.7, 2.5 times the midpoint law) comes before it.
 * One constant for every kernel and coupling point: IB_4 and IB_6 lift the ring's limit by only
 * 1.2-1.4 times, nodes not at all (bench/explicit_step_limit.py --kernels), so the law is on
 * the safe side for them.
 * For the leaflets the estimate takes their stiffest patch, a few hot elements under the
 * exponential fibres, and the 3D valve ran far above it (14-28 times with the midpoint rule,
 * up to 22 with BDF2 in the ejection, 11 in the closure, which failed at 13 and 21); their
 * warning says so instead of predicting a growth.
 */
#include <string>

namespace valsalva::coupling
{
  struct ThinWallStepLimit
  {
    static constexpr double midpoint_constant = 0.55;
    static constexpr double bdf2_constant     = 2.0;
    /// The measured limits lie between 0.7 and 1.0 of the estimate (3D demo, 2D ring): below
    /// this fraction every run was stable.
    static constexpr double safe_fraction = 0.7;

    /// Above this nu dt_max / h^2 viscosity damps the wall's grid-scale modes and the law does
    /// not hold: a 2D ring at 0.11-0.16 ran stably at 8 times dt_max; it was checked up to 0.01.
    static constexpr double max_viscous_number = 0.02;

    double density   = 1; ///< g/cm^3
    double viscosity = 0; ///< dynamic, P
    double spacing   = 0; ///< Eulerian node spacing h (cm)
    double modulus   = 0; ///< neo-Hookean c or the equivalent stretch modulus (dyn/cm^2)
    /// Where the modulus comes from, for the log ("" : the neo-Hookean law's c).
    std::string modulus_origin;
    double thickness = 0; ///< t (cm)
    bool   bdf2_positions = false; ///< Coupling/Position update = BDF2 (else midpoint)
    /// The modulus is a fibre law's stiffest patch (the leaflets), not a neo-Hookean c. Its
    /// warning then says what the runs showed: a uniformly stretched fibre ring went unstable at
    /// 1.4-2.0 times the estimate, but the 3D valve's leaflets, stiff in a few patches only, ran
    /// stably far above it (doc/performance.md, "The leaflets' limit").
    bool   fibre_reinforced = false;

    /// The law's constant for the position update.
    double fitted_constant() const { return bdf2_positions ? bdf2_constant : midpoint_constant; }

    /// sqrt(rho h^3 / (c t)) (s): the law without its constant.
    double time_scale() const;
    /// dt_max (s).
    double estimate() const;
    /// dt_max of the midpoint rule (s): 1 / omega of the wall's grid-scale mode up to a constant,
    /// whatever the scheme.
    double midpoint_estimate() const;
    /// The wall is thinner than the kernel's support (2 @p half_support h).
    bool thin(const double half_support) const;
    /// nu dt_max / h^2 with the midpoint rule's dt_max, i.e. nu / (omega h^2) of the mode, a property
    /// of the mode and not of the scheme: the law holds where it is small (inertia-dominated modes;
    /// the BDF2 rings were checked up to 0.008 by this measure).
    double viscous_number() const;
    /// One log line: the estimate, its inputs, and a warning when @p dt is above safe_fraction of
    /// it; or, in the viscous regime, that the law does not apply.
    std::string describe(const std::string &part_name, const double dt) const;
    /// The warning of describe() alone: empty when @p dt is below safe_fraction of the
    /// estimate or the law does not apply. It names the time-step entry, the part and the dt
    /// below safe_fraction of the estimate, and for a neo-Hookean part the c that would be.
    std::string warning(const std::string &part_name, const double dt) const;
  };
} // namespace valsalva::coupling
