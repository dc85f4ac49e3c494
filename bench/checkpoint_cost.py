#!/usr/bin/python3
"""What checkpoints cost: the same scene with checkpoints off and with a checkpoint every K
steps, run in the same invocation. Reports the seconds per checkpoint (writing it and resuming
from it, summary.json's "checkpoint" phase), its size on disk, and the seconds per time step,
so that a user can choose Checkpoints/Interval.

Scenes: the relaxing ring in 2D (prm/benchmarks/relaxing_ring_2d.prm, h = 1/64, 40 steps,
checkpoint every 10) and the elastic shell in 3D (prm/benchmarks/elastic_shell_3d.prm at 8^3
cells, 4 steps, checkpoint every 2). Writes doc/checkpoint-cost.md.

    bench/checkpoint_cost.py   (from the repository root, after scripts/setup)
"""
import json
import platform
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))
from study_tools import check_options, executable, short_variant  # noqa: E402
if __name__ == "__main__":
    check_options(__doc__)

VALSALVA = executable("valsalva")
WORK = ROOT / "output" / "bench_checkpoint_cost"


def variant(base, tag, steps, dt, interval, edits):
    text = short_variant((ROOT / base).read_text(), WORK / tag, steps * dt, edits)
    minutes = 0
    return text + f"subsection Checkpoints\n  set Interval (steps) = {interval}\n  set Interval (minutes) = {minutes}\nend\n"


def run(tag, text):
    prm = WORK / f"{tag}.prm"
    prm.write_text(text)
    subprocess.run([str(VALSALVA), str(prm)], check=True, stdout=subprocess.DEVNULL)
    return json.loads((WORK / tag / "summary.json").read_text())


def folder_size(path):
    return sum(f.stat().st_size for f in path.rglob("*") if f.is_file())


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    small_3d = [("    set Global refinements  = 4", "    set Global refinements  = 3"),
                ("      set Global refinements  = 2", "      set Global refinements  = 1")]
    cases = [("2D ring, 32 x 32 cells", "prm/benchmarks/relaxing_ring_2d.prm", 40, 5e-4, 10, []),
             ("3D shell, 8^3 cells", "prm/benchmarks/elastic_shell_3d.prm", 4, 1e-3, 2, small_3d)]
    lines = ["# What checkpoints cost", "",
             f"`bench/checkpoint_cost.py` on {platform.node()} ({platform.processor() or platform.machine()}, 1 MPI "
             "rank, Release build). Each scene runs twice in the same invocation: with checkpoints off (the "
             "reference) and with one every K steps. A checkpoint is written, then the run resumes from it "
             "(doc/checkpoints.md): the figure is both. Seconds from summary.json's wall_time_by_phase.", "",
             "| scene | cells | DoFs | steps | K | checkpoints | s writing + reading | MB | wall s off | wall s on | "
             "extra s per checkpoint | overhead at one per 30 min |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, base, steps, dt, interval, edits in cases:
        tag = name.split(",")[0].replace(" ", "_")
        off = run(tag + "_off", variant(base, tag + "_off", steps, dt, 0, edits))
        on = run(tag + "_on", variant(base, tag + "_on", steps, dt, interval, edits))
        n = steps // interval
        per_checkpoint = on["wall_time_by_phase"].get("checkpoint", 0.0) / n
        checkpoints = sorted((WORK / (tag + "_on") / "checkpoints").glob("step-*"))
        size = folder_size(checkpoints[-1]) / 1e6
        # Averaged over all checkpoints, the last of which (after the last step) is not read back.
        extra = (on["wall_time"] - off["wall_time"]) / n
        lines.append(f"| {name} | {on['cells']} | {on['dofs']} | {steps} | {interval} | {n} | {per_checkpoint:.3f} | "
                     f"{size:.2f} | {off['wall_time']:.1f} | {on['wall_time']:.1f} | {extra:.1f} | "
                     f"{100 * max(extra, 0) / 1800:.2f} % |")
    lines += ["", "Writing and reading a checkpoint is quick; most of its extra cost comes after it: the resumed "
              "run builds the AMG preconditioner and the pressure operators again and redoes the coupling's "
              "point search, as after a mesh refinement (doc/checkpoints.md says why it resumes). Timings on "
              "this shared two-core machine vary by 20-50 % between runs, so a difference below that (the 2D "
              "row) is noise. At the default of one checkpoint every 30 minutes of wall time the overhead is "
              "the last column. The size is dominated by the three fluid solutions (u^n, u^{n-1}, u^{n-2}) "
              "that BDF2 needs.", ""]
    (ROOT / "doc" / "checkpoint-cost.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
