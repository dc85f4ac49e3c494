"""Writes prm/valve_2d.prm, the 2D aortic valve, and its variants for the accuracy-cost study.
Run from the top folder: /usr/bin/python3 bench/scenes/valve_2d_scene.py
As a module: valve_2d_scene(spacing=0.1, time_step=1e-4, ...) returns the scene's text.

Geometry (cm, flow along +x): a channel of diameter 2.4 (the annulus) with sinuses of Valsalva
bulging 0.5 cm between the annulus (x = 0) and the sinotubular junction (x = 2); its walls are
the fluid mesh's no-slip boundary. Two leaflets hinge at the annulus and are meshed closed,
their tips meeting on the axis."""
import math
import sys

from scene_blocks import blood, circulation, circulation_boundaries, no_slip

HALF_WIDTH = 1.2          # annulus radius, cm
SINUS_DEPTH, SINUS_LENGTH = 0.5, 2.0
CHANNEL = (-1.6, 6.4)     # inlet and outlet, x in cm
TIP_X = 0.6               # the closed leaflets' tip centres are at (TIP_X, +-tip_y)
LEAFLET_THICKNESS = 0.2  # cm, the default of valve_2d_scene(thickness)
ROOT_GAP = 0.02           # between the leaflet's root and the wall, cm

# A 2D channel carries flow per cm of depth. An effective depth D_eff = pi r / 2 gives the
# channel's section 2 r D_eff the annulus area pi r^2, so the paper's 0D parameters (mmHg s/ml,
# ml/mmHg) become R * D_eff and C / D_eff, and a 2D flow Q (ml/s per cm) is Q * D_eff in ml/s.
EFFECTIVE_DEPTH = math.pi * HALF_WIDTH / 2

# Why the scene's parts move by BDF2 positions (the comment in the block).
POSITION_UPDATE_BDF2 = '''  # The leaflets move by BDF2 positions (doc/coupling.md, "Position update"). The midpoint rule
  # with the fluid's BDF2 grows an oscillation by (omega dt)^2 / 4 per step: closed under load,
  # purely elastic leaflets rang on their stops, their energy swinging by 18569-23917 erg/cm and
  # points at 254-314 cm/s, pumping 17.6 ml/s back through the closed valve; BDF2 damps it (9-77
  # erg/cm, 0-1 cm/s, 6.3 ml/s; doc/valve-2d-ringing-bdf2.md).
  set Position update = BDF2
'''


def sinus_map(depth=SINUS_DEPTH):
    """The straight channel [x0, x1] x [-r, r] mapped onto the channel with sinuses: y scaled by
    1 + b(x) / r, with the bulge b = depth sin^2(pi x / length) between annulus and junction."""
    return (f"x; y * (1 + ((x > 0 && x < {SINUS_LENGTH}) ? "
            f"{depth:g}*sin(pi*x/{SINUS_LENGTH})^2 : 0) / {HALF_WIDTH})")


def rotated(v, angle):
    c, s = math.cos(angle), math.sin(angle)
    return (c * v[0] - s * v[1], s * v[0] + c * v[1])


def leaflet_map(mirror, tip_y, open_angle=0.0, thickness=LEAFLET_THICKNESS):
    """The leaflet is meshed as [s0, L] x [0, t] (s along it from the hinge (0, +-r) to the tip,
    r across) and mapped onto its reference position: the closed position, swung open about the
    hinge by open_angle (radians, towards the wall). s0 keeps its root corners ROOT_GAP inside
    the channel. Returns s0, L, the closed leaflet's downstream normal n, the map, and the
    stop's offset delta(X) = (X - X_closed(X)).n as an expression (0 for open_angle 0)."""
    sign = -1 if mirror else 1
    dx, dy = TIP_X, sign * (tip_y - HALF_WIDTH)
    length = math.hypot(dx, dy)
    closed_t = (dx / length, dy / length)
    closed_n = (-closed_t[1], closed_t[0])  # rotated by +90 degrees: the map keeps the cells' orientation
    aortic = closed_n if not mirror else (-closed_n[0], -closed_n[1])
    opening = sign * open_angle  # the upper leaflet opens counter-clockwise
    (tx, ty), (nx, ny) = rotated(closed_t, opening), rotated(closed_n, opening)
    t2 = thickness / 2
    root = (ROOT_GAP + t2 * abs(ny)) / abs(ty)
    hinge_y = sign * HALF_WIDTH
    # X_closed = H + R(-opening) (X - H), so delta = (X - H).(n - R(opening) n): linear in X.
    back = rotated(aortic, opening)
    vx, vy = aortic[0] - back[0], aortic[1] - back[1]
    offset = f"{vx:.6f}*x + {vy:.6f}*(y {'-' if hinge_y > 0 else '+'} {HALF_WIDTH})" if open_angle else "0"
    return root, length, aortic, (f"{tx:.6f}*x + {nx:.6f}*(y - {t2}); "
                                  f"{hinge_y} + {ty:.6f}*x + {ny:.6f}*(y - {t2})"), offset


