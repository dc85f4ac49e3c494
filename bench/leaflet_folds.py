#!/usr/bin/python3
"""Where a 3D run's leaflets fold: for each leaflet output of a run folder (a bench_demo_3d_beat_*
run, or any run with leaflet-k.pvd) between --from and --to, the smallest volume ratio, deformed
over reference, of the elements' vertex tetrahedra (the output writes each P2 tetrahedron by its
four vertices), where that element's reference centre is, and how many elements are below 0.1.
A ratio at or below 0 means the element's vertices have crossed: its curved P2 edges can still
keep J > 0 at its Gauss points (runs go on through ratios of -2.2), but it is folded. For the
cause of an "element is inverted" stop: which leaflets fold, where, and how it got there.

    bench/leaflet_folds.py [--from 0.3] [--to 0.4] FOLDER [FOLDER ...]
                           (from the repository root; FOLDER holds leaflet-1.pvd, leaflet-2.pvd, ...)

Prints a Markdown table per folder, then where the elements that folded in it lie: per leaflet,
the elements at or below 0 at some output, how many of them touch each boundary of the leaflet's
mesh (its ids as the model builder writes them: attachment, free edge, ventricular and aortic
faces, commissure ends), and the folded share by the reference tetrahedra's volume quality
6 sqrt(2) V / l_rms^3 (1 regular, as the model's summary), which tells a fold that follows the
mesh's slivers from one that follows the load. Reads the VTU files and the leaflets' Gmsh meshes
that the run's scene names (RUN.prm beside the folder RUN that holds the .pvd files; seconds per output)."""
import re
import sys
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

sys.path.insert(0, str(Path(__file__).resolve().parent))
from study_tools import check_options, option_value, positional_arguments  # noqa: E402
if __name__ == "__main__":
    check_options(__doc__, values={"--from": float, "--to": float}, positional=True)
from leaflet_sweep import LEAFLETS, leaflet_outputs, read_output  # noqa: E402

START = option_value("--from", float, 0.0)
END = option_value("--to", float, np.inf)
FOLDED = 0.1  # an element below this ratio counts as folding


def volumes(points, tetrahedra):
    a, b, c, d = (points[tetrahedra[:, i]] for i in range(4))
    return np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a) / 6


BOUNDARIES = {1: "attachment", 2: "free edge", 3: "ventricular face", 4: "aortic face", 5: "commissure ends"}
QUALITY_BINS = (0, 0.01, 0.05, 0.1, 0.2, np.inf)


def volume_ratios(pvtu):
    """The output's reference tetrahedra (vertex coordinates, n x 4 x 3) and their deformed / reference volume ratios."""
    output = read_output(pvtu)
    reference = output["points"].astype(float)
    ratio = volumes(reference + output["displacement"], output["tetrahedra"]) / volumes(reference, output["tetrahedra"])
    return reference[output["tetrahedra"]], ratio


def worst_element(tetrahedra, ratio):
    """The smallest ratio, its element's reference centre and the number of elements below FOLDED."""
    worst = int(np.argmin(ratio))
    return ratio[worst], tetrahedra[worst].mean(axis=0), int(np.sum(ratio < FOLDED))


def volume_quality(tetrahedra):
    """6 sqrt(2) V / l_rms^3 of each tetrahedron (n x 4 x 3): 1 for a regular one, 0 for a flat one."""
    volume = np.abs(volumes(tetrahedra.reshape(-1, 3), np.arange(4 * len(tetrahedra)).reshape(-1, 4)))
    a, b, c, d = (tetrahedra[:, i] for i in range(4))
    edges = (b - a, c - a, d - a, c - b, d - b, d - c)
    l_rms = np.sqrt(sum(np.einsum("ij,ij->i", e, e) for e in edges) / 6)
    return 6 * np.sqrt(2) * volume / l_rms**3


def leaflet_mesh_file(run, k):
    """The Gmsh file that the run's scene (run.prm beside the run's folder) gives Part leaflet-k."""
    text = (run.parent / f"{run.name}.prm").read_text()
    return Path(re.search(r"set File *= *(\S+)", text[text.index(f"subsection Part leaflet-{k}"):]).group(1))


