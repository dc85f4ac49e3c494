#!/usr/bin/python3
"""How the 2D valve's leaflet design decides whether it seals: the designs tried for
prm/valve_2d.prm, each run for the first 0.5 s of the cycle (closure under the diastolic load,
opening, systole, closure, early diastole) and tabulated in doc/valve-2d-designs.md.

    bench/valve_2d_designs.py [--reuse] [--jobs N]   (from the repository root, after scripts/setup)

Per design: the forward volume, the mean backflow through the closed valve during the first
closure (0.02-0.05 s) and after the systolic one (0.36-0.46 s), the peak |u| and the status.
Volumes and flows are 2D values times D_eff (ml, ml/s). --reuse keeps a finished run whose scene
has the same entries (comments aside). About 7 minutes per design on one core.
"""
import csv
import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
from study_tools import check_options, executable, option_value  # noqa: E402 (bench/ is on the path: the script's folder)
if __name__ == "__main__":
    check_options(__doc__, flags=("--reuse",), values={"--jobs": int})
sys.path.insert(0, str(ROOT / "bench" / "scenes"))
from valve_2d_scene import EFFECTIVE_DEPTH, valve_2d_scene  # noqa: E402

VALSALVA = executable("valsalva")
WORK = ROOT / "output" / "bench_valve_2d_designs"
END = 0.5
DESIGNS = [  # tag, what, valve_2d_scene arguments
    ("closed-gap", "meshed closed, tips 0.2 cm apart, 0.1 cm thick (the scene before)",
     dict(open_degrees=0, tip_y=0.1, thickness=0.1)),
    ("open-0.1", "meshed 25 degrees open, tips touching when closed, 0.1 cm thick",
     dict(tip_y=0.05, thickness=0.1)),
    ("open-0.1-overlap", "the same, tips overlapping by 0.2 cm when closed",
     dict(tip_y=-0.1, thickness=0.1)),
    ("open-0.15-c200", "meshed open, 0.15 cm thick, c = 200 kPa",
     dict(tip_y=0.1, thickness=0.15, leaflet_modulus=200)),
    ("open-0.2-gap", "meshed open, 0.2 cm thick, tip corners 0.05 cm from the axis when closed",
     dict(tip_y=0.1)),
    ("open-0.2", "meshed open, 0.2 cm thick, tips touching when closed", dict()),
    ("open-0.2-overlap", "the same, tips overlapping by 0.1 cm when closed", dict(tip_y=0.0)),
]


def entries(text):
    """A scene's entries without comments and output folder: what decides a run's result."""
    return [line for line in text.splitlines()
            if line.strip() and not line.lstrip().startswith("#") and "Output directory" not in line and "Description" not in line]


def run_scene(work, tag, text):
    """Runs the scene @p text (whose output folder is work/tag) unless --reuse finds a finished
    run of the same entries; returns its summary and timeseries rows."""
    scene, summary = work / f"{tag}.prm", work / tag / "summary.json"
    reusable = (scene.exists() and entries(scene.read_text()) == entries(text) and summary.exists()
                and json.loads(summary.read_text())["status"] != "running")
    if "--reuse" not in sys.argv or not reusable:
        scene.write_text(text)
        subprocess.run([str(VALSALVA), str(scene)], cwd=ROOT, stdout=subprocess.DEVNULL)
    return json.loads(summary.read_text()), list(csv.DictReader(open(work / tag / "timeseries.csv")))


def run(design):
    tag, _, arguments = design
    # The designs were compared with elastic leaflets, before the viscosity (valve_2d_ringing.py)
    # and the grad-div 100 of the scene (valve_2d_sealing.py).
    arguments = {"leaflet_viscosity": 0, "tip_y": 0.05, "grad_div": 1, **arguments}
    text = valve_2d_scene(end_time=END, output=str(WORK / tag), output_interval=400,
                          description=f"valve 2D design: {tag}", position_update="midpoint", **arguments)
    return (tag, *run_scene(WORK, tag, text))


def run_all(work, run, runs):
    """Makes @p work and runs @p run on each of @p runs, --jobs N at a time (default 1); returns
    the results in order."""
    work.mkdir(parents=True, exist_ok=True)
    jobs = option_value("--jobs", int, 1)
    with ThreadPoolExecutor(jobs) as pool:
        return list(pool.map(run, runs))


def status_text(summary, rows):
    """A run's status for a table: 'completed', or the status and the time it stopped at."""
    status = summary["status"]
    if status != "completed":
        status += f" at t = {float(rows[-1]['time']):.3f} s"
    return status


def mean_backflow(rows, start, end):
    """Mean of -Q_out over [start, end) times D_eff (ml/s), or None when the run ended before."""
    window = [r for r in rows if start <= float(r["time"]) < end]
    if not window or float(rows[-1]["time"]) < end - 1e-9:
        return None
    return -sum(float(r["Q_out"]) * float(r["dt"]) for r in window) / sum(float(r["dt"]) for r in window) * EFFECTIVE_DEPTH


def main():
    results = run_all(WORK, run, DESIGNS)
    what = {tag: text for tag, text, _ in DESIGNS}
    lines = ["# The 2D valve: which leaflet design seals", "",
             f"`bench/valve_2d_designs.py`: `prm/valve_2d.prm`'s scene with other leaflets, t = 0 to {END} s (dt 2.5e-5 s, "
             "cells of 0.2 cm, IB_4, c = 100 kPa unless given), one core per run. Backflow is the mean of -Q through the "
             "closed valve (ml/s, 2D values times D_eff): at the first closure (under the full diastolic load from t = 0) "
             "and after the systolic closure. Forward volume in ml.", "",
             "| design | status | forward volume (ml) | backflow 0.02-0.05 s (ml/s) | backflow 0.36-0.46 s (ml/s) | peak fluid speed (cm/s) | wall time (s) |",
             "|---|---|---|---|---|---|---|"]
    for tag, summary, rows in results:
        forward = sum(max(0.0, float(r["Q_out"])) * float(r["dt"]) for r in rows) * EFFECTIVE_DEPTH
        status = status_text(summary, rows)
        cells = [mean_backflow(rows, 0.02, 0.05), mean_backflow(rows, 0.36, 0.46)]
        lines.append(f"| {what[tag]} | {status} | {forward:.1f} | "
                     + " | ".join("-" if c is None else f"{c:.1f}" for c in cells)
                     + f" | {max(float(r['max_velocity']) for r in rows):.0f} | {summary.get('wall_time', 0):.0f} |")
    (ROOT / "doc" / "valve-2d-designs.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