def leaflet(name, mirror, cells_along, modulus, viscosity, tether, stop, stop_damping, tip_y, open_angle, thickness):
    root, length, aortic, transformation, stop_offset = leaflet_map(mirror, tip_y, open_angle, thickness)
    return f"""  subsection Part {name}
    set Element = Q2
    subsection Mesh
      # Boundary id 1: the root, by the wall; 0: the rest.
      set Generator           = subdivided_hyper_rectangle
      set Generator arguments = {cells_along}, 1 : {root:.4f}, 0 : {length:.4f}, {thickness:g} : false
      set Boundary id regions = 1 : {root - 0.01:.4f}, -0.01 : {root + 0.01:.4f}, {thickness + 0.01:g}
      set Transformation      = {transformation}
    end
    set Material ids = 0
    subsection Material 0
      set Law             = neo-Hookean
      set Shear modulus c = {modulus:g}
{f"      set Viscosity       = {viscosity:g}" + chr(10) if viscosity else ""}    end
    subsection Boundary conditions
      # Anchored at the root; the stop carries the closed valve's load (see the header).
      subsection Tether
        set Stiffness    = {tether:g}
        set Boundary ids = 1
      end
      subsection Stop
        set Stiffness = {stop:g}
        set Damping   = {stop_damping:g}
{f"        set Offset    = {stop_offset}" + chr(10) if stop_offset != "0" else ""}        set Direction = {aortic[0]:.6f}, {aortic[1]:.6f}
      end
    end
  end
"""


def band(level):
    """The Coupling entries that refine the fluid cells around the leaflets @p level times."""
    if not level:
        return ""
    return f"""  # The fluid cells within the kernels' reach of the leaflets (plus 2 node spacings) are
  # refined {level} time(s), and re-refined every 20 steps as the leaflets move.
  set Band refinement level = {level}
  set Band interval         = 20
"""


