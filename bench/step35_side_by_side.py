#!/usr/bin/python3
"""Valsalva next to deal.II's tutorial step-35, on the same mesh, time step and flow.

step-35 (a Q2/Q1 projection method, its source from Debian's libdeal.ii-doc package) is copied
into build/bench/step-35 and built there (Release); nothing of it is committed. Both programs run
the flow step-35 ships: Re 100 past a cylinder of diameter 1 in a 22 x 4.1 channel (the
Schaefer-Turek 2D-2 geometry scaled by 10), step-35's mesh nsbench2.inp, the inflow parabola as
initial condition, dt = 0.005. Valsalva runs bench/scenes/step35_cylinder.prm.

Per case both programs run to T_short and to T_long, each run three times (the shortest wall
time counts, the least disturbed by other load); the time per step is
(wall(T_long) - wall(T_short)) / (steps(T_long) - steps(T_short)), which removes start-up, mesh
and matrix set-up and output from the figure. Peak resident memory is the peak of the T_long
run (getrusage of the child). Both run on one core (one MPI rank, one thread).

Accuracy: the pressure difference dp = p(1.5, 2) - p(2.5, 2) between the front and back of the
cylinder at T_long, for both programs, against a reference computed in the same invocation by
Valsalva one refinement finer with half the time step.

    bench/step35_side_by_side.py [--quick]   (from the repository root, after scripts/setup)

Writes doc/step35-comparison.md (the table that doc/performance.md quotes).
"""
import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
from study_tools import check_options, executable  # noqa: E402 (bench/ is on the path: the script's folder)
if __name__ == "__main__":
    check_options(__doc__, flags=("--quick",))
VALSALVA = executable("valsalva")
STEP35_SOURCE = Path("/usr/share/doc/libdeal.ii-doc/examples/step-35")
STEP35_BUILD = ROOT / "build" / "bench" / "step-35"
WORK = ROOT / "output" / "bench_step35"
DT = 0.005
FRONT, BACK = (1.5, 2.0), (2.5, 2.0)
SERIAL = dict(os.environ, DEAL_II_NUM_THREADS="1", OMP_NUM_THREADS="1")


REPEATS = 3


def timed_run(command, cwd, repeats=REPEATS):
    """Runs command REPEATS times; returns (the shortest wall seconds, peak resident memory in
    MB). The shortest of several runs is the least disturbed by other load on the machine."""
    walls, memory = [], 0.0
    for _ in range(repeats):
        start = time.perf_counter()
        with open(cwd / "stdout.log", "w") as log:
            process = subprocess.Popen(command, cwd=cwd, stdout=log, stderr=subprocess.STDOUT, env=SERIAL)
            _, status, usage = os.wait4(process.pid, 0)
        walls.append(time.perf_counter() - start)
        if status != 0:
            sys.exit(f"{command[0]} failed in {cwd}; see {cwd / 'stdout.log'}")
        memory = max(memory, usage.ru_maxrss / 1024.0)
    return min(walls), memory


def machine_name():
    """The CPU model, for the reports' first line."""
    return subprocess.run(["sh", "-c", "grep -m1 'model name' /proc/cpuinfo | cut -d: -f2"],
                          capture_output=True, text=True).stdout.strip()


def build_step35():
    if (STEP35_BUILD / "step-35").exists():
        return
    if not STEP35_SOURCE.exists():
        sys.exit(f"{STEP35_SOURCE} is missing: apt-get install libdeal.ii-doc")
    shutil.rmtree(STEP35_BUILD, ignore_errors=True)
    shutil.copytree(STEP35_SOURCE, STEP35_BUILD)
    subprocess.run(["cmake", "-DCMAKE_BUILD_TYPE=Release", "."], cwd=STEP35_BUILD, check=True,
                   stdout=subprocess.DEVNULL)
    subprocess.run(["make", "-j2"], cwd=STEP35_BUILD, check=True, stdout=subprocess.DEVNULL)


def read_vtk_pressure(path, points):
    """Pressure at the output vertices nearest to @p points in a legacy ASCII VTK file."""
    tokens = path.read_text().split()
    i = tokens.index("POINTS")
    n = int(tokens[i + 1])
    xyz = [tuple(float(v) for v in tokens[i + 3 + 3 * k: i + 5 + 3 * k]) for k in range(n)]
    j = tokens.index("p", tokens.index("POINT_DATA"))
    while tokens[j - 1] != "SCALARS":
        j = tokens.index("p", j + 1)
    start = tokens.index("default", j) + 1
    values = [float(v) for v in tokens[start: start + n]]
    result = []
    for x, y in points:
        k = min(range(n), key=lambda m: (xyz[m][0] - x) ** 2 + (xyz[m][1] - y) ** 2)
        result.append(values[k])
    return result


