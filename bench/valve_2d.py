#!/usr/bin/python3
"""The 2D aortic valve over several cardiac cycles: hemodynamics per cycle.

Runs prm/valve_2d.prm (or reads a finished run with --reuse) and writes doc/valve-2d.md and
doc/valve-2d.png: per cycle the stroke volume, regurgitant volume, cardiac output, peak flow and
aortic pressures (from summary.json, the circulation's own cycle accounting) plus the peak
velocity and leaflet displacement (from timeseries.csv); the figure is scripts/plot-hemodynamics,
and doc/valve-2d-render.png (scripts/render flow, ParaView) shows the flow and the leaflets'
stress over the first cycle.
2D flows are per cm of depth; they are reported times the scene's effective depth
D_eff = pi r / 2 (bench/scenes/valve_2d_scene.py), i.e. as ml for a valve of the annulus area.

    bench/valve_2d.py [--reuse] [--ranks N]      (from the repository root, after scripts/setup)
"""
import csv
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench" / "scenes"))
from valve_2d_scene import EFFECTIVE_DEPTH  # noqa: E402
sys.path.insert(0, str(ROOT / "bench"))
from study_tools import check_options, closing_volume, executable, option_value  # noqa: E402
if __name__ == "__main__":
    check_options(__doc__, flags=("--reuse",), values={"--ranks": int})

OUTPUT = ROOT / "output" / "valve_2d"
CYCLE = 0.8  # s, the scene's Circulation/Cycle duration


def run(ranks):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    command = [str(executable("valsalva")), "prm/valve_2d.prm"]
    if ranks > 1:
        command = ["mpirun", "-np", str(ranks)] + command
    subprocess.run(command, cwd=ROOT, check=True, env=env)


def per_cycle_maxima(columns):
    """Peak |u| and leaflet displacement per cycle (cycle k: k CYCLE <= t < (k + 1) CYCLE)."""
    rows = list(csv.DictReader(open(OUTPUT / "timeseries.csv")))
    maxima = {}
    for r in rows:
        k = int(float(r["time"]) / CYCLE - 1e-9)
        m = maxima.setdefault(k, {c: 0.0 for c in columns})
        for c in columns:
            m[c] = max(m[c], float(r[c]))
    return maxima


def closing_volumes():
    """Per cycle, (closing volume in ml, time of reversal, time of closure): study_tools.closing_volume
    of the outlet flow, 2D values times D_eff."""
    rows = list(csv.DictReader(open(OUTPUT / "timeseries.csv")))
    volumes = {}
    for k in {int(float(r["time"]) / CYCLE - 1e-9) for r in rows}:
        cycle = [r for r in rows if k * CYCLE <= float(r["time"]) < (k + 1) * CYCLE]
        closing = closing_volume([float(r["time"]) for r in cycle], [float(r["Q_out"]) for r in cycle],
                                 [float(r["dt"]) for r in cycle])
        if closing is not None:
            volumes[k] = (closing[0] * EFFECTIVE_DEPTH, closing[1], closing[2])
    return volumes


def main():
    ranks = option_value("--ranks", int, 1)
    summary_file = OUTPUT / "summary.json"
    if "--reuse" not in sys.argv or not summary_file.exists():
        run(ranks)
    summary = json.loads(summary_file.read_text())
    subprocess.run([str(ROOT / "scripts" / "plot-hemodynamics"), str(OUTPUT), str(ROOT / "doc" / "valve-2d.png"),
                    "--flow-scale", f"{EFFECTIVE_DEPTH:.4f}"], check=True)
    outlet = summary["circulation"]["boundary_1"]["cycles"]
    closing = closing_volumes()
    maxima = per_cycle_maxima(["max_velocity", "leaflet-upper_max_displacement", "leaflet-lower_max_displacement"])
    wall = summary["wall_time"]
    r = EFFECTIVE_DEPTH
    lines = [
        "# The 2D aortic valve over cardiac cycles",
        "",
        f"`bench/valve_2d.py --ranks {summary['mpi_ranks']}`: `prm/valve_2d.prm`, {summary['steps']} steps to "
        f"t = {summary['final_time']:g} s, status {summary['status']}, wall time {wall / 60:.1f} min on "
        f"{summary['mpi_ranks']} rank(s) ({wall / max(summary['final_time'], 1e-12) * CYCLE / 60:.1f} min per cycle); "
        f"{summary['cells']} fluid cells, {summary['dofs']} DoFs.",
        "",
        f"Volumes and flows: the 2D values (per cm of depth) times D_eff = {r:.3f} cm (the scene's header); "
        "stroke volume = forward volume through the outlet, regurgitant = backward, split as ISO 5840 does into "
        "the closing volume (from the end of forward flow to the valve's closure, when the backflow has fallen "
        "below a fifth of its peak) and the leakage volume through the closed valve (the rest of the cycle's "
        "backflow; in cycle 1 it includes the start from rest, when the leaflets, meshed half open, are shut "
        "by the diastolic load).",
        "",
        "| cycle | complete | stroke volume (ml) | regurgitant (ml) | closing (ml) | leakage (ml) | net (ml) | "
        "cardiac output (l/min) | peak flow (ml/s) | aortic pressure (mmHg) | peak velocity (cm/s) | "
        "max leaflet displacement (cm) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for c in outlet:
        m = maxima.get(c["cycle"], {})
        lines.append(
            f"| {c['cycle'] + 1} | {c['complete']} | {r * c['stroke_volume_ml']:.1f} | {r * c['regurgitant_volume_ml']:.2f} | "
            + (f"{closing[c['cycle']][0]:.2f} | {r * c['regurgitant_volume_ml'] - closing[c['cycle']][0]:.2f} | "
               if c["cycle"] in closing else "- | - | ") +
            f"{r * c['net_volume_ml']:.1f} | {r * c['cardiac_output_l_per_min']:.2f} | {r * c['peak_flow_ml_per_s']:.0f} | "
            f"{c['diastolic_pressure_mmHg']:.0f}-{c['systolic_pressure_mmHg']:.0f} | {m.get('max_velocity', 0):.0f} | "
            f"{max(m.get('leaflet-upper_max_displacement', 0), m.get('leaflet-lower_max_displacement', 0)):.2f} |")
    complete = [c for c in outlet if c["complete"] == "yes"]
    if len(complete) >= 2:
        a, b = complete[-2]["net_volume_ml"], complete[-1]["net_volume_ml"]
        lines += ["", f"Net stroke volume change between the last two complete cycles: {100 * abs(b - a) / abs(b):.1f} %."]
    lines += ["", "![pressures, flows and leaflet displacement](valve-2d.png)", ""]
    # The first cycle: end-diastole, opening, peak systole, closure, diastole.
    render_times = ["0", "0.08", "0.2", "0.36", "0.6"]
    subprocess.run([str(ROOT / "scripts" / "render"), "flow", str(OUTPUT), "--times"] + render_times +
                   ["--title", "2D valve, first cycle: flow speed and leaflet stress",
                    "--out", str(ROOT / "doc" / "valve-2d-render.png")], check=True)
    lines += ["The first cycle in ParaView (`scripts/render flow output/valve_2d --times "
              + " ".join(render_times) + "`): the fluid's speed with the leaflets (white), and the "
              "leaflets alone coloured by von Mises stress.", "",
              "![flow and leaflet stress over the first cycle](valve-2d-render.png)", ""]
    (ROOT / "doc" / "valve-2d.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
