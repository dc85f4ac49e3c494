#!/usr/bin/python3
"""Where a 3D run's leaflets fold: for each leaflet output of a run folder (a bench_demo_3d_beat_*
run, or any run with leaflet-k.pvd) between --from and --to, the smallest volume ratio, deformed
over reference, of the elements' vertex tetrahedra (the output writes each P2 tetrahedron by its
four vertices), where that element's reference centre is, and how many elements are below 0.1.
A ratio at or below 0 means the element's vertices have crossed: its curved P2 edges can still
keep J > 0 at its Gauss points (runs go on through ratios of -0.7), but it is folded. For the
cause of an "element is inverted" stop: which leaflets fold, where, and how it got there.

    bench/leaflet_folds.py [--from 0.3] [--to 0.4] FOLDER [FOLDER ...]
                           (from the repository root; FOLDER holds leaflet-1.pvd, leaflet-2.pvd, ...)

Prints a Markdown table per folder. Reads the VTU files only (seconds per output)."""
import sys
from pathlib import Path

import numpy as np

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


def worst_element(pvtu):
    """The output's smallest deformed / reference vertex-tetrahedron volume ratio, its element's
    reference centre and the number of elements below FOLDED."""
    output = read_output(pvtu)
    reference = output["points"].astype(float)
    ratio = volumes(reference + output["displacement"], output["tetrahedra"]) / volumes(reference, output["tetrahedra"])
    worst = int(np.argmin(ratio))
    return ratio[worst], reference[output["tetrahedra"][worst]].mean(axis=0), int(np.sum(ratio < FOLDED))


def main():
    folders = [Path(a) for a in positional_arguments(("--from", "--to"))]
    for folder in folders:
        run = folder if (folder / "leaflet-1.pvd").exists() else next(folder.glob("*/leaflet-1.pvd")).parent
        print(f"`{run}`: per output, each leaflet's smallest volume ratio (deformed / reference) of an element's "
              f"vertex tetrahedron, that element's reference centre (cm) and the elements below {FOLDED}\n")
        print("| time (s) | " + " | ".join(f"leaflet-{k}" for k in LEAFLETS) + " |")
        print("|---|" + "---|" * len(LEAFLETS))
        outputs = {k: dict(leaflet_outputs(run, k)) for k in LEAFLETS}
        for time in sorted(t for t in outputs[LEAFLETS[0]] if START - 1e-9 <= t <= END + 1e-9):
            cells = []
            for k in LEAFLETS:
                ratio, centre, folded = worst_element(str(run / outputs[k][time]))
                cells.append(f"{ratio:.3f} at ({centre[0]:.2f}, {centre[1]:.2f}, {centre[2]:.2f}), {folded}")
            print(f"| {time:.2f} | " + " | ".join(cells) + " |")
        print()


if __name__ == "__main__":
    main()
