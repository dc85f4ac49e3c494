#!/usr/bin/python3
"""The explicit coupling's time-step limit for a thin stiff wall, against the law fitted to the
3D demo's runs (doc/performance.md, "The wall's step limit"):

    dt_max ~= 0.55 sqrt(rho h^3 / (c t))

(h the Eulerian Q2 node spacing, c the wall's neo-Hookean modulus, t its thickness, rho the
blood's density). It is the limit of an undamped explicit step, dt < 2 / omega, for the wall's
in-plane (membrane) mode at the shortest wavelength the kernel passes, a few spacings, whose
stiffness per unit area ~ c t k^2 works against an added mass of fluid ~ rho / k: omega^2 ~
c t k^3 / rho with k ~ 1 / h, so dt_max scales as h^(3/2) (not as h, IBAMR's rule for a tether).

Here the law is checked on a case it was not fitted to: a thin neo-Hookean ring (Q1, one cell
through its thickness as the 3D wall is, 256 cells around, IB_3 at Gauss points, the wall's
coupling) of radius 0.25 cm and thickness t = 0.01 cm (c = 0.3 kPa; at h = 1/32 also c = 1.2 kPa,
and t = 0.02 cm, to check the law's c t), prestretched 4 % in a closed unit box of
water-like fluid (rho 1, mu 1 cP) with a small grid-scale perturbation. The box is closed and
nothing drives it, so its total energy (the ring's elastic energy plus the fluid's kinetic
energy) can only fall: a run whose energy rises above 1.1 times its initial value, or that stops
(the coupling's step guard, an inverted element), is unstable. At each of three grids (h = 1/16,
1/32, 1/64) it runs 300 steps at dt = f dt_max for f = 0.5, 0.7, 0.85, 1, 1.4 and 2, and reports
the largest stable and the smallest unstable f. Then the leaflets' law: the same ring of the
Driessen fresh set with its fibres along x, prestretched by 0.3 and 0.6, run at f times the
estimate valsalva makes at that prestretch (c the equivalent stretch modulus), to check that
the re-estimated limit is safe where the at-rest one is not. Writes doc/explicit-step-limit.md.

    bench/explicit_step_limit.py [--reuse] [--position-update BDF2 | --kernels]
                                             (from the repository root, after scripts/setup;
                                              two runs at a time, about 10 minutes)

--position-update BDF2: instead, the neo-Hookean rings of nearly inviscid fluid (the first five
cases) with the parts moved by BDF2 positions (Coupling/Position update) beside the midpoint rule,
in the same invocation, at f up to 16: does the law, fitted to midpoint runs, hold for BDF2?
Writes doc/explicit-step-limit-bdf2.md.
--kernels: instead, the ring of h = 1/32 with IB_3, IB_4 and IB_6 at Gauss points and IB_3 and IB_6
at its nodes (`Coupling points = nodes`, the 3D leaflets'), and of h = 1/16 with IB_6, by both
position updates at f up to 32: does the law, fitted to the wall's IB_3 at Gauss points, hold for
the leaflets' coupling? Writes doc/explicit-step-limit-kernels.md.
"""
import csv
import json
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
from study_tools import check_options, executable, option_value  # noqa: E402 (bench/ is on the path: the script's folder)
if __name__ == "__main__":
    check_options(__doc__, flags=("--reuse", "--kernels"), values={"--position-update": ("BDF2",)})
VALSALVA = executable("valsalva")
WORK = ROOT / "output" / "bench_explicit_step_limit"
RHO = 1.0
RADIUS = 0.25
# (Q2 refinements of the unit box, the ring's c in kPa, its thickness in cm, the fluid's mu in P):
# three grids at one wall (node spacing 1/16, 1/32, 1/64), then at h = 1/32 a wall 4 times stiffer
# and one twice as thick, all nearly inviscid (mu 1 cP: nu dt / h^2 < 0.01); then two grids at
# mu = 0.2 P (the ring benchmarks' fluid), where viscosity damps the grid-scale modes.
CASES = [(3, 0.3, 0.01, 0.01), (4, 0.3, 0.01, 0.01), (5, 0.3, 0.01, 0.01), (4, 1.2, 0.01, 0.01), (4, 0.3, 0.02, 0.01),
         (4, 0.3, 0.01, 0.2), (5, 0.3, 0.01, 0.2)]
