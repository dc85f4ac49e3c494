#!/usr/bin/python3
"""Slip and leak of immersed tethered walls (prm/benchmarks/tethered_channel_2d.prm), to t = 0.1 s.

Poiseuille flow (U_max = 10 cm/s) between two immersed walls tethered to their places. Exact:
no leak into the pockets behind the walls and no wall motion. Measured at the end: the leak
flux_4 / inflow, the walls' largest velocity (slip) relative to U_max, their largest displacement
(in Eulerian spacings), and the wall time with its split. Two studies:
  1. resolution x tether stiffness (IB_3, point density 2): h = 1/32, 1/64, 1/128 and kappa = 25,
     100, 250 kPa/cm^2 (250 is below IBAMR's limit 25 rho h / dt^2 = 312 kPa/cm^2 at h = 1/128);
  2. kernel x point density at h = 1/64, kappa = 100 kPa/cm^2 (accuracy against cost).
Writes doc/tethered-channel.md and doc/accuracy-cost-channel.png. Two runs at a time.

    bench/tethered_channel.py [--reuse]   (from the repository root, after scripts/setup)
"""
import json
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
from study_tools import check_options, executable  # noqa: E402 (bench/ is on the path: the script's folder)
if __name__ == "__main__":
    check_options(__doc__, flags=("--reuse",))
VALSALVA = executable("valsalva")
WORK = ROOT / "output" / "bench_tethered_channel"
U_MAX = 10.0


def scene(tag, refinements, kappa, kernel, density):
    text = (ROOT / "prm/benchmarks/tethered_channel_2d.prm").read_text()
    text = re.sub(r"set Output directory *=.*", f"set Output directory = {WORK / tag}", text)
    text = re.sub(r"(set Boundary id regions.*\n *set Global refinements *= *)[0-9]+", rf"\g<1>{refinements}", text)
    text = re.sub(r"set Stiffness = [0-9.]+", f"set Stiffness = {kappa}", text)
    text = re.sub(r"set Kernel = .*", f"set Kernel = {kernel}\n    set Point density = {density}", text)
    text = re.sub(r"set Field output interval *=.*", "set Field output interval = 0", text)
    return text


def run(job):
    tag, refinements, kappa, kernel, density = job
    text = scene(*job)
    prm = WORK / f"{tag}.prm"
    summary_file = WORK / tag / "summary.json"
    if not ("--reuse" in sys.argv and prm.exists() and prm.read_text() == text and summary_file.exists()):
        prm.write_text(text)
        subprocess.run([str(VALSALVA), str(prm)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    row = dict(h=f"1/{2 ** refinements * 4 * 2}", kappa=kappa, kernel=kernel, density=density)
    summary = json.loads(summary_file.read_text()) if summary_file.exists() else {"status": "missing", "error": "no summary"}
    if summary["status"] != "completed":
        row["failed"] = summary.get("error", "").strip()[:160]
        return row
    lines = (WORK / tag / "timeseries.csv").read_text().splitlines()
    names = lines[0].split(",")
    last = dict(zip(names, map(float, lines[-1].split(","))))
    spacing = summary["coupled_parts"][0]["eulerian_spacing"]
    row.update(leak=last["flux_4"] / -last["flux_0"],
               slip=max(last["lower_max_velocity"], last["upper_max_velocity"]) / U_MAX,
               displacement=max(last["lower_max_displacement"], last["upper_max_displacement"]) / spacing,
               balance=(last["flux_0"] + last["flux_1"] + last["flux_4"]) / -last["flux_0"],
               wall=summary["wall_time"], phases=summary["wall_time_by_phase"], dofs=summary["dofs"])
    return row


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    jobs = [(f"r{r}_k{k}_IB_3_d2", r, k, "IB_3", 2) for r in [2, 3, 4] for k in [25, 100, 250]]
    jobs += [(f"r3_k100_{kernel}_d{d}", 3, 100, kernel, d) for kernel in ["variational", "IB_3", "IB_4", "IB_6"]
             for d in [1, 2] if not (kernel == "IB_3" and d == 2)]
    with ThreadPoolExecutor(max_workers=2) as pool:
        rows = list(pool.map(run, jobs))
    header = ("| h | kappa (kPa/cm^2) | kernel | points per spacing | leak / inflow | wall slip / U_max | "
              "wall displacement / h | flux balance | wall (s) | fluid | forces | spreading | interpolation | points+search |")
    def table(selected):
        out = [header, "|" + "---|" * 14]
        for r in selected:
            if "failed" in r:
                out.append(f"| {r['h']} | {r['kappa']} | {r['kernel']} | {r['density']} | failed: {r['failed']} ||||||||||")
                continue
            p = r["phases"]
            out.append(f"| {r['h']} | {r['kappa']} | {r['kernel']} | {r['density']} | {100 * r['leak']:+.3f} % | "
                       f"{100 * r['slip']:.3f} % | {r['displacement']:.3f} | {r['balance']:+.1e} | {r['wall']:.0f} | "
                       f"{p.get('fluid solve', 0):.0f} | {p.get('coupling: forces', 0):.1f} | {p.get('coupling: spreading', 0):.0f} | "
                       f"{p.get('coupling: interpolation', 0):.0f} | {p.get('coupling: points and search', 0):.0f} |")
        return out
    page = ["# Tethered walls: slip and leak against resolution, tether stiffness, kernel and point density", "",
            "`bench/tethered_channel.py`; scene `prm/benchmarks/tethered_channel_2d.prm` (to t = 0.1 s, dt = 2.5e-4 s, "
            "grad-div 100 P). Exact: no leak, no slip, no wall motion. Flux balance: inflow + outflows (mass "
            "conservation of the fluid solver). Machine of doc/performance.md, two runs at a time.", "",
            "## Resolution and tether stiffness (IB_3, 2 points per spacing)", ""]
    page += table(rows[:9])
    page += ["", "## Kernel and point density (h = 1/64, kappa = 100 kPa/cm^2)", ""]
    page += table([r for r in rows if r["h"] == "1/64" and r["kappa"] == 100])
    page += ["", "![leak against wall time](accuracy-cost-channel.png)", ""]
    (ROOT / "doc" / "tethered-channel.md").write_text("\n".join(page) + "\n")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4.2))
        for kernel, marker in zip(["variational", "IB_3", "IB_4", "IB_6"], "osd^"):
            sel = [r for r in rows if r["kernel"] == kernel and "failed" not in r and r["kappa"] == 100]
            ax.loglog([r["wall"] for r in sel], [abs(r["leak"]) for r in sel], marker, label=kernel)
            for r in sel:
                ax.annotate(f"{r['h']},d{r['density']}", (r["wall"], abs(r["leak"])), fontsize=6)
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel("|leak| / inflow")
        ax.legend()
        fig.tight_layout()
        fig.savefig(ROOT / "doc" / "accuracy-cost-channel.png", dpi=110)
    except ImportError:
        pass


if __name__ == "__main__":
    main()
