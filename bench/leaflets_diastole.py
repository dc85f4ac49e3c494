#!/usr/bin/python3
"""The paper's fresh / fixed comparison on the CT model's leaflets, structure only.

Runs prm/leaflets_diastole.prm (the closed leaflets under 80 mmHg on their aortic faces; the
attachment, commissure ends and free edges held) for the three Driessen parameter sets, reads
summary.json and writes doc/leaflets-diastole.md: max displacement, mean and max fibre stretch,
max von Mises stress, min J, load steps, Newton iterations and wall time per set.

    bench/leaflets_diastole.py [--all-leaflets] [--reuse]   (from the repository root, after scripts/setup)

By default only leaflet-1 is solved (the three are the same idealised leaflet mapped into each
sinus; one solve per set costs about ten minutes on one core). --reuse reads a completed
summary.json of the same scene instead of running it again.
"""
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
from study_tools import check_options, executable  # noqa: E402 (bench/ is on the path: the script's folder)
if __name__ == "__main__":
    check_options(__doc__, flags=("--all-leaflets", "--reuse"))
VALSALVA = executable("valsalva")
WORK = ROOT / "output" / "bench_leaflets_diastole"


def scene_text(all_leaflets):
    text = (ROOT / "prm/leaflets_diastole.prm").read_text()
    text = re.sub(r"set Output directory *=.*", f"set Output directory = {WORK}", text)
    if not all_leaflets:
        text = text.replace("set Parts = leaflet-1, leaflet-2, leaflet-3", "set Parts = leaflet-1")
        # drop the other parts' subsections (they run to the Structure subsection's last "end")
        text = text[:text.index("  subsection Part leaflet-2")] + text[text.rindex("end\n"):]
    return text


def run(text):
    scene = WORK / "scene.prm"
    summary_file = WORK / "summary.json"
    if "--reuse" in sys.argv and scene.exists() and scene.read_text() == text and summary_file.exists():
        summary = json.loads(summary_file.read_text())
        if summary["status"] == "completed":
            return summary, summary["wall_time"]
    WORK.mkdir(parents=True, exist_ok=True)
    scene.write_text(text)
    start = time.time()
    subprocess.run([str(VALSALVA), str(scene)], cwd=ROOT, check=True)
    return json.loads(summary_file.read_text()), time.time() - start


def main():
    summary, elapsed = run(scene_text("--all-leaflets" in sys.argv))
    lines = [
        "# The CT model's leaflets under the diastolic load: fresh against fixed",
        "",
        "`bench/leaflets_diastole.py`" + (" --all-leaflets" if "--all-leaflets" in sys.argv else "") +
        "; scene `prm/leaflets_diastole.prm` (80 mmHg on the aortic face; attachment, commissure ends and "
        "free edge held; stress-free Driessen form, beta 1 MPa; P2, Poisson fibres). "
        f"Whole run {elapsed:.0f} s on one core of the machine of doc/performance.md.",
        "",
        "| parameter set | part | load steps | Newton its | max |d| (cm) | mean fibre stretch | max fibre stretch | max von Mises (kPa) | mean J |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for run_ in summary["runs"]:
        for part in run_["parts"]:
            steps = part["steps"]
            last = steps[-1]
            lines.append(
                f"| {run_['parameter_set']} | {part['name']} | {len(steps)} | "
                f"{sum(s['newton_iterations'] for s in steps)} | {last['max_displacement_cm']:.4f} | "
                f"{last['mean_fibre_stretch']:.4f} | {last['max_fibre_stretch']:.4f} | "
                f"{last['max_von_mises_kPa']:.0f} | {last['mean_jacobian']:.4f} |")
    sets = [run_["parameter_set"] for run_ in summary["runs"]]
    folders = [str(WORK / s.replace(" ", "_")) for s in sets]
    subprocess.run([str(ROOT / "scripts" / "render"), "leaflets"] + folders + ["--labels"] + sets +
                   ["--title", "Leaflet under 80 mmHg, deformed shape (ParaView)",
                    "--out", str(ROOT / "doc" / "leaflets-diastole.png")], check=True)
    lines += ["", "The loaded leaflet of each set, seen face on, from its VTU output (`scripts/render leaflets "
              + " ".join(os.path.relpath(f, ROOT) for f in folders) + "`; colours shared by the rows):", "",
              "![displacement, fibre stretch and von Mises stress per set](leaflets-diastole.png)"]
    (ROOT / "doc" / "leaflets-diastole.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
