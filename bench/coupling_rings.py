#!/usr/bin/python3
"""Accuracy against cost of the immersed coupling on the two ring benchmarks.

1. The relaxing prestretched ring (prm/benchmarks/relaxing_ring_2d.prm) to t = 0.15 s, for every
   kernel (variational, IB_3, IB_4, IB_6) at three Eulerian resolutions (h = 1/32, 1/64, 1/128:
   global refinements 4, 5, 6 of Q2 cells) and, at the middle one, three Lagrangian point
   densities (1, 2, 4). Errors against the exact behaviour: the drift of the enclosed area (exact:
   0) and the departure from the equilibrium circle, (r_max - r_min) / r_mean of the inner
   boundary; plus the wall time and its split (fluid solve, forces, spreading, interpolation,
   points and search).
2. Laplace's law on the pressurized ring (prm/benchmarks/pressurized_ring_2d.prm) to t = 0.02 s:
   the pressure jump against mu_s [ln(R/r) - c/(2 r^2)] = 145.51 dyn/cm^2 as the Eulerian and
   Lagrangian meshes are refined together, for the consistent and the lumped (HRZ) mass.

Writes doc/coupling-rings.md and doc/accuracy-cost-ring.png. Two runs at a time (2 cores).

    bench/coupling_rings.py [--reuse] [--quick]   (from the repository root, after scripts/setup)
"""
import json
import re
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
from study_tools import check_options, executable  # noqa: E402 (bench/ is on the path: the script's folder)
if __name__ == "__main__":
    check_options(__doc__, flags=("--reuse", "--quick"))
VALSALVA = executable("valsalva")
WORK = ROOT / "output" / "bench_coupling_rings"
LAPLACE = 145.5128
KERNELS = ["variational", "IB_3", "IB_4", "IB_6"]


def scene_text(base, tag, end_time, kernel, fluid_refinements, time_step, density=2, ring_refinements=1, mass="consistent"):
    text = (ROOT / base).read_text()
    text = re.sub(r"set Output directory *=.*", f"set Output directory = {WORK / tag}", text)
    text = re.sub(r"set End time *=.*", f"set End time  = {end_time}", text)
    text = re.sub(r"set Time step *=.*", f"set Time step = {time_step}", text)
    text = re.sub(r"(set Generator arguments = 0 : 1 : true\n *set Global refinements *= *)[0-9]+", rf"\g<1>{fluid_refinements}", text)
    text = re.sub(r"(: 16 : true\n *set Global refinements *= *)[0-9]+", rf"\g<1>{ring_refinements}", text)
    text = re.sub(r"set Kernel *=.*", f"set Kernel                 = {kernel}\n    set Point density = {density}", text)
    text = text.replace("subsection Coupling\n", f"subsection Coupling\n  set Force density mass = {mass}\n", 1)
    text = re.sub(r"set Field output interval *=.*", "set Field output interval = 0", text)
    return text


def run(tag, text):
    scene = WORK / f"{tag}.prm"
    summary_file = WORK / tag / "summary.json"
    reuse = "--reuse" in sys.argv and scene.exists() and scene.read_text() == text and summary_file.exists()
    if not reuse:
        scene.write_text(text)
        result = subprocess.run([str(VALSALVA), str(scene)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if result.returncode != 0:
            return dict(tag=tag, failed=result.stderr.strip().splitlines()[-1][:160])
    summary = json.loads(summary_file.read_text())
    if summary["status"] != "completed":
        return dict(tag=tag, failed=summary.get("error", "").strip()[:160])
    lines = (WORK / tag / "timeseries.csv").read_text().splitlines()
    names = lines[0].split(",")
    first = dict(zip(names, map(float, lines[1].split(","))))
    last = dict(zip(names, map(float, lines[-1].split(","))))
    return dict(tag=tag, summary=summary, first=first, last=last)


def ring_row(result, kernel, refinements, density):
    row = dict(kernel=kernel, h=f"1/{2 ** refinements * 2}", density=density)
    if "failed" in result:
        row["failed"] = result["failed"]
        return row
    f, l, s = result["first"], result["last"], result["summary"]
    lo, hi = l["ring_enclosing_min_radius"], l["ring_enclosing_max_radius"]
    row.update(area=(l["ring_enclosed_volume"] - f["ring_enclosed_volume"]) / f["ring_enclosed_volume"],
               shape=(hi - lo) / (0.5 * (hi + lo)), points=s["coupled_parts"][0]["lagrangian_points"],
               wall=s["wall_time"], phases=s["wall_time_by_phase"], dofs=s["dofs"], steps=s["steps"])
    return row


def main():
    quick = "--quick" in sys.argv
    WORK.mkdir(parents=True, exist_ok=True)
    levels = [4, 5] if quick else [4, 5, 6]
    jobs = []
    for kernel in KERNELS:
        for r in levels:
            dt = 5e-4 if r <= 5 else 2.5e-4
            jobs.append(("ring", kernel, r, 2, f"ring_{kernel}_r{r}_d2",
                         scene_text("prm/benchmarks/relaxing_ring_2d.prm", f"ring_{kernel}_r{r}_d2", 0.15, kernel, r, dt)))
        for density in [1, 4]:
            jobs.append(("ring", kernel, 5, density, f"ring_{kernel}_r5_d{density}",
                         scene_text("prm/benchmarks/relaxing_ring_2d.prm", f"ring_{kernel}_r5_d{density}", 0.15, kernel, 5, 5e-4, density)))
    for mass in ["consistent", "lumped"]:
        for r, ring in [(4, 0), (5, 1), (6, 2)] if not quick else [(4, 0), (5, 1)]:
            dt = 5e-4 if r <= 5 else 2.5e-4
            tag = f"laplace_{mass}_r{r}_l{ring}"
            jobs.append(("laplace", mass, r, ring, tag,
                         scene_text("prm/benchmarks/pressurized_ring_2d.prm", tag, 0.02, "IB_4", r, dt, 2, ring, mass)))
    start = time.time()
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda job: (job, run(job[4], job[5])), jobs))
    print(f"all runs: {time.time() - start:.0f} s", flush=True)

    rings = [ring_row(res, j[1], j[2], j[3]) for j, res in results if j[0] == "ring"]
    laplace = []
    for j, res in results:
        if j[0] != "laplace":
            continue
        row = dict(mass=j[1], h=f"1/{2 ** j[2] * 2}", ring_cells=16 * 2 ** j[3])
        if "failed" in res:
            row["failed"] = res["failed"]
        else:
            dp = res["last"]["pressure_point_0"] - res["last"]["pressure_point_1"]
            row.update(dp=dp, error=dp / LAPLACE - 1, wall=res["summary"]["wall_time"])
        laplace.append(row)
    write_page(rings, laplace)


