#!/usr/bin/python3
"""Accuracy against cost of the coupling's points: Gauss points per element (Coupling points =
quadrature, the default) against the FE nodes (Coupling points = nodes), in one invocation.

1. The 2D valve (prm/valve_2d.prm, 0.2 cm grid) from t = 0 to 0.3 s (closed under the diastolic
   load, opening, early systole), with the scene's leaflet mesh (7 Q2 cells along each leaflet:
   nodes about one Eulerian spacing apart) and with twice as many cells along (half a spacing),
   each with both kinds of points: forward and leak volume, peak flow, peak leaflet
   displacement, wall time. The reference is quadrature on the refined leaflet mesh.
2. The first 3 steps of the 3D demo (prm/aortic_root_demo.prm, 2 ranks) with the leaflets' points at
   quadrature points and at nodes (the shipped scene) (the wall keeps its Gauss points: its Q1 nodes are up to 1.3
   spacings apart): points, max fluid speed after each step, time by phase.

Writes doc/nodal-coupling.md. Two 2D runs at a time (one core each), then the 3D runs.

    bench/nodal_coupling.py [--reuse]   (from the repository root, after scripts/setup)
"""
import csv
import json
import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench" / "scenes"))
from valve_2d_scene import EFFECTIVE_DEPTH, valve_2d_scene  # noqa: E402
sys.path.insert(0, str(ROOT / "bench"))
from study_tools import check_options, demo_scene_as_benched, executable, flow_volumes  # noqa: E402
if __name__ == "__main__":
    check_options(__doc__, flags=("--reuse",))

VALSALVA = executable("valsalva")
WORK = ROOT / "output" / "bench_nodal_coupling"
END = 0.3
RUNS_2D = [  # tag, coupling points, leaflet refinement
    ("quadrature, scene mesh", "quadrature", 1),
    ("nodes, scene mesh", "nodes", 1),
    ("quadrature, 2x mesh", "quadrature", 2),
    ("nodes, 2x mesh", "nodes", 2),
]
REFERENCE = "quadrature, 2x mesh"


def slug(tag):
    return re.sub(r"[^a-z0-9]+", "_", tag)


