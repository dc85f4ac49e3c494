#!/usr/bin/python3
"""Accuracy against cost of the 3D aortic-root demo (prm/aortic_root_demo.prm) from t = 0.05 s
to 0.075 s: the closed valve leaking under the diastolic load, the flow turning forward and the
leaflets starting to open.

The demo's scene at three fluid grids, n x n x 2n Q2 cells on the 5.5 x 5.5 x 11 cm box
(n = 8 [the demo], 12, 16: the grids on which the inlet disc's boundary-id region, a
1.375 cm square, is made of whole faces, so that the inlet is the same), everything else as shipped (leaflets at their nodes, wall at
Gauss points), dt 2e-4, 1.25e-4 and 5e-5 s (the explicit coupling's limit for the thin wall,
0.55 sqrt(rho h^3 / (c t)) = 3.1e-4, 1.7e-4 and 1.1e-4 s, shrinks as h^(3/2): doc/performance.md,
"The wall's step limit"), one run at a time on 2 ranks. For each: the backward volume
(the leak while the valve is closed), the forward volume, the flow and the largest leaflet
displacement at the end, the peak speed, the leaflets' largest node gap in Eulerian spacings
(from the log) and the wall time. The finest grid is the reference. Writes
doc/accuracy-cost-demo-3d.md and doc/accuracy-cost-demo-3d.png.

    bench/demo_3d_accuracy.py [--reuse] [--grids 8,12,16] [--also-dt 12:5e-5] [--leaflets-with-grid]
                              [--leaflet-kernel IB_4]
                              (from the repository root, after scripts/run-demo built the model)
n = 16 takes about an hour on this machine's 2 cores.

--leaflets-with-grid refines the leaflet meshes with the grid, 12 x 8 x 2 hexahedra (split into
tetrahedra) at n = 8 [the demo's] and n/8 times as many across and up at the others, so that
their nodes keep the same gap in Eulerian spacings: each n builds its own model from
prm/model/aortic_root_ct.prm. It writes doc/accuracy-cost-demo-3d-leaflets.md/.png instead.
--leaflet-kernel K gives the leaflets the delta kernel K (IB_3, IB_4, ...) instead of IB_6, to
tell the kernel's width (6 spacings, 2 cm at n = 8) from the grid's spacing; it writes
doc/accuracy-cost-demo-3d[-leaflets]-ib-4.md/.png (for K = IB_4).
The environment variable VALSALVA_BINARY runs another build of valsalva (a copy, so that the
library can be rebuilt meanwhile).
"""
import csv
import json
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))
from study_tools import check_options, demo_scene_as_benched, executable, flow_volumes, KERNEL_NAMES, numbers, option_value, plot_differences_against_time  # noqa: E402


def grid_steps(text):
    """--also-dt's value: GRID:DT pairs, comma-separated."""
    return [(int(n), float(dt)) for n, dt in (pair.split(":") for pair in text.split(","))]


grid_steps.what = "comma-separated GRID:DT pairs such as 12:6.25e-5"
if __name__ == "__main__":
    check_options(__doc__, flags=("--reuse", "--leaflets-with-grid"),
                  values={"--grids": numbers(int), "--also-dt": grid_steps,
                          "--leaflet-kernel": KERNEL_NAMES})

VALSALVA = executable("valsalva")
LEAFLETS_WITH_GRID = "--leaflets-with-grid" in sys.argv
# --leaflet-kernel K: the leaflets' delta kernel instead of the scene's IB_6 (the wall keeps IB_3).
LEAFLET_KERNEL = option_value("--leaflet-kernel", KERNEL_NAMES)
SUFFIX = ("_leaflets" if LEAFLETS_WITH_GRID else "") + (f"_{LEAFLET_KERNEL.lower()}" if LEAFLET_KERNEL else "")
WORK = ROOT / "output" / ("bench_demo_3d_accuracy" + SUFFIX)
# The leaflet models refined with the grid, built on first use, shared by the kernel variants
# and bench/demo_3d_sealing.py.
MODEL_WORK = ROOT / "output" / "bench_demo_3d_accuracy_leaflets"
DOC = "accuracy-cost-demo-3d" + SUFFIX.replace("_", "-")
END = 0.075
# Grid n -> time step: dt shrinks with the spacing (at dt = 2e-4 s the wall's energy grows
# exponentially from t = 0.062 s at n = 12), keeping 0.075 s a whole number of steps.
# At n = 16, 1e-4 s was not stable either (the wall's energy doubled every ms from 0.062 s), at
# the law's limit: 5e-5 s is half of it (about an hour here).
TIME_STEPS = {8: 2e-4, 12: 1.25e-4, 16: 5e-5}
GRIDS = option_value("--grids", numbers(int), [8, 12, 16])
# Runs (n, dt): each grid at its own step, plus --also-dt N:DT,... (a grid at another step, to
# tell the step's share of a difference from the grid's).
RUNS = [(n, TIME_STEPS[n]) for n in GRIDS] + option_value("--also-dt", grid_steps, [])