def write_page(rings, laplace):
    out = [
        "# Immersed rings: accuracy against cost",
        "",
        "`bench/coupling_rings.py` (two runs at a time on the machine of doc/performance.md). Scenes: "
        "`prm/benchmarks/relaxing_ring_2d.prm` (to t = 0.15 s) and `prm/benchmarks/pressurized_ring_2d.prm` "
        "(to t = 0.02 s); the fluid is Q2/Q1 on a uniform mesh of the unit box (h is the node spacing, half "
        "the cell), grad-div 100 P, consistent force-density mass unless said otherwise.",
        "",
        "## Relaxing ring: enclosed-area drift and distance from the equilibrium circle",
        "",
        "Exact: no drift (the trapped fluid is incompressible) and the circle of the enclosed area. "
        "Shape error = (r_max - r_min) / r_mean of the inner boundary at 0.15 s (0.36 at the start).",
        "",
        "| kernel | h | points per spacing | Lagrangian points | area drift | shape error | wall (s) | fluid | forces | spreading | interpolation | points+search |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rings:
        if "failed" in r:
            out.append(f"| {r['kernel']} | {r['h']} | {r['density']} | failed: {r['failed']} |||||||||")
            continue
        p = r["phases"]
        out.append(f"| {r['kernel']} | {r['h']} | {r['density']} | {r['points']} | {100 * r['area']:+.3f} % | "
                   f"{r['shape']:.4f} | {r['wall']:.0f} | {p.get('fluid solve', 0):.0f} | {p.get('coupling: forces', 0):.1f} | "
                   f"{p.get('coupling: spreading', 0):.0f} | {p.get('coupling: interpolation', 0):.0f} | "
                   f"{p.get('coupling: points and search', 0):.0f} |")
    out += ["", "![area drift against wall time](accuracy-cost-ring.png)", "",
            "## Laplace's law: pressure jump across the pressurized ring", "",
            f"Exact jump {LAPLACE:.2f} dyn/cm^2. Eulerian and Lagrangian meshes refined together (IB_4, density 2).", "",
            "| mass | h | ring cells around | jump (dyn/cm^2) | error | wall (s) |", "|---|---|---|---|---|---|"]
    for r in laplace:
        if "failed" in r:
            out.append(f"| {r['mass']} | {r['h']} | {r['ring_cells']} | failed: {r['failed']} |||")
        else:
            out.append(f"| {r['mass']} | {r['h']} | {r['ring_cells']} | {r['dp']:.2f} | {100 * r['error']:+.2f} % | {r['wall']:.0f} |")
    (ROOT / "doc" / "coupling-rings.md").write_text("\n".join(out) + "\n")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
        for kernel, marker in zip(KERNELS, "osd^"):
            rows = [r for r in rings if r["kernel"] == kernel and "failed" not in r]
            for ax, key, label in [(axes[0], "area", "|enclosed-area drift|"), (axes[1], "shape", "shape error")]:
                ax.loglog([r["wall"] for r in rows], [abs(r[key]) for r in rows], marker, label=kernel)
                for r in rows:
                    ax.annotate(f"{r['h']},d{r['density']}", (r["wall"], abs(r[key])), fontsize=6)
                ax.set_xlabel("wall time (s)")
                ax.set_ylabel(label)
        axes[0].legend()
        fig.tight_layout()
        fig.savefig(ROOT / "doc" / "accuracy-cost-ring.png", dpi=110)
    except ImportError:
        pass


if __name__ == "__main__":
    main()
