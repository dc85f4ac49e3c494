#!/usr/bin/python3
"""Mesh convergence and cost of the idealised leaflet under 80 mmHg (prm/structure/leaflet_pressure.prm).

Runs the shipped scene for one parameter set at several meshes (cells across, up, through) and
element kinds, reads summary.json and writes doc/leaflet-refinement.md: max displacement, mean
and max fibre stretch, max von Mises stress, DoFs, load steps, Newton iterations and wall time.
The finest mesh is the reference for the relative differences.

    bench/leaflet_refinement.py [--set "fresh"] [--quick] [--reuse]   (from the repository root, after scripts/setup)

--reuse keeps the results of cases whose scene and completed summary.json are already in output/.
"""
import json
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
from study_tools import check_options, executable, option_value  # noqa: E402 (bench/ is on the path: the script's folder)
# The leaflets' parameter sets (Structure/Part leaflet-k/Parameter set).
PARAMETER_SETS = ("fresh", "fixed 0 mmHg", "fixed 4 mmHg")
if __name__ == "__main__":
    check_options(__doc__, flags=("--quick", "--reuse"), values={"--set": PARAMETER_SETS})
VALSALVA = executable("valsalva")
WORK = ROOT / "output" / "bench_leaflet"


def run(element, cells, parameter_set):
    text = (ROOT / "prm/structure/leaflet_pressure.prm").read_text()
    tag = f"{element}_{cells.replace(', ', 'x')}"
    out = WORK / tag
    text = re.sub(r"set Output directory *=.*", f"set Output directory = {out}", text)
    text = re.sub(r"(set Generator arguments *=.*: *)[0-9]+, *[0-9]+, *[0-9]+", r"\g<1>" + cells, text)
    text = re.sub(r"set Element *=.*", f"set Element = {element}", text)
    text = re.sub(r"set Parameter set *=.*", f"set Parameter set = {parameter_set}", text)
    scene = WORK / f"{tag}.prm"
    summary_file = out / "summary.json"
    if "--reuse" in sys.argv and scene.exists() and scene.read_text() == text and summary_file.exists():
        old = json.loads(summary_file.read_text())
        if old["status"] == "completed":
            return summarise(element, cells, old, None)
        if old["status"] == "failed":
            return dict(element=element, cells=cells, failed=old["error"].strip()[:160], wall=old["wall_time"])
    scene.write_text(text)
    start = time.time()
    result = subprocess.run([str(VALSALVA), str(scene)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    elapsed = time.time() - start
    if result.returncode != 0:
        return dict(element=element, cells=cells, failed=result.stderr.strip().splitlines()[-1][:160], wall=elapsed)
    return summarise(element, cells, json.loads(summary_file.read_text()), elapsed)


def summarise(element, cells, summary, elapsed):
    steps = summary["runs"][0]["parts"][0]["steps"]
    last = steps[-1]
    return dict(element=element, cells=cells, dofs=summary["parts"][0]["dofs"], steps=len(steps),
                newton=sum(s["newton_iterations"] for s in steps),
                wall=elapsed if elapsed is not None else summary["wall_time"],
                d=last["max_displacement_cm"], mean_stretch=last["mean_fibre_stretch"],
                max_stretch=last["max_fibre_stretch"], von_mises=last["max_von_mises_kPa"])


def main():
    parameter_set = option_value("--set", PARAMETER_SETS, "fresh")
    quick = "--quick" in sys.argv
    WORK.mkdir(parents=True, exist_ok=True)
    # P2 is the shipped element; Q2 hexahedra reach finer meshes at the same cost (fewer DoFs
    # per cell, a smaller direct factorisation), so they give the reference.
    cases = [("P2", "6, 4, 1"), ("P2", "12, 8, 1"), ("Q2", "12, 8, 1"), ("Q2", "24, 16, 1")]
    if not quick:
        cases.append(("Q2", "36, 24, 1"))
    rows = []
    for element, cells in cases:
        rows.append(run(element, cells, parameter_set))
        print(rows[-1], flush=True)
    reference = [r for r in rows if "failed" not in r][-1]  # the finest Q2 mesh that reached full load
    lines = [
        "# Idealised leaflet under 80 mmHg: mesh convergence and cost",
        "",
        f"`bench/leaflet_refinement.py --set \"{parameter_set}\"`; scene `prm/structure/leaflet_pressure.prm` "
        "(attachment, commissures and free edge held; stress-free Driessen form, beta 1 MPa). "
        f"Relative differences against the finest Q2 mesh that reached full load ({reference['cells']}). "
        "Wall time of the whole quasi-static run (load stepping, direct solver) on the machine of doc/performance.md.",
        "",
        "| element | cells across, up, through | DoFs | load steps | Newton its | max |d| (cm) | diff | mean fibre stretch | diff | max fibre stretch | max von Mises (kPa) | wall (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if "failed" in r:
            lines.append(f"| {r['element']} | {r['cells']} | | | | did not reach full load: {r['failed']} | | | | | | {r['wall']:.0f} |")
            continue
        lines.append(
            f"| {r['element']} | {r['cells']} | {r['dofs']} | {r['steps']} | {r['newton']} | {r['d']:.4f} | "
            f"{abs(r['d'] - reference['d']) / reference['d']:.2%} | {r['mean_stretch']:.4f} | "
            f"{abs(r['mean_stretch'] - reference['mean_stretch']) / (reference['mean_stretch'] - 1):.2%} of strain | "
            f"{r['max_stretch']:.4f} | {r['von_mises']:.0f} | {r['wall']:.0f} |")
    (ROOT / "doc" / "leaflet-refinement.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
