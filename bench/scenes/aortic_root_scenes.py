"""Writes prm/aortic_root.prm and prm/aortic_root_demo.prm (one source for their shared blocks).
Run from the top folder: /usr/bin/python3 bench/scenes/aortic_root_scenes.py"""
import math

from scene_blocks import blood, circulation, circulation_boundaries, no_slip

# Taken from the 2D valve's study (prm/valve_2d.prm): grad-div 10 cut the closed valve's leak
# from 5.2 to 1.5 ml/s (doc/valve-2d-sealing.md). Its effect on the 3D leak is not measured
# (that needs a cycle); its cost is: 3 steps of the 3D demo take the same GMRES iterations
# (22-23, 13) and wall time (1 min 20 s) as with grad-div 1. The leaflets' Kelvin-Voigt
# viscosity of 10 P took out the 2D leaflets' ringing after closure (doc/valve-2d-ringing.md).
# It is explicit; 30 steps of the 3D demo (dt 2e-4 s, 8 times the 2D valve's) with it stay
# within 0.3 % of the run without it (max |u|, leaflet speed, elastic energy, inflow) and take
# the same time. What it does to the 3D leaflets' ringing after closure is not measured.
GRAD_DIV = 10
def position_update_bdf2(kappa_wall, dt):
    """The Coupling entry for BDF2 positions, with why for this scene's tether (kPa/cm^2) and dt."""
    omega = math.sqrt(kappa_wall * 1e4 / 1.0)  # rad/s: sqrt(kappa / rho), kappa in dyn/cm^3, rho 1 g/cm^3
    omega_text = f"{omega:.2g}".replace("e+0", "e")
    return f'''  # The parts move by BDF2 positions (doc/coupling.md, "Position update"). The midpoint rule with
  # the fluid's BDF2 grows an oscillation by omega^2 dt / 4 per second: for the wall's tether
  # (omega = sqrt(kappa / rho) = {omega_text} rad/s, omega dt = {omega * dt:.2g}) that is {omega ** 2 * dt / 4:.0f} /s less the fluid's
  # damping. It rang one wall node in every undamped 3D run of the demo grids (at kappa = 1000).
  # BDF2 damps it: at n = 12 the wall's fastest node fell from 11 to 4 cm/s over 0.11-0.16 s
  # where the midpoint rule grew it to 678, with the same flow (doc/results.md, "BDF2 positions").
  set Position update = BDF2
'''
# The tissue round the root (why: the comment in the block).
EXCLUDED_REGION = '''  subsection Excluded region
    # The tissue round the root is not blood: the box's fluid beyond the wall's outer surface
    # (boundary id 4 of wall.msh) is held at rest, up to the wall's cuts. Without it the pocket
    # between wall and box, open to the outlet above the wall, carries the aortic pressure down
    # to the outside of the outflow tract, and in diastole the closed valve's load drives blood
    # through the porous (regularised) wall below the leaflets instead of through the valve
    # (doc/results.md, "Where the closed 3D valve leaked").
    # Depth tolerance: fluid cells mostly beyond the surface are held whole if that takes in
    # nothing deeper than the wall's thickness (0.15 cm): the lumen keeps its shape. With the
    # region, Linear solver/Pressure Laplacian = automatic takes the algebraic B D^-1 B^T, which
    # sees the velocities held where the edge cuts cells: at the demo's grid the diastole's
    # fluid alone needs 14-16 GMRES iterations per step after the first two (25-44 with the
    # assembled Laplacian), 12-14 without the region (doc/fluid.md, doc/pressure-laplacian.md).
    set Part                 = wall
    set Surface boundary ids = 4
    set Depth tolerance      = 0.15
  end
'''
LEAFLET_VISCOSITY = 10

