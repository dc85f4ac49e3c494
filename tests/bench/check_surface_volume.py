#!/usr/bin/python3
"""bench/surface_volume.py, which gives the closed leaflets' share of the inlet's backflow in
bench/demo_3d_sealing.py, on a plate [0,1] x [0,1] x [0,0.1] of N x N cubes, each split into six
tetrahedra, with each cell's points written apart as deal.II's outputs do. Expected values, all
analytic: the boundary has 4 N^2 + 8 N triangles, oriented outward, so that they enclose the
plate's volume 0.1; the down-facing ones are the 2 N^2 of the bottom; displaced by
u_z = a + b x + c y (linear) the volume below them grows by a + b/2 + c/2, exactly; displaced by the
bubble u_z = -16 s x (1-x) y (1-y) it changes by -16 s / 36, with an error that falls as N^-2 (flat
triangles on a quadratic surface)."""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
from surface_volume import boundary_triangles, enclosed_volume, facing_down, volume_below  # noqa: E402
from checks import check, exit_status  # noqa: E402

# The six tetrahedra of a cube along its 0-7 diagonal (corner k at (k & 1, k >> 1 & 1, k >> 2 & 1)).
KUHN = ((0, 1, 3, 7), (0, 1, 5, 7), (0, 2, 3, 7), (0, 2, 6, 7), (0, 4, 5, 7), (0, 4, 6, 7))


def plate(n, thickness=0.1):
    """Points (each cell's apart) and tetrahedra of the plate."""
    points, cells = [], []
    for i in range(n):
        for j in range(n):
            corner = [((i + (k & 1)) / n, (j + (k >> 1 & 1)) / n, (k >> 2 & 1) * thickness) for k in range(8)]
            for tet in KUHN:
                cells.append(list(range(len(points), len(points) + 4)))
                points += [corner[k] for k in tet]
    return np.array(points), np.array(cells)


for n in (4, 8):
    reference, tets = plate(n)
    triangles = boundary_triangles(reference, tets)
    check(f"N = {n}: boundary triangles", len(triangles), 4 * n * n + 8 * n, 0)
    check(f"N = {n}: enclosed volume", enclosed_volume(reference, triangles), 0.1, 1e-12)
    bottom = facing_down(reference, triangles)
    check(f"N = {n}: down-facing triangles", len(bottom), 2 * n * n, 0)
    x, y = reference[:, 0], reference[:, 1]
    linear = reference.copy()
    linear[:, 2] += 0.03 - 0.02 * x + 0.05 * y
    check(f"N = {n}: linear displacement", volume_below(linear, bottom) - volume_below(reference, bottom),
          0.03 - 0.01 + 0.025, 1e-12)

errors = []
for n in (8, 16, 32):
    reference, tets = plate(n)
    bottom = facing_down(reference, boundary_triangles(reference, tets))
    x, y = reference[:, 0], reference[:, 1]
    bubble = reference.copy()
    bubble[:, 2] -= 16 * 0.02 * x * (1 - x) * y * (1 - y)
    errors.append(volume_below(bubble, bottom) - volume_below(reference, bottom) + 16 * 0.02 / 36)
    print(f"N = {n}: bubble volume error {errors[-1]:.3e}")
for coarse, fine in zip(errors, errors[1:]):
    check("bubble: convergence rate", np.log2(abs(coarse / fine)), 2.0, 0.1)

exit_status()