LAW_CONSTANT = 0.55              # fitted to the 3D demo (doc/performance.md)
STEPS = 300
FACTORS = [0.5, 0.7, 0.85, 1.0, 1.4, 2.0]
VISCOUS_FACTORS = [1.0, 1.4, 2.0, 2.8, 4.0, 5.6, 8.0]
# The leaflets' law on the same ring (fibres along x, so stiff at its top and bottom), at two
# radial prestretches: (Q2 refinements, prestretch). The limit is estimated at the prestretched
# state, where the fibres are several times stiffer than at rest.
FIBRE_CASES = [(4, 0.3), (4, 0.6)]
FIBRE_THICKNESS = 0.01
ENERGY_GROWTH = 1.1
# --position-update BDF2: both schemes at these f (BDF2's damping may carry it past the midpoint
# rule's limit; the linear analysis of doc/coupling.md gives it omega dt up to 1.7).
POSITION_UPDATES = ("midpoint", "BDF2")
POSITION_FACTORS = [0.5, 0.7, 0.85, 1.0, 1.2, 1.4, 2.0, 2.8, 4.0, 5.6, 8.0, 11.3, 16.0]


def predicted_limit(h, c_kpa, thickness):
    return LAW_CONSTANT * (RHO * h ** 3 / (c_kpa * 1e4 * thickness)) ** 0.5


def spacing(refinements):
    return 1 / (2 ** refinements * 2)


def neo_hookean(c_kpa):
    return f"""    set Material ids = 0
    subsection Material 0
      set Law             = neo-Hookean
      set Shear modulus c = {c_kpa}
    end
"""


# The leaflets' law with the fibres along x: stretched around the ring, they stiffen its top and
# bottom arcs (where the ring runs along x) exponentially, and leave the sides (radial fibres) soft.
DRIESSEN_X_FIBRES = """    set Material ids = 0
    subsection Material 0
      set Law           = Driessen
      set Parameter set = fresh
    end
    subsection Fibres
      set Source               = constant
      set Mean fibre direction = 1, 0, 0
      set In-layer normal      = 0, 1, 0
    end
"""


def scene(tag, refinements, material, thickness, mu, dt, prestretch=0.04, steps=STEPS, position_update="midpoint",
          kernel="IB_3", points="quadrature"):
    # A radial prestretch and two plane waves of 1e-4 cm across the grid-scale wavelengths.
    displacement = (f"{prestretch:g}*(x-0.5) + 1e-4*sin(101*x+37*y); "
                    f"{prestretch:g}*(y-0.5) + 1e-4*sin(173*x-211*y)")
    no_slip = "".join(f"    subsection Boundary {b}\n      set Type = no-slip\n    end\n" for b in range(4))
    return f"""subsection Scene
  set Dimension        = 2
  set Effects          = fluid, structure, coupling
  set Output directory = {WORK / tag}
  set Description      = thin prestretched ring: explicit step limit
end
subsection Time stepping
  set Mode      = unsteady
  set Time step = {dt:.6g}
  set End time  = {steps * dt:.6g}
end
subsection Output
  set Field output interval = 0
  set Progress interval     = 100
end
subsection Fluid
  set Density   = {RHO}
  set Viscosity = {mu}
  set Grad-div stabilization = 10
  subsection Mesh
    set Generator           = hyper_cube
    set Generator arguments = 0 : 1 : true
    set Global refinements  = {refinements}
  end
  subsection Boundary conditions
    set Boundary ids = 0, 1, 2, 3
{no_slip}  end
end
subsection Structure
  set Parts = ring
  subsection Part ring
    set Element = Q1
    subsection Mesh
      set Generator           = hyper_shell
      set Generator arguments = 0.5, 0.5 : {RADIUS} : {RADIUS + thickness} : 256 : true
      set Global refinements  = 0
    end
    set Initial displacement = {displacement}
{material}  end
end
subsection Coupling
  set Max displacement per step = 0.5
{"  set Position update = " + position_update + chr(10) if position_update != "midpoint" else ""}  subsection Part ring
    set Kernel = {kernel}
{"    set Coupling points = " + points + chr(10) if points != "quadrature" else ""}  end
end
"""


