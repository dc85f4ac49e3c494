#!/usr/bin/python3
"""Average GMRES iterations per time step of the block preconditioner against mesh and dt.

Runs prm/benchmarks/cylinder_2d2.prm (Schaefer-Turek 2D-2, Re 100) with Q2/Q1 for 40 steps from
rest at 1, 2 and 3 global refinements and dt = 0.01, 0.005, 0.0025, 0.00125, twice: with the
shipped setting (Velocity block solver = automatic: ILU(0) on the velocity block while the
diffusion number (mu + gamma) dt / (rho alpha0 h^2) is at most 0.5, AMG with ILU smoothing above) and with AMG
forced, both with the Cahouet-Chabard Schur complement (Pressure Laplacian = automatic: the
assembled one here), and a third time with the shipped velocity block and Pressure Laplacian =
algebraic (B D^{-1} B^T). A last row adds hanging nodes: 2
refinements with the wake box x 0.26-1.2 refined once more. Reports the average iterations and
the fluid-solve seconds per step, the largest cell CFL number and the diffusion number of each run.

    bench/preconditioner_iterations.py       (from the repository root, after scripts/setup)
    VALSALVA_BINARY=/path/to/valsalva bench/preconditioner_iterations.py   (another build)

Writes doc/preconditioner-iterations.md.
"""
import csv
import json
import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
from study_tools import check_options, executable  # noqa: E402 (bench/ is on the path: the script's folder)
if __name__ == "__main__":
    check_options(__doc__)
VALSALVA = executable("valsalva")
WORK = ROOT / "output" / "bench_preconditioner"
STEPS = 40


WAKE_BOX = """
subsection Adaptive refinement
  set Enabled       = true
  set Indicator     = none
  set Minimum level = 2
  set Maximum level = 3
  set Interval      = 100000
  set Regions       = 0.26, 0 : 1.2, 0.41
end
"""


def run(refinements, dt, solver, wake_box=False, laplacian="automatic"):
    name = (f"r{refinements}{'_box' if wake_box else ''}_dt{dt}_{solver}"
            + ("" if laplacian == "automatic" else f"_{laplacian}"))
    text = (ROOT / "prm/benchmarks/cylinder_2d2.prm").read_text()
    text = re.sub(r"set Output directory *=.*", f"set Output directory = {WORK / name}", text)
    text = re.sub(r"set Global refinements *=.*", f"set Global refinements = {refinements}", text)
    text = re.sub(r"set Time step *=.*", f"set Time step  = {dt}", text)
    text = re.sub(r"set End time *=.*", f"set End time   = {STEPS * dt}", text)
    text = re.sub(r"set Field output interval *=.*", "set Field output interval = 0", text)
    text = re.sub(r"set Velocity degree *=.*", "set Velocity degree = 2", text)
    text = text.replace("subsection Fluid\n", "subsection Fluid\n  subsection Linear solver\n"
                        f"    set Velocity block solver = {solver}\n"
                        f"    set Pressure Laplacian = {laplacian}\n  end\n", 1)
    if wake_box:
        text += WAKE_BOX
    scene = WORK / f"{name}.prm"
    scene.write_text(text)
    status = subprocess.run([str(VALSALVA), str(scene)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode
    summary = json.loads((WORK / name / "summary.json").read_text())
    with open(WORK / name / "timeseries.csv") as f:
        cfl = max(float(r["cfl"]) for r in csv.DictReader(f))
    iterations = summary["average_linear_iterations"] if status == 0 else None
    seconds_per_step = summary["wall_time_by_phase"]["fluid solve"] / STEPS
    methods = "+".join(k.replace("solves_with_velocity_preconditioner_", "") for k in summary
                       if k.startswith("solves_with_velocity_preconditioner_"))
    return (summary["dofs"], iterations, cfl, summary["robust_preconditioner_fallbacks"], seconds_per_step,
            summary.get("diffusion_number", float("nan")), methods)


def table(solver, dts, laplacian="automatic"):
    lines = ["| refinements | DoFs | " + " | ".join(f"dt = {dt}" for dt in dts) + " |",
             "|---|---|" + "---|" * len(dts)]
    for r, wake_box in ((1, False), (2, False), (3, False), (2, True)):
        cells = []
        dofs = 0
        for dt in dts:
            dofs, iterations, cfl, fallbacks, seconds, diffusion, methods = run(r, dt, solver, wake_box, laplacian)
            text = "diverged" if iterations is None else f"{iterations:.1f}, {seconds:.3f} s"
            cells.append(f"{text} (CFL {cfl:.2f}, d {diffusion:.3g}, {methods}"
                         + (f", {fallbacks} fallbacks)" if fallbacks else ")"))
            print(solver, laplacian, r, wake_box, dt, dofs, iterations, cfl, diffusion, methods, fallbacks, seconds, flush=True)
        label = f"{r}, wake box at {r + 1}" if wake_box else f"{r}"
        lines.append(f"| {label} | {dofs} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    dts = [0.01, 0.005, 0.0025, 0.00125]
    automatic = table("automatic", dts)
    amg = table("amg", dts)
    algebraic = table("automatic", dts, "algebraic")
    (ROOT / "doc" / "preconditioner-iterations.md").write_text(
        "# Block preconditioner: GMRES iterations per time step\n\n"
        f"Produced by `bench/preconditioner_iterations.py`: Schaefer-Turek 2D-2 (Re 100), Q2/Q1, "
        f"{STEPS} steps from rest, 1 MPI rank, relative tolerance 1e-8. Each entry: average GMRES "
        "iterations per step and fluid-solve wall time per step (largest cell CFL number of the run; "
        "diffusion number d = (mu + gamma) dt / (rho alpha0 h^2) on the shortest cell edge, gamma = 0 here; the velocity block "
        "methods that served its solves; solves that failed within 200 iterations and were redone "
        "with the next more robust method, if any). The iterations of a failed first attempt are "
        "not counted. \"diverged\": GMRES failed with every method; the CFL number is then the "
        "largest reached before the failure.\n\n"
        "## Velocity block solver = automatic (the shipped setting)\n\n" + automatic + "\n\n"
        "## Velocity block solver = amg\n\n" + amg + "\n\n"
        "## Velocity block solver = automatic, Pressure Laplacian = algebraic\n\n"
        "L_p = B D^{-1} B^T (D the lumped velocity mass) instead of the assembled pressure Laplacian "
        "(the shipped choice without an excluded region).\n\n" + algebraic + "\n")
    print(f"wrote {ROOT / 'doc' / 'preconditioner-iterations.md'}")


if __name__ == "__main__":
    main()