def leaflet(k, kernel="IB_6"):
    return f'''  subsection Part leaflet-{k}
    set Element = P2
    subsection Mesh
      set Source = file
      set File   = output/model/aortic_root_ct/leaflet-{k}.msh
    end
    set Material ids = 0
    subsection Material 0
      set Law                     = Driessen
      set Parameter set           = fresh
      set Matrix subtraction      = stress-free
      set Volumetric penalty beta = 1000
      # Kelvin-Voigt viscosity (P) as in prm/valve_2d.prm; why and what it costs: the
      # generator, bench/scenes/aortic_root_scenes.py.
      set Viscosity               = {LEAFLET_VISCOSITY:g}
    end
    subsection Fibres
      set Source               = Poisson
      set Attachment ids       = 1
      set Free edge ids        = 2
      set Ventricular face ids = 3
      set Aortic face ids      = 4
    end
    subsection Boundary conditions
      # Anchored to the wall: the tether acts in the elements along the attachment (1) and at
      # the commissure ends (5); the rest of the leaflet moves with the blood.
      subsection Tether
        set Stiffness    = TETHER
        set Boundary ids = 1, 5
      end
    end
  end
'''

def coupling_part(name, kernel, minimum_points, points="quadrature"):
    rule = (f"    set Minimum points = {minimum_points}\n" if points == "quadrature" else
            f"    set Coupling points = {points}\n")
    return f"""  subsection Part {name}
    set Kernel         = {kernel}
{rule}  end
"""


def scene(out, description, coarse, level, dt, end, output_interval, progress, header, kappa_wall, kappa_leaflet,
          wall_c, regions_level, minimum_points=0, start=0, leaflet_points="quadrature", position_update=None):
    h = 5.5 / coarse
    inlet = h * (2 if coarse == 16 else 1)  # half side of the inlet square, inside the annulus (r 1.35)
    nz = 2 * coarse
    return header + f'''subsection Scene
  set Dimension        = 3
  set Effects          = fluid, structure, coupling, circulation
  set Model            = prm/model/aortic_root_ct.prm
  set Output directory = {out}
  set Description      = {description}
end

subsection Time stepping
  set Mode      = unsteady
  set Time step  = {dt}
  set Start time = {start}
  set End time   = {end}
end

subsection Output
  set Field output interval = {output_interval}
  set Progress interval     = {progress}
end

subsection Checkpoints
  set Interval (minutes) = 60
end

subsection Fluid
  # Grad-div {GRAD_DIV:g} as in prm/valve_2d.prm, where it cut the closed valve's leak 3.5-fold.
''' + blood(GRAD_DIV) + EXCLUDED_REGION + f'''  subsection Mesh
    # The paper's 5.5 x 5.5 x 11 cm box in the model's root frame (annulus centre at the
    # origin, z along the root's axis; the wall's inlet cut is the plane z = -1).
    set Generator           = subdivided_hyper_rectangle
    set Generator arguments = {coarse}, {coarse}, {nz} : -2.75, -2.75, -1 : 2.75, 2.75, 10 : true
    # The inlet: the square of coarse faces centred in the wall's inlet cut (inside its inner
    # radius of 1.35 cm), id 6; the rest of the bottom face is a wall.
    set Boundary id regions = 6 : -{inlet}, -{inlet}, -1.01 : {inlet}, {inlet}, -0.99
    set Global refinements  = 0
  end
  subsection Boundary conditions
    # colorize: 0/1 x = -+2.75, 2/3 y = -+2.75, 4/5 z = -1 and 10.
    set Boundary ids = 0, 1, 2, 3, 4, 5, 6
''' + no_slip(range(5)) + circulation_boundaries([5, 6]) + f'''  end
end

subsection Adaptive refinement
  # The root and the ascending aorta at the finest level (the paper's effective grid), the
  # far field of the box coarser.
  set Enabled       = {'true' if regions_level > 0 else 'false'}
  set Indicator     = none
  set Maximum level = {regions_level}
  set Regions       = -2.25, -2.25, -1 : 2.25, 2.25, 4.5
end

{circulation(6, 5, source_comment="P_in = P_LV(t) - R_src Q_in, R_src = 0.05 mmHg s/ml (the paper).",
             windkessel_comment="Stergiopulos' three-element Windkessel, type A (the paper).")}
subsection Structure
  set Parts = wall, leaflet-1, leaflet-2, leaflet-3
  subsection Part wall
    # Nearly rigid: a stiff neo-Hookean Q1 wall held by its tether (the paper, eq. for F).
    set Element = Q1
    subsection Mesh
      set Source = file
      set File   = output/model/aortic_root_ct/wall.msh
    end
    set Material ids = 0
    subsection Material 0
      set Law             = neo-Hookean
      set Shear modulus c = {wall_c}
    end
    subsection Boundary conditions
      subsection Tether
        set Stiffness = {kappa_wall}
      end
    end
  end
''' + "".join(leaflet(k).replace("TETHER", str(kappa_leaflet)) for k in (1, 2, 3)) + '''end

subsection Coupling
  set Max displacement per step = 0.5
''' + (position_update_bdf2(kappa_wall, dt) if position_update == "BDF2" else "") + coupling_part("wall", "IB_3", minimum_points) + "".join(
        coupling_part(f"leaflet-{k}", "IB_6", minimum_points, leaflet_points) for k in (1, 2, 3)) + '''end
'''