def run_ring(tag, text):
    """Runs the ring scene @p text in WORK/tag (unless --reuse finds it run) and returns its summary,
    its total energy per step (the ring's elastic energy plus the fluid's kinetic energy) and its
    timeseries rows."""
    prm, summary_file = WORK / f"{tag}.prm", WORK / tag / "summary.json"
    if not ("--reuse" in sys.argv and prm.exists() and prm.read_text() == text and summary_file.exists()):
        prm.write_text(text)
        subprocess.run([str(VALSALVA), str(prm)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    summary = json.loads(summary_file.read_text()) if summary_file.exists() else {"status": "no summary"}
    series = WORK / tag / "timeseries.csv"
    rows = list(csv.DictReader(open(series))) if series.exists() else []
    energies = [float(r["ring_elastic_energy"]) + float(r["kinetic_energy"]) for r in rows]
    return summary, energies, rows


def verdict(row, summary, energies):
    """Adds the run's steps, energy growth, stability and wall time to @p row."""
    row["steps"] = len(energies)
    row["growth"] = max(energies) / energies[0] if energies else float("nan")
    row["stable"] = summary["status"] == "completed" and row["growth"] < ENERGY_GROWTH
    row["why"] = ("" if row["stable"] else
                  f"energy x {row['growth']:.3g}" if summary["status"] == "completed" else
                  summary.get("error", summary["status"]).strip().splitlines()[0][:90])
    row["wall"] = summary.get("wall_time", 0)
    return row


def run(case, factor, update="midpoint", kernel="IB_3", points="quadrature"):
    """One neo-Hookean ring run at dt = factor dt_max."""
    refinements, c_kpa, thickness, mu = case
    h = spacing(refinements)
    dt = factor * predicted_limit(h, c_kpa, thickness)
    tag = (f"r{refinements}_c{c_kpa:g}_t{thickness:g}_mu{mu:g}_f{factor:g}" + ("" if update == "midpoint" else f"_{update}")
           + ("" if kernel == "IB_3" else f"_{kernel}") + ("" if points == "quadrature" else f"_{points}"))
    summary, energies, _ = run_ring(tag, scene(tag, refinements, neo_hookean(c_kpa), thickness, mu, dt,
                                               position_update=update, kernel=kernel, points=points))
    row = dict(case=case, update=update, kernel=kernel, points=points, h=h, c=c_kpa, t=thickness, mu=mu,
               factor=factor, dt=dt, limit=predicted_limit(h, c_kpa, thickness))
    return verdict(row, summary, energies)


def bracket(rows):
    """(largest stable f, smallest unstable f) of @p rows, '-' where there is none."""
    stable = [r["factor"] for r in rows if r["stable"]]
    unstable = [r["factor"] for r in rows if not r["stable"]]
    return (f"{max(stable):g}" if stable else "-", f"{min(unstable):g}" if unstable else "-")


def main_position_update():
    """The inviscid neo-Hookean cases with both position updates: doc/explicit-step-limit-bdf2.md."""
    WORK.mkdir(parents=True, exist_ok=True)
    cases = [case for case in CASES if case[3] < 0.1]
    jobs = [(case, f, update) for case in cases for update in POSITION_UPDATES for f in POSITION_FACTORS]
    with ThreadPoolExecutor(max_workers=2) as pool:
        rows = list(pool.map(lambda job: run(*job), jobs))
    wall = {u: sum(r["wall"] for r in rows if r["update"] == u) for u in POSITION_UPDATES}
    lines = ["# The explicit coupling's step limit for a thin wall: BDF2 positions", "",
             "`bench/explicit_step_limit.py --position-update BDF2` (two runs at a time, " + ("--reuse: unchanged runs "
             "read from an earlier invocation, " if "--reuse" in sys.argv else "") + "the runs' wall times "
             + ", ".join(f"{u} {wall[u]:.0f} s" for u in POSITION_UPDATES) + "; machine of doc/performance.md). "
             "The thin rings of [explicit-step-limit.md](explicit-step-limit.md) in nearly inviscid fluid (mu 1 cP), "
             f"{STEPS} steps at dt = f dt_max with dt_max = {LAW_CONSTANT} sqrt(rho h^3 / (c t)), with the parts moved "
             "by the midpoint rule (the law was fitted to it) and by BDF2 positions (`Coupling/Position update`, "
             "doc/coupling.md). Unstable: the total energy rises above "
             f"{ENERGY_GROWTH} times its initial value or the run stops.", "",
             "| h | c (kPa) | t (cm) | midpoint: largest stable f | midpoint: smallest unstable f | "
             "BDF2: largest stable f | BDF2: smallest unstable f |", "|---|---|---|---|---|---|---|"]
    for case in cases:
        brackets = [bracket([r for r in rows if r["case"] == case and r["update"] == u]) for u in POSITION_UPDATES]
        lines.append(f"| 1/{round(1 / spacing(case[0]))} | {case[1]:g} | {case[2]:g} | "
                     + " | ".join(f"{a} | {b}" for a, b in brackets) + " |")
    lines += ["", "Every run:", "", "| h | c (kPa) | t (cm) | position update | f | dt (s) | steps run | "
              "max energy / initial | verdict | wall time (s) |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        refinements, c_kpa, thickness, _ = r["case"]
        lines.append(f"| 1/{round(1 / spacing(refinements))} | {c_kpa:g} | {thickness:g} | {r['update']} | "
                     f"{r['factor']:g} | {r['dt']:.3g} | {r['steps']} | {r['growth']:.3g} | "
                     f"{'stable' if r['stable'] else 'unstable: ' + r['why']} | {r['wall']:.0f} |")
    (ROOT / "doc" / "explicit-step-limit-bdf2.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


# --kernels: the ring of h = 1/32 (and 1/16 for the leaflets' IB_6) with the kernels and coupling points
# the scenes use: (kernel, coupling points); the wall's IB_3 at Gauss points first, the leaflets'
# IB_6 at nodes last.
KERNEL_VARIANTS = [("IB_3", "quadrature"), ("IB_4", "quadrature"), ("IB_6", "quadrature"), ("IB_3", "nodes"),
                   ("IB_6", "nodes")]
KERNEL_CASES = [(4, 0.3, 0.01, 0.01), (3, 0.3, 0.01, 0.01)]
KERNEL_FACTORS = POSITION_FACTORS + [22.6, 32.0]


def main_kernels():
    """The inviscid ring with each kernel and coupling points, both position updates:
    doc/explicit-step-limit-kernels.md."""
    WORK.mkdir(parents=True, exist_ok=True)
    variants = [(case, kernel, points) for case in KERNEL_CASES for kernel, points in KERNEL_VARIANTS
                if case == KERNEL_CASES[0] or kernel == "IB_6"]
    jobs = [(case, f, update, kernel, points) for case, kernel, points in variants
            for update in POSITION_UPDATES for f in KERNEL_FACTORS]
    with ThreadPoolExecutor(max_workers=2) as pool:
        rows = list(pool.map(lambda job: run(*job), jobs))
    lines = ["# The explicit coupling's step limit for a thin wall: kernels and coupling points", "",
             "`bench/explicit_step_limit.py --kernels` (two runs at a time, " + ("--reuse: unchanged runs read from an "
             "earlier invocation, " if "--reuse" in sys.argv else "") + f"the runs' wall times {sum(r['wall'] for r in rows):.0f} s "
             "in all; machine of doc/performance.md). The thin neo-Hookean ring of "
             "[explicit-step-limit.md](explicit-step-limit.md) (c 0.3 kPa, t 0.01 cm, mu 1 cP), "
             f"{STEPS} steps at dt = f dt_max with dt_max = {LAW_CONSTANT} sqrt(rho h^3 / (c t)), the law fitted to the wall's "
             "IB_3 at Gauss points, here with the other kernels and with the ring coupled at its nodes (`Coupling points = "
             "nodes`, the 3D leaflets' IB_6 at nodes), by both position updates. Unstable: the total energy rises above "
             f"{ENERGY_GROWTH} times its initial value or the run stops.", "",
             "| h | kernel | coupling points | midpoint: largest stable f | midpoint: smallest unstable f | "
             "BDF2: largest stable f | BDF2: smallest unstable f |", "|---|---|---|---|---|---|---|"]
    for case, kernel, points in variants:
        brackets = [bracket([r for r in rows if r["case"] == case and r["kernel"] == kernel and r["points"] == points
                             and r["update"] == u]) for u in POSITION_UPDATES]
        lines.append(f"| 1/{round(1 / spacing(case[0]))} | {kernel} | {points} | "
                     + " | ".join(f"{lo} | {hi}" for lo, hi in brackets) + " |")
    lines += ["", "Every run:", "", "| h | kernel | coupling points | position update | f | dt (s) | steps run | "
              "max energy / initial | verdict | wall time (s) |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| 1/{round(1 / r['h'])} | {r['kernel']} | {r['points']} | {r['update']} | {r['factor']:g} | "
                     f"{r['dt']:.3g} | {r['steps']} | {r['growth']:.3g} | "
                     f"{'stable' if r['stable'] else 'unstable: ' + r['why']} | {r['wall']:.0f} |")
    (ROOT / "doc" / "explicit-step-limit-kernels.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


def fibre_limits(case):
    """valsalva's two estimates for the fibre ring of @p case: at rest (its log line) and at the
    prestretch (the ring_step_limit column at the start), from one short run."""
    refinements, prestretch = case
    tag = f"fibres_r{refinements}_s{prestretch:g}_probe"
    text = scene(tag, refinements, DRIESSEN_X_FIBRES, FIBRE_THICKNESS, 0.01, 1e-7, prestretch, steps=1)
    (WORK / f"{tag}.prm").write_text(text)
    log = subprocess.run([str(VALSALVA), str(WORK / f"{tag}.prm")], capture_output=True, text=True).stdout
    at_rest = float(re.search(r"thin-wall step limit about ([0-9.e+-]+) s", log).group(1))
    modulus = float(re.search(r"c = ([0-9.e+-]+) kPa", log).group(1))
    rows = list(csv.DictReader(open(WORK / tag / "timeseries.csv")))
    return at_rest, modulus, float(rows[0]["ring_step_limit"])


def run_fibres(job):
    case, factor, limits = job
    refinements, prestretch = case
    at_rest, _, loaded = limits
    dt = factor * loaded
    tag = f"fibres_r{refinements}_s{prestretch:g}_f{factor:g}"
    summary, energies, rows = run_ring(tag, scene(tag, refinements, DRIESSEN_X_FIBRES, FIBRE_THICKNESS, 0.01, dt, prestretch))
    row = dict(case=case, factor=factor, dt=dt, rest_factor=dt / at_rest,
               final_limit=float(rows[-1]["ring_step_limit"]) if rows else float("nan"))
    return verdict(row, summary, energies)


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    jobs = [(case, f) for case in CASES for f in (FACTORS if case[3] < 0.1 else VISCOUS_FACTORS)]
    limits = {case: fibre_limits(case) for case in FIBRE_CASES}
    fibre_jobs = [(case, f, limits[case]) for case in FIBRE_CASES
                  for f in sorted(set(FACTORS + [round(limits[case][0] / limits[case][2], 2)]))]
    with ThreadPoolExecutor(max_workers=2) as pool:
        rows = list(pool.map(lambda job: run(*job), jobs))
        fibre_rows = list(pool.map(run_fibres, fibre_jobs))
    lines = ["# The explicit coupling's step limit for a thin wall", "",
             "`bench/explicit_step_limit.py` (two runs at a time, " + ("--reuse: unchanged runs read from an earlier "
             "invocation, " if "--reuse" in sys.argv else "") + f"the runs' wall times {sum(r['wall'] for r in rows):.0f} s "
             "in all; machine of doc/performance.md). A thin neo-Hookean ring (Q1, 256 x 1 cells, "
             f"radius {RADIUS} cm, thickness t, modulus c, IB_3 at Gauss points), prestretched 4 % "
             f"in a closed unit box (rho {RHO}, viscosity mu), {STEPS} steps at dt = f dt_max with dt_max = "
             f"{LAW_CONSTANT} sqrt(rho h^3 / (c t)), the law fitted to the 3D demo's wall. Unstable: the total energy "
             f"rises above {ENERGY_GROWTH} times its initial value (the box is closed and undriven, so it can only "
             "fall) or the run stops.", "",
             "| h | c (kPa) | t (cm) | mu (P) | dt_max by the law (s) | f | dt (s) | steps run | max energy / initial | verdict | wall time (s) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| 1/{round(1 / r['h'])} | {r['c']:g} | {r['t']:g} | {r['mu']:g} | {r['limit']:.3g} | {r['factor']:g} | {r['dt']:.3g} | {r['steps']} | "
                     f"{r['growth']:.3g} | {'stable' if r['stable'] else 'unstable: ' + r['why']} | {r['wall']:.0f} |")
    lines += ["", "The bracket of the limit for each case, in units of the law's dt_max:", "",
              "| h | c (kPa) | t (cm) | mu (P) | nu dt_max / h^2 | largest stable f | smallest unstable f |",
              "|---|---|---|---|---|---|---|"]
    for case in CASES:
        mine = [r for r in rows if r["case"] == case]
        stable = [r["factor"] for r in mine if r["stable"]]
        unstable = [r["factor"] for r in mine if not r["stable"]]
        h = spacing(case[0])
        lines.append(f"| 1/{round(1 / h)} | {case[1]:g} | {case[2]:g} | {case[3]:g} | "
                     f"{case[3] / RHO * predicted_limit(h, case[1], case[2]) / h ** 2:.2g} | {max(stable) if stable else '-'} | "
                     f"{min(unstable) if unstable else '-'} |")
    lines += ["", "Where the law comes from, and the 3D runs it was fitted to (limit between 0.74 and 0.91 of dt_max): "
              "doc/performance.md, \"The wall's step limit\". `valsalva` prints dt_max in its log and in `--dry-run` for "
              "every part thinner than its kernel's support (t = 2 V / S from the part's volume and surface), warns when "
              "dt is above 0.7 of it (tests/coupling/thin_wall_step_limit), and re-estimates it as the parts deform.",
              "", "The law is for inertia-dominated grid-scale modes: it was checked up to nu dt_max / h^2 = 0.01. "
              "With mu = 0.2 P (the ring benchmarks' fluid; nu dt_max / h^2 = 0.11-0.16) viscosity damps those modes: "
              "every run up to 8 times dt_max was stable. `valsalva` does not estimate the limit above 0.02 and says so."]
    lines += ["", "## A ring of the leaflets' law, stiffened by its fibres", "",
              f"The same ring (h = 1/32, t = {FIBRE_THICKNESS} cm, mu 1 cP) of the Driessen law with the fresh set and "
              "constant fibres along x, prestretched radially by s: around the top and bottom of the ring its fibres are "
              "stretched and stiffen exponentially; at its sides they are radial and slack. `valsalva` takes for c the "
              "equivalent stretch modulus (structure::equivalent_stretch_modulus, tests/structure/stretch_modulus) "
              "averaged over patches of the node spacing h, where the ring is stiffest: at rest it is the matrix's, and "
              "the run re-estimates it every 10 steps (the ring_step_limit column). Here f is dt over the estimate at the prestretched start; f at rest is dt "
              "over the estimate at rest (what the log's first line gives):", "",
              "| s | c at rest (kPa) | dt_max at rest (s) | dt_max prestretched (s) | f | f at rest | dt (s) | steps run | "
              "max energy / initial | dt_max at the end (s) | verdict |",
              "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in fibre_rows:
        at_rest, modulus, loaded = limits[r["case"]]
        lines.append(f"| {r['case'][1]:g} | {modulus:g} | {at_rest:.3g} | {loaded:.3g} | {r['factor']:g} | "
                     f"{r['rest_factor']:.2f} | {r['dt']:.3g} | {r['steps']} | {r['growth']:.3g} | {r['final_limit']:.3g} | "
                     f"{'stable' if r['stable'] else 'unstable: ' + r['why']} |")
    lines += ["", "| s | largest stable f | smallest unstable f | the two in units of dt_max at rest |", "|---|---|---|---|"]
    for case in FIBRE_CASES:
        mine = [r for r in fibre_rows if r["case"] == case]
        stable = [r for r in mine if r["stable"]]
        unstable = [r for r in mine if not r["stable"]]
        largest = max(stable, key=lambda r: r["factor"]) if stable else None
        smallest = min(unstable, key=lambda r: r["factor"]) if unstable else None
        at_rest = "-".join("-" if r is None else f"{r['rest_factor']:.2f}" for r in (largest, smallest))
        lines.append(f"| {case[1]:g} | {largest['factor'] if largest else '-'} | "
                     f"{smallest['factor'] if smallest else '-'} | {at_rest} |")
    (ROOT / "doc" / "explicit-step-limit.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    if "--kernels" in sys.argv:
        main_kernels()
    elif option_value("--position-update", ("BDF2",)):
        main_position_update()
    else:
        main()
