#!/usr/bin/python3
"""Accuracy against cost of the 2D aortic valve (prm/valve_2d.prm) over its first 0.3 s: the
closed valve under the diastolic load, its opening and early systole.

Three fluid resolutions (cells of 0.4, 0.2 and 0.1 cm in the straight channel; the leaflets'
elements follow) and, at 0.2 cm, the leaflet kernels IB_3 and IB_6 against IB_4; same geometry,
materials and dt = 2.5e-5 s. For each run: the forward volume through the valve up to 0.3 s,
the backward (leak) volume while it is closed, the peak flow, the peak leaflet displacement and
elastic energy, and the wall time; the finest run is the reference. Volumes are 2D volumes times
the effective depth D_eff (ml, the scene's header). Writes doc/accuracy-cost-valve-2d.md and
doc/accuracy-cost-valve-2d.png. One run per core, two at a time (--jobs).

    bench/valve_2d_accuracy.py [--reuse] [--jobs N]   (from the repository root, after scripts/setup)
"""
import csv
import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench" / "scenes"))
from valve_2d_scene import EFFECTIVE_DEPTH, valve_2d_scene  # noqa: E402

sys.path.insert(0, str(ROOT / "bench"))
from study_tools import check_options, executable, flow_volumes, option_value, plot_differences_against_time  # noqa: E402
if __name__ == "__main__":
    check_options(__doc__, flags=("--reuse",), values={"--jobs": int})

VALSALVA = executable("valsalva")
WORK = ROOT / "output" / "bench_valve_2d_accuracy"
END = 0.3
RUNS = [  # tag, spacing, kernel
    ("h0.4", 0.4, "IB_4"),
    ("h0.2", 0.2, "IB_4"),
    ("h0.2-IB_3", 0.2, "IB_3"),
    ("h0.2-IB_6", 0.2, "IB_6"),
    ("h0.1", 0.1, "IB_4"),
]
PREFERRED_REFERENCE = "h0.1"


def run(job):
    tag, spacing, kernel = job
    # grad_div 1: the study was run before the scene's grad-div was raised (valve_2d_sealing.py).
    text = valve_2d_scene(spacing=spacing, kernel=kernel, end_time=END, output=str(WORK / tag), output_interval=0,
                          description=f"valve 2D accuracy-cost: {tag}", grad_div=1, position_update="midpoint")
    prm = WORK / f"{tag}.prm"
    summary_file = WORK / tag / "summary.json"
    if not ("--reuse" in sys.argv and prm.exists() and prm.read_text() == text and summary_file.exists()):
        prm.write_text(text)
        subprocess.run([str(VALSALVA), str(prm)], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    summary = json.loads(summary_file.read_text()) if summary_file.exists() else {"status": "missing"}
    row = dict(tag=tag, spacing=spacing, kernel=kernel, status=summary["status"], wall=summary.get("wall_time", 0),
               dofs=summary.get("dofs", 0))
    if summary["status"] != "completed":
        row["error"] = summary.get("error", "no summary").strip()[:200]
        return row
    rows = list(csv.DictReader(open(WORK / tag / "timeseries.csv")))
    t = [float(r["time"]) for r in rows]
    q = [EFFECTIVE_DEPTH * float(r["Q_in"]) for r in rows]
    forward, backward = flow_volumes(t, q)
    row.update(forward=forward, backward=backward, peak_flow=max(q),
               displacement=max(float(r["leaflet-upper_max_displacement"]) for r in rows),
               energy=max(float(r["leaflet-upper_elastic_energy"]) for r in rows))
    return row


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    jobs = option_value("--jobs", int, 2)
    with ThreadPoolExecutor(jobs) as pool:
        rows = list(pool.map(run, RUNS))
    # The finest run is the reference; if it failed, the finest completed one with the default kernel.
    completed = [r for r in rows if r["status"] == "completed" and r["kernel"] == "IB_4"]
    reference = next((r for r in rows if r["tag"] == PREFERRED_REFERENCE and r["status"] == "completed"),
                     min(completed, key=lambda r: r["spacing"]))
    quantities = [("forward", "forward volume (ml)"), ("backward", "leak volume (ml)"), ("peak_flow", "peak flow (ml/s)"),
                  ("displacement", "peak leaflet displacement (cm)"), ("energy", "peak leaflet energy (erg/cm)")]
    lines = ["# Accuracy against cost: the 2D aortic valve", "",
             f"`bench/valve_2d_accuracy.py`: `prm/valve_2d.prm` with grad-div 1 (the scene before its grad-div 10) from t = 0 to {END} s (closed under the diastolic load, "
             "opening, early systole) at three fluid resolutions and three leaflet kernels, dt = 2.5e-5 s, one core per "
             f"run (two runs at a time on the machine of doc/performance.md). Reference: {reference['tag']}, the finest "
             "completed run with IB_4; differences from it in brackets. "
             "Volumes are 2D volumes times D_eff (ml).", "",
             "| run | DoFs | wall time (s) | " + " | ".join(q[1] for q in quantities) + " |",
             "|---|---|---|" + "---|" * len(quantities)]
    for r in rows:
        if r["status"] != "completed":
            lines.append(f"| {r['tag']} | {r['dofs']} | {r['wall']:.0f} | failed: {r.get('error', '')} |" + " |" * (len(quantities) - 1))
            continue
        cells = []
        for key, _ in quantities:
            if reference["status"] == "completed" and r is not reference and reference[key] != 0:
                cells.append(f"{r[key]:.3g} ({100 * (r[key] - reference[key]) / abs(reference[key]):+.0f} %)")
            else:
                cells.append(f"{r[key]:.3g}")
        lines.append(f"| {r['tag']} | {r['dofs']} | {r['wall']:.0f} | " + " | ".join(cells) + " |")
    lines += ["", "![error against wall time](accuracy-cost-valve-2d.png)", ""]
    if reference["status"] == "completed":
        done = [r for r in rows if r["status"] == "completed"]
        plot_differences_against_time(done, reference, [("forward", "forward volume"), ("backward", "leak volume"),
                                                        ("displacement", "leaflet displacement")],
                                      lambda r: r["tag"], ROOT / "doc" / "accuracy-cost-valve-2d.png", "wall time (s)",
                                      reference["tag"])
    (ROOT / "doc" / "accuracy-cost-valve-2d.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
