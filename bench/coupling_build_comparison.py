#!/usr/bin/python3
"""What a change to the coupling's code costs or saves: the closed 3D valve with its leaflets at
Gauss points (the setting of bench/demo_3d_sealing.py --leaflet-points quadrature --grad-div 100
--dt 5e-5 --grids 8: 77 200 Lagrangian points on 8 x 8 x 16 Q2 cells, 2 ranks), run with this
build and with a reference build in the same invocation, alternately (reference, this, reference,
this, ...), so that both see the same machine. For each: the wall time per step of every phase
(summary.json's wall_time_by_phase, the mean over the repeats), and the largest difference of the
two builds' timeseries (inflow and the leaflets' displacement, relative to their largest value):
a change meant to be faster only must leave the results as they were to round-off. Writes
doc/coupling-build-comparison.md.

    bench/coupling_build_comparison.py --reference DIR [--steps 20] [--repeats 2]
                                       (from the repository root, after scripts/run-demo built the model)

DIR holds the reference build's valsalva and its libraries (libvalsalva.so, libvalsalva_image.so),
for example a copy of build/app/valsalva and build/lib*.so made before the change: they are run
with LD_LIBRARY_PATH=DIR, which comes before the executable's RUNPATH. About 1 minute per run.
"""
import csv
import json
import platform
import re
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from study_tools import check_options, option_value, with_grad_div  # noqa: E402
if __name__ == "__main__":
    check_options(__doc__, values={"--reference": str, "--steps": int, "--repeats": int})
# demo_3d_accuracy reads its options at import: after the check.
import demo_3d_accuracy as study  # noqa: E402

if "--reference" not in sys.argv:
    sys.exit(__doc__)
REFERENCE = Path(option_value("--reference", str)).resolve()
for required in ("valsalva", "libvalsalva.so"):
    if not (REFERENCE / required).exists():
        sys.exit(f"bench/coupling_build_comparison.py: --reference {REFERENCE} has no {required} (a copy of "
                 "build/app/valsalva and build/libvalsalva*.so is expected)")
STEPS = option_value("--steps", int, 20)
REPEATS = option_value("--repeats", int, 2)
WORK = study.ROOT / "output" / "bench_coupling_build_comparison"
START, DT, GRID = 0.6, 5e-5, 8
PHASES = ["coupling: points and search", "coupling: interpolation", "coupling: spreading", "coupling: forces",
          "fluid solve"]
COMPARED = ["Q_in", "leaflet-1_max_displacement", "leaflet-2_max_displacement", "leaflet-3_max_displacement"]


def scene(name):
    text = study.scene(GRID, DT, start=START, end=START + STEPS * DT, work=WORK, leaflets_with_grid=True, kernel=None)
    text = with_grad_div(text, 100)
    text, count = re.subn(r"set Coupling points *= *nodes", "set Coupling points = quadrature", text)
    assert count == 3, "the scene does not couple its three leaflets at their nodes"
    return re.sub(r"set Output directory *=.*", f"set Output directory = {WORK / name}", text)


def run(build, repeat):
    """One run with build 'this' or 'reference': its summary and timeseries rows."""
    name = f"{build}-{repeat}"
    WORK.mkdir(parents=True, exist_ok=True)
    prm = WORK / f"{name}.prm"
    prm.write_text(scene(name))
    env = dict(study.MPI_ENV)
    binary = study.VALSALVA
    if build == "reference":
        env["LD_LIBRARY_PATH"] = str(REFERENCE)
        binary = REFERENCE / "valsalva"
    with open(WORK / f"{name}.log", "w") as log:
        subprocess.run(["mpirun", "-np", "2", str(binary), str(prm)], cwd=study.ROOT, env=env, stdout=log,
                       stderr=subprocess.STDOUT)
    summary_file = WORK / name / "summary.json"
    summary = json.loads(summary_file.read_text()) if summary_file.exists() else {"status": "missing"}
    if summary["status"] != "completed":
        sys.exit(f"bench/coupling_build_comparison.py: the {build} build's run did not complete; see {WORK / name}.log")
    return summary, list(csv.DictReader(open(WORK / name / "timeseries.csv")))


def main():
    runs = {"reference": [], "this": []}
    for repeat in range(REPEATS):
        for build in ("reference", "this"):
            runs[build].append(run(build, repeat))
    mean_per_step = lambda results, seconds: sum(seconds(s) for s, _ in results) / len(results) / STEPS
    per_step = {build: {phase: mean_per_step(results, lambda s: s["wall_time_by_phase"].get(phase, 0)) for phase in PHASES}
                for build, results in runs.items()}
    for build, results in runs.items():
        per_step[build]["total"] = mean_per_step(results, lambda s: s["wall_time"] - s["wall_time_by_phase"].get("setup", 0))
    differences = {}
    reference_rows, these_rows = runs["reference"][0][1], runs["this"][0][1]
    for column in COMPARED:
        a = [float(r[column]) for r in reference_rows]
        b = [float(r[column]) for r in these_rows]
        scale = max(abs(x) for x in a) or 1
        differences[column] = max(abs(x - y) for x, y in zip(a, b)) / scale
    lines = ["# The coupling's cost: this build against a reference build", "",
             f"`bench/coupling_build_comparison.py --reference DIR --steps {STEPS} --repeats {REPEATS}` on "
             f"{platform.node()} ({platform.machine()}, 2 MPI ranks, Release builds): the closed 3D valve from "
             f"t = {START} s, leaflets at Gauss points (IB_6), {GRID} x {GRID} x {2 * GRID} Q2 cells, dt {DT:g} s, "
             f"grad-div 100, {STEPS} steps; the two builds alternately, {REPEATS} runs each, in one invocation. "
             "Seconds per step, the mean over the runs; total: the wall time less the set-up.", "",
             "| phase | reference (s/step) | this build (s/step) | this / reference |", "|---|---|---|---|"]
    for phase in PHASES + ["total"]:
        ref, new = per_step["reference"][phase], per_step["this"][phase]
        lines.append(f"| {phase} | {ref:.3f} | {new:.3f} | {new / ref if ref else float('nan'):.2f} |")
    lines += ["", "Largest difference between the builds' timeseries over the steps, relative to the column's "
              "largest value: " + ", ".join(f"{c} {d:.1e}" for c, d in differences.items()) + ".", ""]
    out = study.ROOT / "doc" / "coupling-build-comparison.md"
    out.write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