def tag(n, dt):
    return f"n{n}" if dt == TIME_STEPS[n] else f"n{n}-dt{dt:g}"
MPI_ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")


def scene(n, dt, start=None, end=END, work=WORK, leaflets_with_grid=LEAFLETS_WITH_GRID, kernel=LEAFLET_KERNEL,
          opening=0, grading=None):
    """The demo's scene on n x n x 2n cells with step dt, from start (the demo's if None) to end,
    its output in work/<tag>; leaflets_with_grid takes the leaflets of leaflet_model(n, opening, grading)."""
    text = demo_scene_as_benched()
    text = text.replace("set Generator arguments = 8, 8, 16 :", f"set Generator arguments = {n}, {n}, {2 * n} :")
    if start is not None:
        text = re.sub(r"set Start time *=.*", f"set Start time = {start}", text)
    text = re.sub(r"set End time *=.*", f"set End time   = {end}", text)
    text = re.sub(r"set Time step *=.*", f"set Time step  = {dt}", text)
    text = re.sub(r"set Output directory *=.*", f"set Output directory = {work / tag(n, dt)}", text)
    if leaflets_with_grid:
        model = leaflet_model(n, opening, grading)
        text = re.sub(r"set Model( *)= prm/model/aortic_root_ct.prm", rf"set Model\1= {model}", text)
        text = text.replace("output/model/aortic_root_ct/", f"{model.with_suffix('')}/")
    if kernel:
        assert text.count("set Kernel         = IB_6") == 3, "the demo's three leaflets are expected to use IB_6"
        text = text.replace("set Kernel         = IB_6", f"set Kernel         = {kernel}")
    return re.sub(r"set Field output interval *=.*", "set Field output interval = 0", text)


def leaflet_cells(n):
    return f"{12 * n // 8}, {8 * n // 8}, 2"


def leaflet_model(n, opening=0, grading=None):
    """The shipped model with leaflets of n/8 times the demo's cells across and up, with
    opening > 0 meshed partly open (Leaflets/Free edge opening) and with a grading its
    Leaflets/Commissure grading instead of the shipped one."""
    name = f"model-n{n}" + (f"-open{opening:g}" if opening else "") + (f"-grading{grading:g}" if grading is not None else "")
    text = (ROOT / "prm" / "model" / "aortic_root_ct.prm").read_text()
    text = re.sub(r"set Cells( *)=.*", rf"set Cells\1= {leaflet_cells(n)}", text)
    text = re.sub(r"set Folder( *)=.*", rf"set Folder\1= {MODEL_WORK / name}", text)
    text = re.sub(r"set Pictures( *)=.*", r"set Pictures\1= false", text)
    if opening:
        text, count = re.subn(r"(\n( *)set Commissure grading *=.*)", rf"\1\n\2set Free edge opening = {opening:g}", text)
        assert count == 1, "the shipped model is expected to set Leaflets/Commissure grading once"
    if grading is not None:
        text, count = re.subn(r"set Commissure grading( *)=.*", rf"set Commissure grading\1= {grading:g}", text)
        assert count == 1, "the shipped model is expected to set Leaflets/Commissure grading once"
    MODEL_WORK.mkdir(parents=True, exist_ok=True)
    model = MODEL_WORK / f"{name}.prm"
    model.write_text(text)
    return model


def settings(text):
    """A scene's lines without its comments: --reuse keeps a run whose comments alone changed."""
    return [line for line in text.splitlines() if line.strip() and not line.lstrip().startswith("#")]


def ran_before(text, work, name):
    """Whether work/<name> holds a finished run (summary.json) of the same settings as the scene text."""
    prm = work / f"{name}.prm"
    return prm.exists() and settings(prm.read_text()) == settings(text) and (work / name / "summary.json").exists()


def run_scene(text, work, name, restart=None):
    """Runs the scene text as work/<name>.prm on 2 ranks (with --reuse, unless an earlier run of
    the same settings completed) and returns its summary, log and timeseries rows. @p restart:
    a checkpoint folder inside work/<name> to resume from (valsalva --restart) instead of
    starting at the scene's Start time."""
    prm, folder, log_file = work / f"{name}.prm", work / name, work / f"{name}.log"
    summary_file = folder / "summary.json"
    if not ("--reuse" in sys.argv and ran_before(text, work, name)):
        work.mkdir(parents=True, exist_ok=True)
        prm.write_text(text)
        command = [str(VALSALVA)] + (["--restart", str(restart)] if restart else []) + [str(prm)]
        with open(log_file, "w") as log:
            subprocess.run(["mpirun", "-np", "2"] + command, cwd=ROOT, env=MPI_ENV, stdout=log,
                           stderr=subprocess.STDOUT)
    summary = json.loads(summary_file.read_text()) if summary_file.exists() else {"status": "missing"}
    completed = summary["status"] == "completed"
    rows = list(csv.DictReader(open(folder / "timeseries.csv"))) if completed else []
    return summary, log_file.read_text() if log_file.exists() else "", rows


