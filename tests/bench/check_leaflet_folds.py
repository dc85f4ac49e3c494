#!/usr/bin/python3
"""bench/leaflet_folds.py's measures, on tetrahedra whose values are known in closed form:
- the volume ratio, deformed over reference, of a tetrahedron: 1 under a rigid rotation, -1 under a
  reflection (its vertices crossed: folded), s^3 under a uniform scaling by s;
- the volume quality 6 sqrt(2) V / l_rms^3: 1 for the regular tetrahedron (any size), 0 for a flat one,
  and for a Kuhn tetrahedron of the unit cube (V = 1/6, edges 1, 1, 1, sqrt 2, sqrt 2, sqrt 3, so
  l_rms^2 = 10/6) sqrt 2 / (5/3)^(3/2) = 0.6573;
- the boundary vertices of a Gmsh 2.2 file, by physical tag, and where_folded's count of the folded
  elements that touch each boundary, on a file written here by hand: two tetrahedra sharing a face,
  one tagged triangle on each."""
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
from leaflet_folds import boundary_vertices, volume_quality, volumes, where_folded  # noqa: E402
from checks import check, exit_status, verdict  # noqa: E402

REGULAR = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
KUHN = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 1, 1]], dtype=float)


def ratio(points, deformed):
    return volumes(deformed, np.array([[0, 1, 2, 3]]))[0] / volumes(points, np.array([[0, 1, 2, 3]]))[0]


angle = 0.7
rotation = np.array([[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0], [0, 0, 1]])
check("ratio under a rotation", ratio(KUHN, KUHN @ rotation.T), 1.0, 1e-12)
check("ratio under a reflection z -> -z", ratio(KUHN, KUHN * [1, 1, -1]), -1.0, 1e-12)
check("ratio under a scaling by 1.3", ratio(KUHN, 1.3 * KUHN), 1.3**3, 1e-12)
check("quality of the regular tetrahedron", volume_quality(REGULAR[None])[0], 1.0, 1e-12)
check("quality of the regular tetrahedron, scaled by 0.01", volume_quality(0.01 * REGULAR[None])[0], 1.0, 1e-12)
check("quality of a flat tetrahedron", volume_quality((KUHN * [1, 1, 0])[None])[0], 0.0, 1e-12)
check("quality of a Kuhn tetrahedron", volume_quality(KUHN[None])[0], np.sqrt(2) / (5 / 3) ** 1.5, 1e-12)

# Two tetrahedra, nodes 1-5: (1, 2, 3, 4) and (2, 3, 4, 5); triangle (1, 2, 3) tagged 1, (3, 4, 5) tagged 2.
MSH = """$MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
5
1 0 0 0
2 1 0 0
3 0 1 0
4 0 0 1
5 1 1 1
$EndNodes
$Elements
4
1 2 2 1 1 1 2 3
2 2 2 2 2 3 4 5
3 4 2 0 0 1 2 3 4
4 4 2 0 0 2 3 4 5
$EndElements
"""
with tempfile.TemporaryDirectory() as folder:
    msh = Path(folder) / "two.msh"
    msh.write_text(MSH)
    tagged = boundary_vertices(msh)
    verdict(f"physical tags read: {sorted(tagged)} (expected [1, 2])", sorted(tagged) == [1, 2])
    verdict("tag 1's vertices are nodes 1, 2, 3", np.array_equal(tagged[1], [[0, 0, 0], [1, 0, 0], [0, 1, 0]]))
    nodes = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]], dtype=float)
    tetrahedra = nodes[np.array([[0, 1, 2, 3], [1, 2, 3, 4]])]
    # Only the second tetrahedron folded: it touches tag 2 (nodes 3, 4, 5) and tag 1 (nodes 2, 3).
    lines = where_folded(tetrahedra, np.array([0.5, -0.2]), msh)
    verdict(f"{lines[0]} (expected 1 of 2)", lines[0] == "- 1 of 2 elements folded")
    verdict(f"{lines[1]} (expected attachment 1 (of 2), free edge 1 (of 2))",
            lines[1] == "- touching: attachment 1 (of 2), free edge 1 (of 2)")
exit_status()
