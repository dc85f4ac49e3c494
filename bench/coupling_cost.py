#!/usr/bin/python3
"""Cost per time step of a coupled scene, split into fluid solve, forces, spreading,
interpolation, points and search, and refinement, side by side with the same fluid scene
without the structure (Effects = fluid) run in the same invocation.

Scenes: the relaxing ring in 2D (prm/benchmarks/relaxing_ring_2d.prm, 40 steps, h = 1/64, and the
same on the band-refined mesh: 8 x 8 coarse cells refined to level 5 around the ring) and the
elastic shell in 3D (prm/benchmarks/elastic_shell_3d.prm at 8^3 cells, 3 steps). Writes
doc/coupling-cost.md.

    bench/coupling_cost.py   (from the repository root, after scripts/setup)
"""
import json
import platform
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))
from study_tools import check_options, executable, short_variant  # noqa: E402
if __name__ == "__main__":
    check_options(__doc__)

VALSALVA = executable("valsalva")
WORK = ROOT / "output" / "bench_coupling_cost"
PHASES = ["fluid solve", "coupling: forces", "coupling: spreading", "coupling: interpolation",
          "coupling: points and search", "refinement", "output", "diagnostics"]


def variant(base, tag, steps, dt, edits, fluid_only):
    text = short_variant((ROOT / base).read_text(), WORK / tag, steps * dt, edits)
    if fluid_only:
        text = re.sub(r"set Effects *=.*", "set Effects          = fluid", text)
    return text


def run(tag, text):
    prm = WORK / f"{tag}.prm"
    prm.write_text(text)
    subprocess.run([str(VALSALVA), str(prm)], check=True, stdout=subprocess.DEVNULL)
    return json.loads((WORK / tag / "summary.json").read_text())


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    band = [("0 : 1 : true\n    set Global refinements  = 5", "0 : 1 : true\n    set Global refinements  = 3"),
            ("subsection Coupling\n", "subsection Coupling\n  set Band refinement level = 5\n  set Band interval = 10\n")]
    small_3d = [("    set Global refinements  = 4", "    set Global refinements  = 3"),
                ("      set Global refinements  = 2", "      set Global refinements  = 1")]
    cases = [("2D ring, uniform 32 x 32 cells", "prm/benchmarks/relaxing_ring_2d.prm", 40, 5e-4, []),
             ("2D ring, band to level 5 on 8 x 8 cells", "prm/benchmarks/relaxing_ring_2d.prm", 40, 5e-4, band),
             ("3D shell, 8^3 cells", "prm/benchmarks/elastic_shell_3d.prm", 3, 1e-3, small_3d)]
    lines = ["# Cost per time step of the immersed coupling", "",
             f"`bench/coupling_cost.py` on {platform.node()} ({platform.processor() or platform.machine()}, 1 MPI rank, "
             "Release build). Each coupled run is paired with the same scene as fluid only (Effects = fluid), run "
             "in the same invocation. Seconds per time step, from summary.json's wall_time_by_phase.", "",
             "| scene | run | cells | DoFs | Lagrangian points | steps | " + " | ".join(PHASES) + " | total per step |",
             "|---|---|---|---|---|---|" + "---|" * (len(PHASES) + 1)]
    for name, base, steps, dt, edits in cases:
        for fluid_only in [True, False]:
            tag = re.sub(r"[^A-Za-z0-9]+", "_", name) + ("_fluid" if fluid_only else "_coupled")
            s = run(tag, variant(base, tag, steps, dt, edits, fluid_only))
            phases = s["wall_time_by_phase"]
            points = s["coupled_parts"][0]["lagrangian_points"] if "coupled_parts" in s else 0
            per_step = [phases.get(p, 0.0) / steps for p in PHASES]
            lines.append(f"| {name} | {'fluid only' if fluid_only else 'coupled'} | {s['cells']} | {s['dofs']} | {points} | "
                         f"{steps} | " + " | ".join(f"{v:.3f}" for v in per_step) + f" | {s['wall_time'] / steps:.3f} |")
            print(lines[-1], flush=True)
    (ROOT / "doc" / "coupling-cost.md").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