full_header = '''# The paper's aortic root in a cardiac cycle (a cluster run): the model of the shared CT
# (prm/model/aortic_root_ct.prm, built first if its output is missing) immersed in blood in a
# 5.5 x 5.5 x 11 cm box. Wall: Q1, stiff neo-Hookean, tethered, IB_3. Leaflets: P2, Driessen
# fresh (Material 0/Parameter set: fresh, fixed 0 mmHg, fixed 4 mmHg), anchored along the
# attachment, IB_6. The LV pressure drives the inlet through R_src; a Windkessel loads the outlet.
# Effective grid 0.86 mm: the 16 x 16 x 32 coarse cells (Q2 node spacing 1.72 mm) refined once
# around the root (node spacing 0.86 mm). The 0.43 mm variant: Adaptive refinement/Maximum
# level = 2 and Time step = 1.25e-5 (6e-6 for the leaflets, below), with the wall's Shear
# modulus c = 50 (below). dt is the paper's 2.5e-5 s (explicit coupling).
# The wall's c is 100 kPa, not the 1000 of earlier versions: the explicit coupling's limit for
# this thin wall, fitted to the 3D demo's runs at three grids and two c (doc/performance.md,
# "The wall's step limit"), dt_max = 0.55 sqrt(rho h^3 / (c t)), is 1.2e-5 s at c = 1000 and
# h = 0.086 cm, below the paper's step; at c = 100 it is 3.9e-5 s (and 1.4e-5 s at the 0.43 mm
# variant's h, hence c = 50 there: 1.9e-5 s); runs above 0.7 of it have grown unstable, and
# valsalva's log and --dry-run print it. Predicted, not run at these grids. The tether
# (10000 kPa/cm^2) keeps the wall within P / (kappa t) = 0.1 mm of its place at 120 mmHg.
# The leaflets' limit, the same law with their equivalent stretch modulus: 2.1e-4 s at rest,
# about 2.3e-5 s under the diastolic load (mean fibre stretch 1.227, c about 800 kPa), so the
# paper's dt is 1.1 times it and the log will warn in diastole; a fibre-stiffened ring ran
# stably up to 1.0-1.4 times the estimate (doc/performance.md, "The leaflets' limit"). Measured
# in the coupled 3D demo's diastole (bench/demo_3d_sealing.py), c reaches 1.0-1.4 MPa, which puts
# the limit at 1.7-1.9e-5 s here and the paper's dt at 1.3-1.5 times it: if the log warns and the
# leaflets' max velocity or elastic energy grows in diastole, halve dt (1.25e-5). For the 0.43 mm variant use Time step = 6e-6 (its diastolic
# estimate is 8e-6 s; 1.25e-5 would be 1.6 times it). If instead the wall's elastic energy grows
# in a long diastole (seen at n = 12 of the demo grid from 40 ms after the load, at grad-div 10,
# slowed but not stopped by a smaller dt), Grad-div stabilization = 100 held it there
# (doc/performance.md, "A growth the law does not explain").
# These limits are the midpoint rule's. The scene moves its parts by BDF2 positions (Coupling,
# below), for which the demo's wall at n = 8 was stable at 3.0 times the midpoint law's step and
# unstable at 3.6 (the thin 2D rings: 4 and 5.6; the log's estimate then uses 2.0 instead of
# 0.55), and on the demo's n = 12 grid a whole beat ran with BDF2 at twice the midpoint runs'
# step with the same volumes to 0.1 % (doc/performance.md, "With BDF2 in 3D"). So Time step =
# 5e-5 (16000 steps per cycle, half the cost below; 1.3 times the wall's midpoint law) is likely
# stable here; the paper's dt is kept until a run at this grid shows it.
# Expected cost (doc/performance.md, "The aortic root scenes"): 32000 steps per cycle, estimated
# from short runs at about 1100 core-hours and 17 hours per cycle on 64 ranks (the fluid solve
# sets it; the 0.43 mm variant at dt 6e-6 s: about 29000 core-hours), about 1 GB per rank.
'''
demo_header = '''# The default scene of scripts/run-demo: prm/aortic_root.prm on the coarsest grid, from rest at
# t = 0.05 s to 0.085 s (175 steps of 2e-4 s; 1.7 min on 2 ranks, doc/performance.md), the
# whole pipeline (CT -> model -> coupled run -> ParaView files and a hemodynamics plot). The LV
# pressure passes the aortic pressure at t = 0.056 s; the flow through the valve turns from
# backward (down to -29 ml/s: at this grid the closed valve leaks) to forward (+180 ml/s at
# 0.085 s), and the leaflets, first pushed towards the ventricle, open: their largest
# displacement reaches 5.9 mm at 0.085 s (doc/results.md, 24 December 2026). The Q2 node spacing
# of 3.4 mm gives the leaflets' IB_6 kernel a width of 2 cm, as wide as the root, so this is no
# converged physics: the closed valve does not seal at this grid.
# Differences from prm/aortic_root.prm besides the grid and dt:
# - the leaflets are coupled at their P2 nodes (Coupling points = nodes: 2125 points per
#   leaflet, nodes up to 0.9 spacings apart; at Gauss points the first 3 steps take 25 s
#   instead of 9 s, doc/nodal-coupling.md). The wall keeps its Gauss points (its Q1 nodes are
#   up to 1.3 spacings apart);
# - the tethers are 1000 kPa/cm^2, not 10000: a stiffer tether brings the wall's instability
#   forward at this dt with the midpoint rule. The wall moves at most 0.5 mm by 0.085 s, about
#   what its tether gives under the root's pressure (P / (kappa t) = 1 mm at 120 mmHg).
# The wall's c of 100 kPa and dt = 2e-4 s are within the explicit coupling's limit for this
# wall at this grid, dt_max = 0.55 sqrt(rho h^3 / (c t)) = 3.1e-4 s with the midpoint rule
# (doc/performance.md, "The wall's step limit"): with c = 1000 the wall's energy grows
# exponentially from t = 0.056 s, at dt = 3e-4 s it grows 7 times faster than at 2e-4 by 0.089 s,
# and at 4e-4 s the run stops at 0.091 s (a wall element inverts). The demo moves its parts by
# BDF2 positions, as prm/aortic_root.prm (Coupling, below; until 24 December 2026 it kept the
# midpoint rule, and the 3D benches still run it so unless given --position-update BDF2): the
# log's estimate is then 2.0 sqrt(rho h^3 / (c t)) = 1.1e-3 s, and this grid's wall, meshed half
# open, ran stably to 8.3e-4 s (doc/performance.md, "The 3D wall's BDF2 limit"). Over this window
# BDF2 gives the midpoint run's flows and opening (forward volume 2.26 against 2.27 ml, 179.6
# against 177.4 ml/s at 0.085 s, leaflets 5.94 against 5.96 mm) with the wall's fastest node at
# 3 cm/s, not 13 and ringing (bench/demo_3d_beat.py --end 0.085 --dt 2e-4 [--position-update
# BDF2]). dt stays 2e-4 s, the step the demo's figures were checked at.
# One Gauss point per P2 element (Minimum points = 1) inverts a leaflet element in the second
# step: a one-point rule does not integrate the P2 shape functions (a vertex function is -1/8
# at the centroid, its mean -1/20), so even a uniform fluid velocity gives the nodes
# alternating velocities.
'''
open("prm/aortic_root.prm", "w").write(scene("output/aortic_root", "The paper's aortic root, fresh leaflets, 0.86 mm",
    16, 1, 2.5e-5, 0.8, 400, 20, full_header, 10000, 10000, 100, 1, position_update="BDF2"))
open("prm/aortic_root_demo.prm", "w").write(scene("output/aortic_root_demo", "Aortic root demo: coarse grid, early systole",
    8, 0, 2e-4, 0.085, 25, 25, demo_header, 1000, 1000, 100, 0, start=0.05, leaflet_points="nodes",
    position_update="BDF2"))
