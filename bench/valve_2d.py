#!/usr/bin/python3
"""The 2D aortic valve over several cardiac cycles: hemodynamics per cycle.

Runs prm/valve_2d.prm (or reads a finished run with --reuse) and writes doc/valve-2d.md and
doc/valve-2d.png: P_LV, the aortic pressure and the flow through the valve against time, and per
cycle the stroke volume, regurgitant volume, cardiac output, peak velocity and the aortic
pressure range. 2D flows are per cm of depth; they are reported times the scene's effective
depth D_eff = pi r / 2 (bench/scenes/valve_2d_scene.py), i.e. as ml for a valve of the annulus
area.

    bench/valve_2d.py [--reuse] [--ranks N]      (from the repository root, after scripts/setup)
"""
import csv
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench" / "scenes"))
from valve_2d_scene import EFFECTIVE_DEPTH  # noqa: E402

OUTPUT = ROOT / "output" / "valve_2d"
CYCLE = 0.8  # s, the scene's Circulation/Cycle duration


def run(ranks):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    command = [str(ROOT / "build" / "app" / "valsalva"), "prm/valve_2d.prm"]
    if ranks > 1:
        command = ["mpirun", "-np", str(ranks)] + command
    start = time.time()
    subprocess.run(command, cwd=ROOT, check=True, env=env)
    return time.time() - start


def read_columns(file_name):
    rows = list(csv.DictReader(open(file_name)))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def integrate(t, q):
    return float(np.sum(0.5 * (q[1:] + q[:-1]) * np.diff(t)))


def cycle_table(c):
    """Per complete cycle: forward, regurgitant and net volume through the valve's inlet (ml,
    times D_eff), cardiac output, peak |u|, aortic pressure range."""
    rows = []
    n_cycles = int(c["time"][-1] / CYCLE + 1e-9)
    for k in range(n_cycles):
        m = (c["time"] >= k * CYCLE - 1e-12) & (c["time"] <= (k + 1) * CYCLE + 1e-12)
        t, q = c["time"][m], c["Q_in"][m] * EFFECTIVE_DEPTH
        forward = integrate(t, np.maximum(q, 0))
        backward = integrate(t, np.maximum(-q, 0))
        rows.append(dict(cycle=k + 1, forward=forward, regurgitant=backward, net=forward - backward,
                         output=(forward - backward) * 60 / CYCLE / 1000, peak_velocity=float(c["max_velocity"][m].max()),
                         p_min=float(c["P_out"][m].min()), p_max=float(c["P_out"][m].max()),
                         displacement=float(max(c["leaflet-upper_max_displacement"][m].max(),
                                                c["leaflet-lower_max_displacement"][m].max()))))
    return rows


def plot(c, file_name):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    ax[0].plot(c["time"], c["P_LV"], label="P_LV (waveform)")
    ax[0].plot(c["time"], c["P_in"], label="P_in (after R_src)", lw=0.8)
    ax[0].plot(c["time"], c["P_out"], label="aortic (Windkessel)")
    ax[0].set_ylabel("mmHg")
    ax[0].legend(loc="upper right", fontsize=8)
    ax[1].plot(c["time"], c["Q_in"] * EFFECTIVE_DEPTH, label="through the valve (inlet)")
    ax[1].plot(c["time"], c["Q_out"] * EFFECTIVE_DEPTH, label="outlet", lw=0.8)
    ax[1].axhline(0, color="k", lw=0.5)
    ax[1].set_ylabel("flow x D_eff (ml/s)")
    ax[1].legend(loc="upper right", fontsize=8)
    ax[2].plot(c["time"], c["leaflet-upper_max_displacement"], label="upper leaflet")
    ax[2].plot(c["time"], c["leaflet-lower_max_displacement"], label="lower leaflet", lw=0.8)
    ax[2].set_ylabel("max displacement (cm)")
    ax[2].set_xlabel("t (s)")
    ax[2].legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(file_name, dpi=90)


def main():
    ranks = int(sys.argv[sys.argv.index("--ranks") + 1]) if "--ranks" in sys.argv else 1
    summary_file = OUTPUT / "summary.json"
    elapsed = None
    if "--reuse" not in sys.argv or not summary_file.exists():
        elapsed = run(ranks)
    summary = json.loads(summary_file.read_text())
    c = read_columns(OUTPUT / "timeseries.csv")
    plot(c, ROOT / "doc" / "valve-2d.png")
    rows = cycle_table(c)
    wall = summary["wall_time"]
    lines = [
        "# The 2D aortic valve over cardiac cycles",
        "",
        f"`bench/valve_2d.py` ({'--reuse of ' if elapsed is None else ''}a run of `prm/valve_2d.prm` on "
        f"{summary['mpi_ranks']} rank(s)): {summary['steps']} steps to t = {summary['final_time']:g} s, "
        f"status {summary['status']}, wall time {wall:.0f} s "
        f"({wall / max(summary['final_time'], 1e-12) * CYCLE / 60:.1f} min per cycle); "
        f"{summary['cells']} fluid cells, {summary['dofs']} DoFs.",
        "",
        f"Volumes are 2D volumes (ml per cm of depth) times D_eff = {EFFECTIVE_DEPTH:.3f} cm (the scene's header).",
        "",
        "| cycle | forward (ml) | regurgitant (ml) | stroke volume, net (ml) | cardiac output (l/min) | "
        "peak velocity (cm/s) | aortic pressure (mmHg) | max leaflet displacement (cm) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(f"| {r['cycle']} | {r['forward']:.1f} | {r['regurgitant']:.2f} | {r['net']:.1f} | {r['output']:.2f} | "
                     f"{r['peak_velocity']:.0f} | {r['p_min']:.0f}-{r['p_max']:.0f} | {r['displacement']:.2f} |")
    if len(rows) >= 2:
        change = abs(rows[-1]["net"] - rows[-2]["net"]) / max(abs(rows[-1]["net"]), 1e-12)
        lines += ["", f"Stroke volume change between the last two cycles: {100 * change:.1f} %."]
    lines += ["", "![pressures, flow and leaflet displacement](valve-2d.png)", ""]
    (ROOT / "doc" / "valve-2d.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