def run_step35(refinements, end_time, keep_output=False, dt=DT, repeats=REPEATS):
    case = WORK / (f"step35_r{refinements}_T{end_time}" + ("" if dt == DT else f"_dt{dt}"))
    shutil.rmtree(case, ignore_errors=True)
    case.mkdir(parents=True)
    shutil.copy(STEP35_BUILD / "nsbench2.inp", case)
    prm = (STEP35_BUILD / "parameter-file.prm").read_text()
    prm = re.sub(r"set final_time *=.*", f"set final_time   = {end_time}", prm)
    prm = re.sub(r"set dt *=.*", f"set dt = {dt}", prm)
    prm = re.sub(r"set n_of_refines *=.*", f"set n_of_refines = {refinements}", prm)
    prm = re.sub(r"set output_interval *=.*", "set output_interval = 1000000", prm)
    (case / "parameter-file.prm").write_text(prm)
    wall, memory = timed_run([str(STEP35_BUILD / "step-35")], case, repeats)
    steps = int(round(end_time / dt))
    dp = None
    if keep_output:
        front, back = read_vtk_pressure(case / f"solution-{steps:05d}.vtk", [FRONT, BACK])
        dp = front - back
    return wall, memory, steps, dp


def run_valsalva(refinements, end_time, dt=DT, repeats=REPEATS):
    case = WORK / f"valsalva_r{refinements}_T{end_time}_dt{dt}"
    shutil.rmtree(case, ignore_errors=True)
    case.mkdir(parents=True)
    text = (ROOT / "bench/scenes/step35_cylinder.prm").read_text()
    text = re.sub(r"set Output directory *=.*", f"set Output directory = {case / 'output'}", text)
    text = re.sub(r"set Global refinements *=.*", f"set Global refinements = {refinements}", text)
    text = re.sub(r"set End time *=.*", f"set End time   = {end_time}", text)
    text = re.sub(r"set Time step *=.*", f"set Time step  = {dt}", text)
    (case / "scene.prm").write_text(text)
    wall, memory = timed_run([str(VALSALVA), str(case / "scene.prm")], case, repeats)
    summary = json.loads((case / "output" / "summary.json").read_text())
    return wall, memory, summary["steps"], summary["pressure_difference"], summary


def main():
    quick = "--quick" in sys.argv
    refinements = (2,) if quick else (2, 3)
    t_short, t_long = (0.05, 0.2) if quick else (0.1, 0.6)
    WORK.mkdir(parents=True, exist_ok=True)
    build_step35()
    rows = []
    for r in refinements:
        s_short = run_step35(r, t_short)
        s_long = run_step35(r, t_long, keep_output=True)
        v_short = run_valsalva(r, t_short)
        v_long = run_valsalva(r, t_long)
        reference = run_valsalva(r + 1, t_long, DT / 2, repeats=1)
        dp_ref = reference[3]
        s_step = (s_long[0] - s_short[0]) / (s_long[2] - s_short[2])
        v_step = (v_long[0] - v_short[0]) / (v_long[2] - v_short[2])
        row = dict(refinements=r, cells=v_long[4]["cells"], dofs=v_long[4]["dofs"],
                   step35_step=s_step, valsalva_step=v_step, speedup=s_step / v_step,
                   step35_memory=s_long[1], valsalva_memory=v_long[1],
                   memory_ratio=v_long[1] / s_long[1], step35_dp=s_long[3], valsalva_dp=v_long[3],
                   reference_dp=dp_ref, step35_error=abs(s_long[3] - dp_ref) / abs(dp_ref),
                   valsalva_error=abs(v_long[3] - dp_ref) / abs(dp_ref),
                   valsalva_iterations=v_long[4]["average_linear_iterations"])
        rows.append(row)
        print(json.dumps(row), flush=True)
    lines = [
        "| refinements | cells | DoFs (u+p) | s/step step-35 | s/step Valsalva | speed-up | "
        "peak MB step-35 | peak MB Valsalva | memory ratio | Δp step-35 | Δp Valsalva | Δp reference | "
        "rel. error step-35 | rel. error Valsalva | GMRES its/step |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for w in rows:
        lines.append(
            f"| {w['refinements']} | {w['cells']} | {w['dofs']} | {w['step35_step']:.4f} | "
            f"{w['valsalva_step']:.4f} | {w['speedup']:.2f} | {w['step35_memory']:.0f} | "
            f"{w['valsalva_memory']:.0f} | {w['memory_ratio']:.2f} | {w['step35_dp']:.5f} | "
            f"{w['valsalva_dp']:.5f} | {w['reference_dp']:.5f} | {w['step35_error']:.2e} | "
            f"{w['valsalva_error']:.2e} | {w['valsalva_iterations']:.1f} |")
    machine = machine_name()
    (ROOT / "doc" / "step35-comparison.md").write_text(
        "# Valsalva next to deal.II step-35\n\n"
        f"Produced by `bench/step35_side_by_side.py{' --quick' if quick else ''}` on {machine}, "
        f"one core each; dt = {DT}, steps between T = {t_short} and T = {t_long} timed; "
        f"Δp at T = {t_long}; reference: Valsalva one refinement finer, dt = {DT / 2}.\n\n"
        + "\n".join(lines) + "\n")
    print(f"wrote {ROOT / 'doc' / 'step35-comparison.md'}")


if __name__ == "__main__":
    main()