def run(n, dt):
    summary, log, rows = run_scene(scene(n, dt), WORK, tag(n, dt))
    row = dict(n=n, status=summary["status"], wall=summary.get("wall_time", 0), dofs=summary.get("dofs", 0),
               spacing=5.5 / n / 2, dt=dt)
    if summary["status"] != "completed":
        row["error"] = summary.get("error", "no summary").strip()[:200]
        return row
    gaps = [float(g) for g in re.findall(r"largest node gap ([0-9.]+) Eulerian", log)]
    t = [float(r["time"]) for r in rows]
    q = [float(r["Q_in"]) for r in rows]
    forward, backward = flow_volumes(t, q)
    leaflets = [k for k in rows[0] if k.startswith("leaflet-") and k.endswith("_max_displacement")]
    row.update(forward=forward, backward=backward, end_flow=q[-1], node_gap=max(gaps) if gaps else float("nan"),
               displacement=max(float(rows[-1][k]) for k in leaflets),
               peak_speed=max(float(r["max_velocity"]) for r in rows))
    return row


QUANTITIES = [("backward", "leak volume (ml)"), ("forward", "forward volume (ml)"), ("end_flow", f"flow at {END} s (ml/s)"),
              ("displacement", f"leaflet displacement at {END} s (cm)"), ("peak_speed", "peak speed (cm/s)")]


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    rows = [run(n, dt) for n, dt in RUNS]
    completed = [r for r in rows if r["status"] == "completed"]
    if not completed:
        sys.exit("bench/demo_3d_accuracy.py: no run completed; see " + str(WORK) + "/n*.log")
    reference = max(completed, key=lambda r: (r["n"], -r["dt"]))
    lines = ["# Accuracy against cost: the 3D aortic-root demo", "",
             f"`bench/demo_3d_accuracy.py`: `prm/aortic_root_demo.prm` from t = 0.05 to {END} s on n x n x 2n Q2 cells, "
             "dt 2e-4 s at n = 8, 1.25e-4 s at 12 and 5e-5 s at 16, leaflets at their nodes"
             + (f" with the {LEAFLET_KERNEL} kernel (the scene: IB_6)" if LEAFLET_KERNEL else "") + ", 2 ranks, one run at a time on the machine of doc/performance.md"
             + (" (--reuse: a run whose scene is unchanged is read from an earlier invocation)" if "--reuse" in sys.argv else
                ", all in one invocation") + f". Reference: n = {reference['n']} at dt {reference['dt']:g} s, the finest grid at its smallest step; differences from it in brackets.", "",
             "| n | Q2 node spacing (cm) | dt (s) | DoFs | largest leaflet node gap (spacings) | wall time (s) | "
             + " | ".join(label for _, label in QUANTITIES) + " |",
             "|---|---|---|---|---|---|" + "---|" * len(QUANTITIES)]
    for r in rows:
        if r["status"] != "completed":
            lines.append(f"| {r['n']} | {r['spacing']:.3f} | {r['dt']:g} | {r['dofs']} | | {r['wall']:.0f} | failed: {r.get('error', '')} |"
                         + " |" * (len(QUANTITIES) - 1))
            continue
        cells = [f"{r[k]:.3g}" if r is reference else f"{r[k]:.3g} ({100 * (r[k] - reference[k]) / abs(reference[k]):+.0f} %)"
                 for k, _ in QUANTITIES]
        lines.append(f"| {r['n']} | {r['spacing']:.3f} | {r['dt']:g} | {r['dofs']} | {r['node_gap']:.2f} | {r['wall']:.0f} | "
                     + " | ".join(cells) + " |")
    leaflets = ("The leaflet meshes are refined with the grid (" + ", ".join(
        f"{leaflet_cells(n)} hexahedra at n = {n}" for n in sorted(set(n for n, _ in RUNS))) + "; each hexahedron 6 P2 tetrahedra, "
        "coupled at their nodes), so their nodes' gap in Eulerian spacings stays about the same (the column above): "
        "this is a study of the whole discretisation." if LEAFLETS_WITH_GRID else
        "The leaflet meshes are the same at every grid (1152 P2 cells each, coupled at their nodes), so their "
        "nodes' gap grows with n (the column above): this is a study of the Eulerian grid and dt with the "
        "Lagrangian mesh fixed, and the finer grids' leak includes flow between the nodes.")
    lines += ["", leaflets + " The wall's dt at each n is below its explicit limit (doc/performance.md, \"The wall's "
              "step limit\").",
              "", f"![difference from the finest grid against wall time]({DOC}.png)", ""]
    plot_differences_against_time(completed, reference, QUANTITIES[:4], lambda r: f"n = {r['n']}" + ("" if r["dt"] == TIME_STEPS[r["n"]] else f", dt {r['dt']:g}"),
                                  ROOT / "doc" / f"{DOC}.png", "wall time (s, 2 ranks)",
                                  f"n = {reference['n']}", marker="o-")
    (ROOT / "doc" / f"{DOC}.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
