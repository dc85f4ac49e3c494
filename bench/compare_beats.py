#!/usr/bin/python3
"""Two or more runs of bench/demo_3d_beat.py side by side over the time they share, window by
window: the mean inlet flow, the wall's fastest node and the leaflets' largest displacement, and
each run's seconds per step. For changes of the scheme (Coupling/Position update, the wall's
tether damping) that must leave the flow alone while they remove the wall's ringing.

    bench/compare_beats.py [--window 0.01] [--from T] FOLDER FOLDER [FOLDER ...]
                           (from the repository root; each FOLDER a bench_demo_3d_beat_* output)

--from T: the windows start at T (the runs' common start if not given), e.g. where both resumed
from the same checkpoint. The table is printed as Markdown.
"""
import csv
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from study_tools import check_options, option_value, positional_arguments  # noqa: E402


def time_series(folder):
    """The run's timeseries.csv (one subfolder per run of the bench) as columns."""
    files = sorted(Path(folder).glob("*/timeseries.csv"))
    if len(files) != 1:
        sys.exit(f"bench/compare_beats.py: {folder}: expected one <run>/timeseries.csv, found {len(files)}")
    rows = list(csv.DictReader(open(files[0])))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def window_figures(series, a, b):
    """Mean inlet flow (ml/s, trapezoidal), the wall's fastest node and the leaflets' largest
    displacement (their largest over the window), and the mean seconds per step."""
    t = series["time"]
    inside = (t > a + 1e-9) & (t <= b + 1e-9)
    steps = np.flatnonzero(inside)
    before = np.concatenate([[steps[0] - 1], steps]) if steps[0] > 0 else steps
    flow = np.trapz(series["Q_in"][before], t[before]) / (t[before][-1] - t[before][0])
    leaflets = max(series[k][inside].max() for k in series if k.startswith("leaflet-") and k.endswith("_max_displacement"))
    return flow, series["wall_max_velocity"][inside].max(), leaflets, series["step_wall_time"][inside].mean()


def main():
    check_options(__doc__, values={"--window": float, "--from": float}, positional=True)
    window = option_value("--window", float, 0.01)
    start = option_value("--from", float)
    folders = positional_arguments(("--window", "--from"))
    if len(folders) < 2:
        sys.exit("bench/compare_beats.py: give two or more bench_demo_3d_beat_* folders")
    runs = [time_series(f) for f in folders]
    first = max(s["time"][0] for s in runs) if start is None else start
    last = min(s["time"][-1] for s in runs)
    edges = np.arange(first, last + 1e-9, window)
    names = [Path(f).name.replace("bench_demo_3d_beat_", "") for f in folders]
    print("Runs: " + "; ".join(f"{chr(65 + i)} = `{n}`" for i, n in enumerate(names)) + "\n")
    head = ["window (s)"] + [f"flow {chr(65 + i)} (ml/s)" for i in range(len(runs))] \
        + [f"wall's fastest node {chr(65 + i)} (cm/s)" for i in range(len(runs))] \
        + [f"leaflets' largest displacement {chr(65 + i)} (cm)" for i in range(len(runs))]
    print("| " + " | ".join(head) + " |\n|" + "---|" * len(head))
    cost = [[] for _ in runs]
    for a, b in zip(edges[:-1], edges[1:]):
        figures = [window_figures(s, a, b) for s in runs]
        for i, f in enumerate(figures):
            cost[i].append(f[3])
        digits = 2 if window >= 0.01 - 1e-12 else 3
        print(f"| {a:.{digits}f}-{b:.{digits}f} | " + " | ".join(f"{f[0]:.1f}" for f in figures) + " | "
              + " | ".join(f"{f[1]:.0f}" for f in figures) + " | " + " | ".join(f"{f[2]:.3f}" for f in figures) + " |")
    print("\nSeconds per step over these windows: "
          + ", ".join(f"{chr(65 + i)} {np.mean(c):.2f}" for i, c in enumerate(cost)) + ".")


if __name__ == "__main__":
    main()