def execute(prm_text, tag, command):
    """Runs @p command on the scene @p prm_text (unless --reuse finds the same scene done)."""
    prm = WORK / f"{slug(tag)}.prm"
    summary_file = WORK / slug(tag) / "summary.json"
    if not ("--reuse" in sys.argv and prm.exists() and prm.read_text() == prm_text and summary_file.exists()):
        prm.write_text(prm_text)
        log = open(WORK / f"{slug(tag)}.log", "w")
        subprocess.run(command + [str(prm)], cwd=ROOT, stdout=log, stderr=subprocess.STDOUT,
                       env=dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1"))
    summary = json.loads(summary_file.read_text()) if summary_file.exists() else {"status": "missing"}
    log_text = (WORK / f"{slug(tag)}.log").read_text() if (WORK / f"{slug(tag)}.log").exists() else ""
    return summary, log_text


def points_of(log_text):
    """Lagrangian points per part and the largest node gap, from the run's log."""
    parts = {}
    for m in re.finditer(r"Coupled part (\S+): (\d+) Lagrangian points([^\n]*)", log_text):
        gap = re.search(r"largest node gap ([0-9.]+)", m.group(3))
        parts[m.group(1)] = (int(m.group(2)), gap.group(1) if gap else None)
    return parts


def run_2d(job):
    tag, points, refinement = job
    text = valve_2d_scene(end_time=END, output=str(WORK / slug(tag)), output_interval=0, coupling_points=points,
                          leaflet_refinement=refinement, description=f"nodal coupling bench: {tag}",
                          position_update="midpoint")
    summary, log_text = execute(text, tag, [str(VALSALVA)])
    row = dict(tag=tag, status=summary["status"], wall=summary.get("wall_time", 0), parts=points_of(log_text))
    if summary["status"] != "completed":
        row["error"] = summary.get("error", "no summary").strip()[:200]
        return row
    rows = list(csv.DictReader(open(WORK / slug(tag) / "timeseries.csv")))
    t = [float(r["time"]) for r in rows]
    q = [EFFECTIVE_DEPTH * float(r["Q_in"]) for r in rows]
    forward, backward = flow_volumes(t, q)
    row.update(forward=forward, backward=backward, peak_flow=max(q),
               displacement=max(float(r["leaflet-upper_max_displacement"]) for r in rows))
    return row


def demo_3d(points):
    text = demo_scene_as_benched()
    tag = f"3D demo, leaflets at {points}"
    text = text.replace("output/aortic_root_demo", str(WORK / slug(tag)))
    text, n = re.subn(r"set End time   = [0-9.]+", "set End time   = 0.0506", text)  # 3 steps from 0.05 s
    assert n == 1 and "set Start time = 0.05\n" in text, "the demo's time stepping changed: update this bench"
    # The leaflets' coupling entry, whichever of the two the shipped demo has.
    rule = "    set Coupling points = nodes\n" if points == "nodes" else "    set Minimum points = 0\n"
    text, n = re.subn(r"(subsection Part leaflet-\d\n\s*set Kernel\s*= IB_6\n)\s*set (Minimum points = 0|Coupling points = nodes)\n",
                      lambda m: m.group(1) + rule, text)
    assert n == 3, "the demo's Coupling section changed: update this bench"
    summary, log_text = execute(text, tag, ["mpirun", "-np", "2", str(VALSALVA)])
    row = dict(tag=tag, status=summary["status"], wall=summary.get("wall_time", 0), parts=points_of(log_text),
               phases=summary.get("wall_time_by_phase", {}))
    if summary["status"] == "completed":
        rows = list(csv.DictReader(open(WORK / slug(tag) / "timeseries.csv")))
        row["max_u"] = [float(r["max_velocity"]) for r in rows[1:]]
    return row


def relative(value, reference):
    return f"{value:.3g} ({100 * (value - reference) / reference:+.0f} %)" if reference else f"{value:.3g}"


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    with ThreadPoolExecutor(2) as pool:
        rows = list(pool.map(run_2d, RUNS_2D))
    demo = [demo_3d("quadrature"), demo_3d("nodes")]

    lines = ["# Coupling points: Gauss points against FE nodes", "",
             "`bench/nodal_coupling.py` (one invocation; machine of doc/performance.md). `Coupling/Part NAME/Coupling "
             "points = nodes` couples a part at its FE nodes: the nodal forces are spread and the nodes move with the "
             "kernel-interpolated velocity (doc/coupling.md). The default puts Gauss points on each element, "
             "`ceil(2 h_max / dx)` per direction (at least degree + 1).", "",
             f"## The 2D valve, 0.2 cm grid, t = 0 to {END} s", "",
             f"`prm/valve_2d.prm` (grad-div 10, IB_4, dt 2.5e-5 s), one core per run, two runs at a time. "
             f"Reference: {REFERENCE}; differences from it in brackets. Volumes are 2D volumes times D_eff (ml).", "",
             "| leaflet points, leaflet mesh | points per leaflet | largest node gap (spacings) | wall time (s) | "
             "forward volume (ml) | leak volume (ml) | peak flow (ml/s) | peak leaflet displacement (cm) |",
             "|---|---|---|---|---|---|---|---|"]
    reference = next((r for r in rows if r["tag"] == REFERENCE and r["status"] == "completed"), None)
    for r in rows:
        n, gap = r["parts"].get("leaflet-upper", (0, None))
        if r["status"] != "completed":
            lines.append(f"| {r['tag']} | {n} | {gap or '-'} | {r['wall']:.0f} | failed: {r.get('error', '')} | | | |")
            continue
        ref = reference or r
        lines.append(f"| {r['tag']} | {n} | {gap or '-'} | {r['wall']:.0f} | {relative(r['forward'], ref['forward'])} | "
                     f"{relative(r['backward'], ref['backward'])} | {relative(r['peak_flow'], ref['peak_flow'])} | "
                     f"{relative(r['displacement'], ref['displacement'])} |")
    lines += ["", "## The 3D demo, 3 steps on 2 ranks", "",
              "The first 3 steps of `prm/aortic_root_demo.prm` with the three leaflets at Gauss points (`Minimum points = 0`) and at their nodes "
              "(`Coupling points = nodes`, as shipped). "
              "Max |u| after each step; time by phase from summary.json (s).", "",
              "| run | points (wall + leaflets) | max \\|u\\| (cm/s) | fluid solve | points + search | interpolation | "
              "spreading | forces | total wall time |", "|---|---|---|---|---|---|---|---|---|"]
    for r in demo:
        if r["status"] != "completed":
            lines.append(f"| {r['tag']} | failed | | | | | | | |")
            continue
        n = sum(v[0] for v in r["parts"].values())
        p = r["phases"]
        lines.append(f"| {r['tag']} | {n} | {', '.join(f'{u:.4g}' for u in r['max_u'])} | "
                     f"{p.get('fluid solve', 0):.1f} | {p.get('coupling: points and search', 0):.1f} | "
                     f"{p.get('coupling: interpolation', 0):.1f} | {p.get('coupling: spreading', 0):.1f} | "
                     f"{p.get('coupling: forces', 0):.1f} | {r['wall']:.0f} |")
    (ROOT / "doc" / "nodal-coupling.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