def boundary_vertices(msh):
    """Per physical tag of a Gmsh 2.2 file's triangles, the coordinates of their vertices."""
    lines = msh.read_text().split("\n")
    first = lines.index("$Nodes") + 2
    coordinates = {int(line.split()[0]): [float(x) for x in line.split()[1:4]]
                   for line in lines[first:first + int(lines[first - 1])]}
    first = lines.index("$Elements") + 2
    tagged = {}
    for line in lines[first:first + int(lines[first - 1])]:
        fields = [int(x) for x in line.split()]
        if fields[1] == 2:  # a triangle: number, type, number of tags, physical tag, ..., its three nodes
            tagged.setdefault(fields[3], set()).update(fields[3 + fields[2]:])
    return {tag: np.array([coordinates[v] for v in sorted(nodes)]) for tag, nodes in tagged.items()}


def where_folded(tetrahedra, smallest_ratio, msh):
    """Markdown lines: the elements whose ratio fell to 0 or below, by the boundaries they touch and by quality."""
    folded = smallest_ratio <= 0
    lines = [f"- {folded.sum()} of {len(folded)} elements folded"]
    if not folded.any():
        return lines
    touching = []
    for tag, points in sorted(boundary_vertices(msh).items()):
        touches = (cKDTree(points).query(tetrahedra.reshape(-1, 3))[0].reshape(-1, 4) < 1e-5).any(axis=1)  # the VTU holds floats
        touching.append(f"{BOUNDARIES.get(tag, f'id {tag}')} {np.sum(folded & touches)} (of {touches.sum()})")
    lines.append("- touching: " + ", ".join(touching))
    quality = volume_quality(tetrahedra)
    shares = [f"{low:g}-{high:g}: {np.sum(folded & (quality >= low) & (quality < high))} of "
              f"{np.sum((quality >= low) & (quality < high))}" for low, high in zip(QUALITY_BINS[:-1], QUALITY_BINS[1:])]
    lines.append("- by volume quality: " + ", ".join(shares) +
                 f"; median {np.median(quality[folded]):.3f} folded, {np.median(quality):.3f} all")
    return lines


def main():
    folders = [Path(a) for a in positional_arguments(("--from", "--to"))]
    for folder in folders:
        run = folder if (folder / "leaflet-1.pvd").exists() else next(folder.glob("*/leaflet-1.pvd")).parent
        print(f"`{run}`: per output, each leaflet's smallest volume ratio (deformed / reference) of an element's "
              f"vertex tetrahedron, that element's reference centre (cm) and the elements below {FOLDED}\n")
        print("| time (s) | " + " | ".join(f"leaflet-{k}" for k in LEAFLETS) + " |")
        print("|---|" + "---|" * len(LEAFLETS))
        outputs = {k: dict(leaflet_outputs(run, k)) for k in LEAFLETS}
        smallest = {}  # per leaflet: its reference tetrahedra and each one's smallest ratio so far
        for time in sorted(t for t in outputs[LEAFLETS[0]] if START - 1e-9 <= t <= END + 1e-9):
            cells = []
            for k in LEAFLETS:
                tetrahedra, ratio = volume_ratios(str(run / outputs[k][time]))
                smallest[k] = (tetrahedra, np.minimum(ratio, smallest[k][1]) if k in smallest else ratio)
                worst, centre, folded = worst_element(tetrahedra, ratio)
                cells.append(f"{worst:.3f} at ({centre[0]:.2f}, {centre[1]:.2f}, {centre[2]:.2f}), {folded}")
            print(f"| {time:.2f} | " + " | ".join(cells) + " |")
        print()
        for k, (tetrahedra, ratio) in smallest.items():
            print(f"leaflet-{k}, its elements at or below 0 at some output above:\n")
            print("\n".join(where_folded(tetrahedra, ratio, leaflet_mesh_file(run, k))) + "\n")


if __name__ == "__main__":
    main()
