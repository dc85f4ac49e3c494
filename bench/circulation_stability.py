#!/usr/bin/python3
"""Explicit against implicit circulation coupling: the largest stable time step of each.

The scene is prm/benchmarks/tube_2d_windkessel.prm with a stiff outlet: the Windkessel's
characteristic resistance raised to R_c = 2 mmHg s/ml (60 times the Type A value). For the lagged
(explicit) pressure, a 0D analysis of the channel (inertance L, resistance R_tube) predicts
stability only while R_src + R_c < 2 L / dt + R_tube, i.e. dt < 2 L / (R_src + R_c - R_tube);
the implicit coupling has no such bound. Each run is two cycles; a run is "unstable" when it
stops with a non-finite solution or its flow exceeds twice the 0D model's peak. The error is
the largest deviation of Q_out from the 0D model (scipy, tight tolerances) over the run,
relative to the 0D peak flow.

    bench/circulation_stability.py          (from the repository root, after scripts/setup)

Writes doc/circulation-stability.md.
"""
import csv
import re
import subprocess
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import PchipInterpolator

ROOT = Path(__file__).resolve().parent.parent
from study_tools import check_options, executable, MMHG  # noqa: E402 (bench/ is on the path: the script's folder)
if __name__ == "__main__":
    check_options(__doc__)
VALSALVA = executable("valsalva")
WORK = ROOT / "output" / "bench_circulation_stability"
MU, LENGTH, HEIGHT = 5.0, 6.5, 1.0
R_TUBE = 12 * MU * LENGTH / HEIGHT**3 / MMHG
INERTANCE = 1.2 * LENGTH / HEIGHT / MMHG
RS, RC, RP, C = 0.05, 2.0, 0.79, 1.75


def zero_d(times):
    d = np.loadtxt(ROOT / "data/circulation/lv_pressure_idealized.csv", delimiter=",", comments="#")
    plv = PchipInterpolator(d[:, 0], d[:, 1])

    def f(t, y):
        q, p = y
        return [(plv(t % 0.8) - (RS + R_TUBE + RC) * q - p) / INERTANCE, (q - p / RP) / C]

    sol = solve_ivp(f, [0, times[-1]], [0, 80], max_step=1e-4, rtol=1e-9, atol=1e-9, dense_output=True)
    return sol.sol(times)[0]


def run(coupling, dt):
    name = f"{coupling}_dt{dt}"
    text = (ROOT / "prm/benchmarks/tube_2d_windkessel.prm").read_text()
    text = re.sub(r"set Output directory *=.*", f"set Output directory = {WORK / name}", text)
    text = re.sub(r"set Coupling *=.*", f"set Coupling       = {coupling}", text)
    text = re.sub(r"set Time step *=.*", f"set Time step = {dt}", text)
    text = re.sub(r"set Characteristic resistance *=.*", f"set Characteristic resistance = {RC}", text)
    text = re.sub(r"set Field output interval *=.*", "set Field output interval = 0", text)
    text = text.replace("data/circulation/", str(ROOT / "data/circulation") + "/")
    scene = WORK / f"{name}.prm"
    scene.write_text(text)
    status = subprocess.run([str(VALSALVA), str(scene)], cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL).returncode
    with open(WORK / name / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["time"]) for r in rows])
    q = np.array([float(r["Q_out"]) for r in rows])
    ref = zero_d(t) if len(t) > 1 else np.zeros(1)
    peak = np.max(np.abs(zero_d(np.linspace(0, 1.6, 1601))))
    finished = status == 0 and np.all(np.isfinite(q))
    stable = finished and np.max(np.abs(q)) < 2 * peak
    error = np.max(np.abs(q - ref)) / peak if finished else float("nan")
    return stable, error


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    dts = [0.001, 0.002, 0.004, 0.008, 0.016]
    predicted = 2 * INERTANCE / (RS + RC - R_TUBE)
    lines = ["| dt (s) | explicit | explicit: error in Q_out | implicit | implicit: error in Q_out |",
             "|---|---|---|---|---|"]
    largest = {"explicit": 0, "implicit": 0}
    for dt in dts:
        cells = [f"{dt}"]
        for coupling in ("explicit", "implicit"):
            stable, error = run(coupling, dt)
            if stable:
                largest[coupling] = max(largest[coupling], dt)
            cells += ["stable" if stable else "**unstable**", f"{error:.1%}" if np.isfinite(error) else "blew up"]
            print(coupling, dt, stable, error, flush=True)
        lines.append("| " + " | ".join(cells) + " |")
    (ROOT / "doc" / "circulation-stability.md").write_text(
        "# Circulation coupling: largest stable time step\n\n"
        "Produced by `bench/circulation_stability.py`: the 2D tube scene with a stiff outlet "
        f"(R_c = {RC} mmHg s/ml), two cycles per run, 1 MPI rank. The 0D stability bound for the "
        f"explicit (lagged) coupling is dt < 2 L / (R_src + R_c - R_tube) = {predicted:.4f} s "
        f"(L = {INERTANCE:.5f} mmHg s^2/ml, R_tube = {R_TUBE:.4f} mmHg s/ml).\n\n"
        + "\n".join(lines) + "\n\n"
        f"Largest stable dt tried: explicit {largest['explicit']} s, implicit {largest['implicit']} s.\n")
    print(f"wrote {ROOT / 'doc' / 'circulation-stability.md'}")


if __name__ == "__main__":
    main()
