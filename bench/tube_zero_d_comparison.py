#!/usr/bin/python3
"""The rigid-tube circulation scenes against a 0D model of the same circuit, 2D and 3D.

Runs prm/benchmarks/tube_2d_windkessel.prm and tube_3d_windkessel.prm (two cycles each) and
integrates the 0D model R_src + R_tube + inertance + three-element Windkessel with scipy:

    L dQ/dt = P_LV(t) - (R_src + R_tube + R_c) Q - P_wk,   C dP_wk/dt = Q - P_wk / R_p,

R_tube = 12 mu l / h^3, L = 6/5 rho l / h per cm of depth (2D channel); R_tube = 8 mu l / (pi r^4),
L = 4/3 rho l / (pi r^2) (3D pipe); parabolic profiles, Womersley number 0.6. P_LV: the shipped
table with scipy's monotone cubic (PCHIP). Reports the largest deviation of Q_out, P_out and P_wk
from the 0D model over the run, relative to the 0D peak, and the wall time, with --3d-refinements
N also the 3D pipe at N global refinements.

    bench/tube_zero_d_comparison.py [--3d-refinements N]   (from the repository root)

Writes doc/tube-comparison.md and doc/tube-3d-hemodynamics.png.
"""
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import PchipInterpolator

ROOT = Path(__file__).resolve().parent.parent
from study_tools import check_options, executable, MMHG, option_value  # noqa: E402 (bench/ is on the path: the script's folder)
if __name__ == "__main__":
    check_options(__doc__, values={"--3d-refinements": int})
VALSALVA = executable("valsalva")
WORK = ROOT / "output" / "bench_tube"
MU, LENGTH = 5.0, 6.5
RS, RC, RP, C, P0 = 0.05, 0.033, 0.79, 1.75, 80.0


def zero_d(times, dim):
    d = np.loadtxt(ROOT / "data/circulation/lv_pressure_idealized.csv", delimiter=",", comments="#")
    plv = PchipInterpolator(d[:, 0], d[:, 1])
    if dim == 2:
        r_tube, inertance = 12 * MU * LENGTH / MMHG, 1.2 * LENGTH / MMHG
    else:
        r_tube, inertance = 8 * MU * LENGTH / (np.pi * 0.5**4) / MMHG, 4 / 3 * LENGTH / (np.pi * 0.25) / MMHG

    def f(t, y):
        q, p = y
        return [(plv(t % 0.8) - (RS + r_tube + RC) * q - p) / inertance, (q - p / RP) / C]

    sol = solve_ivp(f, [0, times[-1]], [0, P0], max_step=1e-4, rtol=1e-10, atol=1e-10, dense_output=True)
    q, p = sol.sol(times)
    return q, p + RC * q, p


def run(dim, refinements=None):
    scene = ROOT / f"prm/benchmarks/tube_{dim}d_windkessel.prm"
    name = f"tube_{dim}d" + (f"_r{refinements}" if refinements is not None else "")
    text = scene.read_text()
    text = re.sub(r"set Output directory *=.*", f"set Output directory = {WORK / name}", text)
    if refinements is not None:
        text = re.sub(r"set Global refinements *=.*", f"set Global refinements  = {refinements}", text)
    (WORK / f"{name}.prm").write_text(text)
    subprocess.run([str(VALSALVA), str(WORK / f"{name}.prm")], cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    summary = json.loads((WORK / name / "summary.json").read_text())
    ts = np.genfromtxt(WORK / name / "timeseries.csv", delimiter=",", names=True)
    q0, pout0, pwk0 = zero_d(ts["time"], dim)

    def deviation(a, b):
        return np.max(np.abs(a - b)) / np.max(np.abs(b))

    return dict(name=name, dofs=summary["dofs"], wall=summary["wall_time"], q=deviation(ts["Q_out"], q0),
                pout=deviation(ts["P_out"], pout0), pwk=deviation(ts["P_wk"], pwk0), directory=WORK / name)


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    rows = [run(2), run(3)]
    if "--3d-refinements" in sys.argv:
        rows.append(run(3, option_value("--3d-refinements", int)))
    lines = ["| run | DoFs | Q_out | P_out | P_wk | wall time (s) |", "|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['name']} | {r['dofs']} | {r['q']:.2%} | {r['pout']:.2%} | {r['pwk']:.2%} | {r['wall']:.1f} |")
        print(lines[-1], flush=True)
    (ROOT / "doc" / "tube-comparison.md").write_text(
        "# Rigid tube between the LV source and a Windkessel, against the 0D model\n\n"
        "Produced by `bench/tube_zero_d_comparison.py`; largest deviation over two cycles relative "
        "to the 0D peak; implicit coupling, dt = 0.002, 1 MPI rank.\n\n" + "\n".join(lines) + "\n")
    subprocess.run([str(ROOT / "scripts/plot-hemodynamics"), str(rows[1]["directory"]),
                    str(ROOT / "doc/tube-3d-hemodynamics.png")], check=True)


if __name__ == "__main__":
    main()
