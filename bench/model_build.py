#!/usr/bin/python3
"""The model build (valsalva-model): what it produces from the shared CT, and what its
resolution knobs cost against what they gain.

 1. prm/model/aortic_root_ct.prm on data/ct/: diameters against the published ones, mesh
    quality, closure, wall time; copies the three PNG slices to doc/model-*.png.
 2. The synthetic phantom (prm/model/phantom.prm), whose lumen is known exactly:
    a. the wall's resolution (cells around x cell length), voxel size 1 mm;
    b. the image's voxel size, wall 48 x 0.15 cm.
    Error: the wall's inner surface against the exact lumen surface (mean, max) and the
    diameters against the analytic ones; cost: the build's wall time.
 3. The CT model's leaflet meshes against their cells, following the root's radius as the
    rays sample it (Radius modes 0, no commissure grading: the builder until 20 December 2026)
    or smoothed (the shipped modes 0-4 and commissure grading 0.75): the hexahedra's minimum
    scaled Jacobian, the tetrahedra's worst volume quality and slivers (a build with an
    inverted cell fails), and what the smoothing costs in fit (vertices outside the segmented
    lumen, attachment gap).
Writes doc/model-cost.md and doc/model-cost.png.

    bench/model_build.py   (from the repository root, after scripts/setup)
"""
import json
import platform
import re
import shutil
import subprocess
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

ROOT = Path(__file__).resolve().parent.parent
from study_tools import check_options, executable  # noqa: E402 (bench/ is on the path: the script's folder)
if __name__ == "__main__":
    check_options(__doc__)
MODEL = executable("valsalva-model")
WORK = ROOT / "output" / "bench_model"
# The phantom's analytic diameters: annulus (circle), sinuses (max over z of r(z,0) + r(z,pi),
# printed by tests/image/model_phantom), STJ (circle).
EXACT = {"annulus_diameter": 2.7, "sinus_diameter": 3.4002, "stj_diameter": 3.4}
PUBLISHED = {"annulus_diameter": 2.7, "sinus_diameter": 3.5, "stj_diameter": 3.4}