def valve_2d_scene(spacing=0.2, time_step=2.5e-5, end_time=2.4, kernel="IB_4", output="output/valve_2d",
                   leaflet_modulus=100, leaflet_viscosity=10, tether=2000, stop=5000, stop_damping=3, tip_y=0.0, open_degrees=25,
                   thickness=LEAFLET_THICKNESS, source_resistance=0.05, output_interval=800, description="2D aortic valve",
                   band_level=0, point_density=2, grad_div=10, coupling_points="quadrature", leaflet_refinement=1,
                   position_update="BDF2", sinus_depth=SINUS_DEPTH, outlet_x=CHANNEL[1]):
    """spacing: the fluid cells' size in the straight channel (Q2 nodes half that apart);
    tip_y: the closed tips' centres are at (TIP_X, +-tip_y); open_degrees: the leaflets are
    meshed swung open by this angle about their hinges, and stopped in the closed position;
    leaflet_viscosity: their Kelvin-Voigt viscosity (poise); band_level: the fluid cells around
    the leaflets are refined this many times (0: the uniform grid); point_density: Lagrangian
    points per Eulerian node spacing; grad_div: the fluid's grad-div stabilization;
    coupling_points: quadrature or nodes (Coupling/Part/Coupling points); leaflet_refinement:
    the leaflets get this many times more cells along their length; position_update: midpoint or
    BDF2 (Coupling/Position update; the studies run before BDF2 existed pin midpoint, which
    writes no entry, so that their scenes are the ones their reports were measured on);
    sinus_depth: how far the sinuses bulge beyond the annulus' radius (cm); outlet_x: where the
    channel ends downstream (cm)."""
    assert position_update in ("midpoint", "BDF2"), f"position_update: midpoint or BDF2, not {position_update}"
    open_angle = math.radians(open_degrees)
    nx = round((outlet_x - CHANNEL[0]) / spacing)
    ny = round(2 * HALF_WIDTH / spacing)
    r = EFFECTIVE_DEPTH
    leaflet_cells = max(4, round(1.4 / spacing)) * leaflet_refinement
    _, _, aortic, _, _ = leaflet_map(False, tip_y, thickness=thickness)
    corner_y = tip_y - thickness / 2 * abs(aortic[1])  # the closed tips' inner corners
    contact = "touching" if abs(corner_y) < 0.01 else ("overlapping" if corner_y < 0 else "apart")
    parts = (leaflet("leaflet-upper", False, leaflet_cells, leaflet_modulus, leaflet_viscosity, tether, stop, stop_damping, tip_y, open_angle, thickness)
             + leaflet("leaflet-lower", True, leaflet_cells, leaflet_modulus, leaflet_viscosity, tether, stop, stop_damping, tip_y, open_angle, thickness))
    coupling_points_entry = f"    set Coupling points = {coupling_points}\n" if coupling_points != "quadrature" else ""
    give_mm = 80 * 1333.2 / (thickness * stop * 1e4) * 10 if stop else float("inf")
    return f"""# A 2D aortic valve: two leaflets in a channel with sinuses, driven by the idealised LV pressure
# through the source resistance and loaded by the three-element Windkessel, for several cardiac
# cycles. Written by bench/scenes/valve_2d_scene.py (edit that, not this file).
#
# Geometry (cm, flow along +x): a channel of diameter {2 * HALF_WIDTH} with sinuses {sinus_depth:g} cm deep from
# the annulus (x = 0) to the sinotubular junction (x = {SINUS_LENGTH}). Unlike the 3D model, its walls
# are the fluid mesh's no-slip boundary, not an immersed tethered wall: in 2D an immersed wall
# leaves fluid pockets between wall and box that connect the two sides of the valve through
# the wall's leak, and its tether limits the time step.
#
# Leaflets: Q2, {thickness:g} cm thick, neo-Hookean c = {leaflet_modulus:g} kPa with a Kelvin-Voigt viscosity of
# {leaflet_viscosity:g} P, hinged at the annulus and anchored by
# a tether in their row of elements by the wall. They are meshed half open, swung {open_degrees:g} degrees
# about the hinge from their closed position, in which the tips' inner corners are {corner_y:.3f} cm
# from the axis ({contact}). Why (each measured on this scene, doc/valve-2d-designs.md):
#  - meshed closed with touching tips, the kernels glue the tips (they share the interpolated
#    velocity) and the two leaflets bulged downstream as one membrane: the valve did not open;
#    meshed closed with a gap between the tips, the gap leaked 70-150 ml/s all diastole;
#  - meshed open, their elastic recoil parts the tips in systole, and the tips can touch when
#    closed: the first closure sealed (under 1 ml/s);
#  - 0.1 cm thick leaflets curled in the systolic vortices and closed with their tips hooked,
#    leaking again; at 0.2 cm (8 times the bending stiffness) they keep their shape;
#  - tips overlapping by 0.1 cm when closed (the stop holds them pressed together) leak less
#    than tips just touching (4-5 against 5-6 ml/s in early diastole, doc/valve-2d-ringing.md).
#
# Grad-div stabilization {grad_div:g} (the 3D scenes take it too): the closed valve's leak in diastole is
# the Taylor-Hood velocity's discrete divergence at the pressure jump across the leaflets, which
# the grad-div term penalises: 5.2 ml/s at 1, 1.5 at 10, 0.6 at 100 (doc/valve-2d-sealing.md;
# at 100 the forward volume falls by 3 %). More Lagrangian points, other kernels, half the time
# step or tips pressed harder together did not reduce it.
#
# Time step: the explicit coupling is stable for dt below about h / sqrt(c / rho) of the
# leaflets' elements; at dt = 5e-5 s the leaflets (c = 100 kPa) rang and, on the finer grid,
# blew up (measured), and softer leaflets (c = 10 kPa) stretched to three times their length
# in systole. The stop's damping takes out the ringing of the closing impact. At dt = 2.5e-5 s
# purely elastic leaflets still ring on their stops through diastole (their elastic energy
# swinging by half its value every 0.5 ms, points at 200-500 cm/s), which pumps 15-17 ml/s
# back through the closed valve; halving dt takes a third of that out, and a leaflet viscosity
# of 10 P all of it (doc/valve-2d-ringing.md) at no extra cost. The viscosity is explicit too:
# keep it below about rho h^2 / (4 dt) for the leaflets' node spacing h. That ringing was the
# coupling's midpoint position update's (Coupling below): with BDF2 positions the elastic leaflets
# are as quiet as the viscous ones. The scene keeps the 10 P (tissue is viscoelastic, and it
# leaks a little less: 5.6 against 6.3 ml/s, doc/valve-2d-ringing-bdf2.md).
#
# Why a stop: a closed 3D leaflet carries the diastolic load by circumferential tension between
# its commissures. A 2D section has no such direction: a strip hinged at the wall can only bend,
# and one soft enough to open under a few mmHg folds back under 80. The leaflets therefore
# have a one-sided tether (Boundary conditions/Stop) in their closed position: a point moves
# freely to the aortic side of it (along the closed leaflet's downstream normal n, the way the
# leaflet opens) and is pushed back along n, with stiffness kappa_s, when pushed to the other
# side. Its Offset delta(X) = (X - X_closed(X)).n, linear in X for the swung mesh, puts the stop
# in the closed position. kappa_s = {stop:g} kPa/cm^2 holds a uniform 80 mmHg with {give_mm:.2f} mm of
# give and stays below the explicit coupling's limit 25 rho dx / dt^2.
#
# Flows are per cm of depth. The paper's 0D parameters are scaled by the effective depth
# D_eff = pi r / 2 = {r:.3f} cm (the channel's section 2 r D_eff is the annulus area pi r^2):
# resistances times D_eff, compliance over D_eff; Q * D_eff is then a flow in ml/s
# (bench/valve_2d.py reports stroke volumes so).
subsection Scene
  set Dimension        = 2
  set Effects          = fluid, structure, coupling, circulation
  set Output directory = {output}
  set Description      = {description}
end

subsection Time stepping
  set Mode      = unsteady
  set Time step = {time_step:g}
  set End time  = {end_time:g}
end

subsection Output
  set Field output interval = {output_interval}
  set Progress interval     = {max(output_interval, 400)}
end

subsection Checkpoints
  set Interval (minutes) = 30
end

subsection Fluid
{blood(grad_div)}  subsection Mesh
    # Cells of {spacing:g} cm in the straight channel (Q2 nodes {spacing / 2:g} cm apart), stretched
    # across the sinuses. colorize: 0 the inlet, 1 the outlet, 2 and 3 the walls.
    set Generator           = subdivided_hyper_rectangle
    set Generator arguments = {nx}, {ny} : {CHANNEL[0]}, {-HALF_WIDTH} : {outlet_x:g}, {HALF_WIDTH} : true
    set Transformation      = {sinus_map(sinus_depth)}
  end
  subsection Boundary conditions
    set Boundary ids = 0, 1, 2, 3
{circulation_boundaries([0, 1])}{no_slip([2, 3])}  end
end

{circulation(0, 1, source_resistance, r,
             "P_in = P_LV(t) - R_src Q_in; R_src = 0.05 mmHg s/ml (the paper) times D_eff.",
             "The paper's three-element Windkessel (type A), scaled by D_eff.")}
subsection Structure
  set Parts = leaflet-upper, leaflet-lower
{parts}end

subsection Coupling
{POSITION_UPDATE_BDF2 if position_update == "BDF2" else ""}{band(band_level)}  subsection Part leaflet-upper
    set Kernel        = {kernel}
{f"    set Point density = {point_density:g}" + chr(10) if point_density != 2 else ""}{coupling_points_entry}  end
  subsection Part leaflet-lower
    set Kernel        = {kernel}
{f"    set Point density = {point_density:g}" + chr(10) if point_density != 2 else ""}{coupling_points_entry}  end
end
"""


if __name__ == "__main__":
    with open("prm/valve_2d.prm", "w") as f:
        f.write(valve_2d_scene())
    # The default scene of scripts/run-demo: the valve from end-diastole through its opening to
    # peak flow (0.15 s: about 3 minutes, so that a fresh set-up plus the demo stay under 15).
    with open("prm/valve_2d_demo.prm", "w") as f:
        f.write(valve_2d_scene(end_time=0.15, output="output/valve_2d_demo", output_interval=400,
                               description="Demo: the 2D aortic valve opening, end-diastole to peak flow"))
    print("wrote prm/valve_2d.prm and prm/valve_2d_demo.prm", file=sys.stderr)
