#!/usr/bin/python3
"""The coupled 3D demo on one rank and on two, with the fluid mesh partitioned by cell count
(deal.II's default) and by the coupling's work (Coupling/Partition by coupling work), all three
in the same invocation.

prm/aortic_root_demo.prm, its first STEPS steps (8 x 8 x 16 Q2 cells; the wall at Gauss points,
the leaflets at their nodes). Reports the wall time by phase (summary.json), the busiest rank's share of the
coupling's point-cell pairs over the mean (the run's log) and, as a check that the partition
changes only the cost, the maximum fluid speed after each step (timeseries.csv).

    bench/coupling_partition.py   (from the repository root, after scripts/setup)

Writes doc/coupling-partition.md.
"""
import csv
import json
import os
import platform
import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
from study_tools import check_options, demo_scene_as_benched, executable  # noqa: E402 (bench/ is on the path: the script's folder)
if __name__ == "__main__":
    check_options(__doc__)
VALSALVA = executable("valsalva")
WORK = ROOT / "output" / "bench_coupling_partition"
STEPS = 20
# Single runs on this machine vary by up to 20 %: each case runs REPEATS times, the fastest counts.
REPEATS = 3
PHASES = ["setup", "fluid solve", "coupling: points and search", "coupling: interpolation",
          "coupling: spreading", "coupling: forces"]
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMP_NUM_THREADS="1", DEAL_II_NUM_THREADS="1")


def run(tag, ranks, weighted):
    text = demo_scene_as_benched()
    text = re.sub(r"set Output directory *=.*", f"set Output directory = {WORK / tag}", text)
    start = float(re.search(r"set Start time *= *([0-9.eE+-]+)", text).group(1))
    dt = float(re.search(r"set Time step *= *([0-9.eE+-]+)", text).group(1))
    text = re.sub(r"set End time *=.*", f"set End time   = {start + STEPS * dt:.6g}", text)
    text = text.replace("subsection Coupling\n",
                        f"subsection Coupling\n  set Partition by coupling work = {'true' if weighted else 'false'}\n", 1)
    prm = WORK / f"{tag}.prm"
    prm.write_text(text)
    log = subprocess.run(["mpirun", "-np", str(ranks), str(VALSALVA), str(prm)], cwd=ROOT, env=ENV,
                         check=True, capture_output=True, text=True).stdout
    summary = json.loads((WORK / tag / "summary.json").read_text())
    found = re.search(r"busiest rank has ([0-9.]+) times", log)
    rows = list(csv.DictReader(open(WORK / tag / "timeseries.csv")))[1:]
    return summary, (float(found.group(1)) if found else 1.0), rows


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    cases = [("1 rank", 1, False), ("2 ranks, by cell count", 2, False), ("2 ranks, by coupling work", 2, True)]
    results = []
    for name, ranks, weighted in cases:
        runs = [run(re.sub(r"[^A-Za-z0-9]+", "_", name), ranks, weighted) for _ in range(REPEATS)]
        print(name, [r[0]["wall_time"] for r in runs], flush=True)
        results.append((name,) + min(runs, key=lambda r: r[0]["wall_time"]))
    lines = ["# The 3D demo's coupling on one and two ranks", "",
             f"`bench/coupling_partition.py` on {platform.node()} ({platform.processor() or platform.machine()}, "
             f"{os.cpu_count()} cores, Release build): `prm/aortic_root_demo.prm` ({STEPS} steps), the three runs one "
             f"after the other in one invocation, each {REPEATS} times, the fastest shown. Seconds over the {STEPS} steps "
             "(summary.json); pair imbalance: the "
             "busiest rank's share of the coupling's point-cell pairs over the mean share (1 = balanced).", "",
             "| run | pair imbalance | " + " | ".join(PHASES) + " | total | max speed after every 5th step (cm/s) |",
             "|---|---|" + "---|" * (len(PHASES) + 2)]
    for name, summary, imbalance, rows in results:
        phases = summary["wall_time_by_phase"]
        speeds = ", ".join(f"{float(r['max_velocity']):.4f}" for r in rows[4::5])
        lines.append(f"| {name} | {imbalance:.2f} | " + " | ".join(f"{phases.get(p, 0.0):.1f}" for p in PHASES) +
                     f" | {summary['wall_time']:.1f} | {speeds} |")
    (ROOT / "doc" / "coupling-partition.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
