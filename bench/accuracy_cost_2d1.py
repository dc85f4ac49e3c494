#!/usr/bin/python3
"""Accuracy against cost for Schäfer-Turek 2D-1: error in c_D against wall time.

Runs prm/benchmarks/cylinder_2d1.prm at several refinements and two velocity degrees, reads each
summary.json, writes doc/accuracy-cost-2d1.md (table) and doc/accuracy-cost-2d1.png (plot).
Reference c_D: 5.57953523384, the high-resolution value quoted in the literature on this
benchmark (e.g. John & Matthies 2001); the published interval is 5.57-5.59.

    bench/accuracy_cost_2d1.py [--quick]      (run from the repository root, after scripts/setup)
"""
import json
import re
import subprocess
import sys
from pathlib import Path

REFERENCE_DRAG = 5.57953523384
ROOT = Path(__file__).resolve().parent.parent
from study_tools import check_options, executable  # noqa: E402 (bench/ is on the path: the script's folder)
if __name__ == "__main__":
    check_options(__doc__, flags=("--quick",))
VALSALVA = executable("valsalva")
WORK = ROOT / "output" / "bench_2d1"


def run(degree, refinements):
    text = (ROOT / "prm/benchmarks/cylinder_2d1.prm").read_text()
    out = WORK / f"q{degree}_r{refinements}"
    text = re.sub(r"set Output directory *=.*", f"set Output directory = {out}", text)
    text = re.sub(r"set Global refinements *=.*", f"set Global refinements = {refinements}", text)
    text = re.sub(r"set Velocity degree *=.*", f"set Velocity degree = {degree}", text)
    scene = WORK / f"q{degree}_r{refinements}.prm"
    scene.write_text(text)
    subprocess.run([str(VALSALVA), str(scene)], check=True, stdout=subprocess.DEVNULL)
    return json.loads((out / "summary.json").read_text())


def main():
    quick = "--quick" in sys.argv
    WORK.mkdir(parents=True, exist_ok=True)
    cases = [(2, r) for r in ((1, 2, 3) if quick else (1, 2, 3, 4))] + \
            [(3, r) for r in ((1, 2) if quick else (1, 2, 3))]
    rows = []
    for degree, refinements in cases:
        s = run(degree, refinements)
        rows.append((degree, refinements, s["dofs"], s["drag_coefficient"], s["lift_coefficient"],
                     s["pressure_difference"], abs(s["drag_coefficient"] - REFERENCE_DRAG), s["wall_time"]))
        print(rows[-1], flush=True)
    lines = ["| velocity degree | refinements | DoFs | c_D | c_L | Δp | abs. error c_D | wall time (s) |",
             "|---|---|---|---|---|---|---|---|"]
    lines += [f"| Q{d} | {r} | {n} | {cd:.6f} | {cl:.6f} | {dp:.5f} | {e:.2e} | {t:.1f} |"
              for d, r, n, cd, cl, dp, e, t in rows]
    (ROOT / "doc" / "accuracy-cost-2d1.md").write_text(
        "# Schäfer-Turek 2D-1: error in c_D against wall time\n\n"
        "Produced by `bench/accuracy_cost_2d1.py`; 1 MPI rank; reference c_D = 5.57953523384.\n\n"
        + "\n".join(lines) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for degree in sorted({r[0] for r in rows}):
        pts = [(r[7], r[6]) for r in rows if r[0] == degree]
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=f"Q{degree}/Q{degree - 1}")
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel("|c_D - reference|")
    ax.set_title("Schäfer-Turek 2D-1: accuracy against cost")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(ROOT / "doc" / "accuracy-cost-2d1.png", dpi=120)


if __name__ == "__main__":
    main()