def build(tag, base, edits):
    text = (ROOT / base).read_text()
    text = re.sub(r"set Folder *=.*", f"set Folder = {WORK / tag}", text)
    for section, entry, value in edits:
        text += f"subsection {section}\n  set {entry} = {value}\nend\n"
    prm = WORK / f"{tag}.prm"
    prm.write_text(text)
    result = subprocess.run([str(MODEL), str(prm)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    if result.returncode != 0:
        return {"failed": result.stderr.strip().splitlines()[-1]}
    return json.loads((WORK / tag / "summary.json").read_text())


def diameter_error(s, reference):
    return max(abs(s[k] / reference[k] - 1) for k in reference)


def main():
    WORK.mkdir(parents=True, exist_ok=True)
    ct = build("ct", "prm/model/aortic_root_ct.prm", [])
    if "failed" in ct:
        raise SystemExit("bench/model_build.py: the CT model failed: " + ct["failed"])
    for view in ("axial", "coronal", "sagittal"):
        shutil.copy(WORK / "ct" / f"model-{view}.png", ROOT / "doc" / f"model-{view}.png")

    walls = []
    for around, length in ((24, 0.3), (48, 0.15), (96, 0.075), (192, 0.0375)):
        s = build(f"wall-{around}", "prm/model/phantom.prm",
                  [("Wall", "Cells around", around), ("Wall", "Cell length", length), ("Output", "Pictures", "false")])
        walls.append((around, length, s))
    voxels = []
    for size in (0.2, 0.1, 0.05):
        s = build(f"voxel-{size}", "prm/model/phantom.prm",
                  [("Image", "Phantom voxel size", size), ("Output", "Pictures", "false")])
        voxels.append((size, s))

    leaflet_meshes = []
    for cells in ("12, 8, 2", "24, 16, 2", "36, 24, 2"):
        for modes, grading in ((0, 0), (4, 0.75)):
            s = build(f"leaflets-{cells.replace(', ', 'x')}-{modes}-{grading}", "prm/model/aortic_root_ct.prm",
                      [("Leaflets", "Cells", cells), ("Leaflets", "Radius modes", modes),
                       ("Leaflets", "Commissure grading", grading), ("Output", "Pictures", "false")])
            leaflet_meshes.append((cells, modes, grading, s))

    lines = ["# The model build: results and cost", "",
             f"`bench/model_build.py` on {platform.node()} ({platform.processor() or platform.machine()}, one "
             "process, Release build). Times are the builds' own (summary.json), each a separate run of "
             "`valsalva-model` in this invocation.", "",
             "## The shared CT (prm/model/aortic_root_ct.prm)", "",
             "| | annulus | sinuses | STJ |", "|---|---|---|---|",
             f"| this build (cm) | {ct['annulus_diameter']:.2f} | {ct['sinus_diameter']:.2f} | {ct['stj_diameter']:.2f} |",
             "| published (cm) | 2.7 | 3.5 | 3.4 |",
             "| difference | " + " | ".join(f"{100 * (ct[k] / PUBLISHED[k] - 1):+.1f} %" for k in PUBLISHED) + " |", "",
             f"Wall {ct['wall_cells']} hexahedra, minimum scaled Jacobian {ct['min_scaled_jacobian']:.3f}; inner surface "
             f"to the segmented lumen's boundary mean {ct['wall_to_lumen_mean']:.3f} cm, max {ct['wall_to_lumen_max']:.3f} "
             f"cm; leaflets 3 x {ct['leaflet_cells']} P2 tetrahedra, closed open area "
             f"{100 * ct['open_area_fraction']:.2f} %, no leaflet vertex more than {ct['leaflet_outside_depth']:.3f} cm "
             f"outside the segmented lumen. **Whole build: {ct['wall_time']['total']:.1f} s.**", "",
             "## The phantom: wall resolution (voxel 1 mm)", "",
             "| cells around x length (cm) | wall cells | inner surface to exact: mean (cm) | max (cm) | "
             "worst diameter error | min scaled Jacobian | build s |", "|---|---|---|---|---|---|---|"]
    for around, length, s in walls:
        if "failed" in s:
            lines.append(f"| {around} x {length} | failed: {s['failed']} | | | | | |")
            continue
        lines.append(f"| {around} x {length} | {s['wall_cells']} | {s['wall_to_exact_mean']:.4f} | "
                     f"{s['wall_to_exact_max']:.4f} | {100 * diameter_error(s, EXACT):.1f} % | "
                     f"{s['min_scaled_jacobian']:.3f} | {s['wall_time']['total']:.1f} |")
    lines += ["", "## The phantom: voxel size (wall 48 x 0.15 cm)", "",
              "| voxel (cm) | inner surface to exact: mean (cm) | max (cm) | annulus | sinuses | STJ | build s |",
              "|---|---|---|---|---|---|---|"]
    for size, s in voxels:
        if "failed" in s:
            lines.append(f"| {size} | failed: {s['failed']} | | | | | |")
            continue
        lines.append(f"| {size} | {s['wall_to_exact_mean']:.4f} | {s['wall_to_exact_max']:.4f} | "
                     + " | ".join(f"{100 * (s[k] / EXACT[k] - 1):+.1f} %" for k in EXACT)
                     + f" | {s['wall_time']['total']:.1f} |")
    lines += ["", "## The CT model's leaflets: cells and the radius they follow", "",
              "Radius modes 0 and grading 0: the leaflets follow the rays as sampled, linear between them; 4 and "
              "0.75: the shipped smoothing (doc/model.md). Quality of the worst of the three leaflets.", "",
              "| cells across, up, through | radius modes | commissure grading | tetrahedra per leaflet | hexahedra: "
              "min scaled Jacobian | tetrahedra: min volume quality | median | slivers below 0.01 | closed open area | "
              "deepest vertex outside the lumen (cm) | largest attachment gap (cm) | build s |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for cells, modes, grading, s in leaflet_meshes:
        if "failed" in s:
            lines.append(f"| {cells} | {modes} | {grading} | failed: {s['failed']} | | | | | | | | |")
            continue
        lines.append(f"| {cells} | {modes} | {grading} | {s['leaflet_cells']} | {s['leaflet_min_scaled_jacobian']:.3f} | "
                     f"{s['leaflet_min_volume_quality']:.4f} | {s['leaflet_median_volume_quality']:.3f} | "
                     f"{s['leaflet_slivers']} | {100 * s['open_area_fraction']:.3f} % | {s['leaflet_outside_depth']:.3f} | "
                     f"{s['leaflet_attachment_gap']:.3f} | {s['wall_time']['total']:.1f} |")
    lines += ["", "![error against wall time](model-cost.png)", "",
              "Reading: the wall's error is set by the sections' spacing and the number of rays until it "
              "reaches the segmentation's own error (a fraction of a voxel); past that, finer walls cost "
              "time and cells (and fluid resolution to resolve them) for nothing. The image's voxel size "
              "sets the diameters' accuracy. A build that fails is listed with the builder's message.", "",
              "The leaflets: following the rays as sampled, the plate offset along the mid-surface's normal folds "
              "at the kinks of the linear interpolation and the segmentation's noise (several mm between "
              "neighbouring rays at the annulus) once its cells are short enough; the smoothed radius and the "
              "commissure grading keep every mesh here uninverted and take out the slivers at the commissures, "
              "for a looser fit to the ragged annulus (the deepest vertex outside the lumen and the widest "
              "attachment gap both lie 0.1 cm above the annulus)."]
    (ROOT / "doc" / "model-cost.md").write_text("\n".join(lines) + "\n")

    walls = [w for w in walls if "failed" not in w[2]]
    voxels = [v for v in voxels if "failed" not in v[1]]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.loglog([s["wall_time"]["total"] for _, _, s in walls], [s["wall_to_exact_mean"] for _, _, s in walls], "o-",
              label="wall resolution (1 mm voxels)")
    ax.loglog([s["wall_time"]["total"] for _, s in voxels], [s["wall_to_exact_mean"] for _, s in voxels], "s-",
              label="voxel size (wall 48 x 0.15)")
    for around, length, s in walls:
        ax.annotate(f"{around}", (s["wall_time"]["total"], s["wall_to_exact_mean"]))
    for size, s in voxels:
        ax.annotate(f"{size} cm", (s["wall_time"]["total"], s["wall_to_exact_mean"]))
    ax.set_xlabel("build wall time (s)")
    ax.set_ylabel("mean |wall - exact lumen surface| (cm)")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(ROOT / "doc" / "model-cost.png", dpi=100)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
