"""The volume of blood a solid's faces displace along z, from the solid's tetrahedral mesh.

For the closed leaflets: the inlet reads their bulging toward the LV as backflow though no blood
passes the valve. The LV side of the leaflets is bounded above by their down-facing faces, and the
volume between those faces and the plane z = 0 is -int z n_z dA over them (n the solid's outward
normal; exact for flat triangles, whose z is linear). Its change between two outputs is the
blood the faces pushed toward the aorta (+) or toward the LV (-), whatever the shape of the
motion. Faces whose normal is horizontal (the leaflets' edges, where they meet) add nothing."""
import numpy as np

# Each tetrahedron's faces as (three vertices, the vertex opposite).
FACES = ((1, 2, 3, 0), (0, 2, 3, 1), (0, 1, 3, 2), (0, 1, 2, 3))


def boundary_triangles(reference, tetrahedra, decimals=7):
    """The mesh's boundary triangles, (faces, 3) indices into the points, ordered so that their
    normal points out of the solid. Points that coincide (to `decimals` places) in the reference
    configuration are one vertex: the outputs write each cell's points apart."""
    _, vertex = np.unique(np.round(reference, decimals), axis=0, return_inverse=True)
    vertex = vertex.reshape(-1)
    triangles = np.concatenate([tetrahedra[:, list(f[:3])] for f in FACES])
    opposite = np.concatenate([tetrahedra[:, f[3]] for f in FACES])
    _, first, count = np.unique(np.sort(vertex[triangles], axis=1), axis=0, return_index=True, return_counts=True)
    outer = first[count == 1]
    triangles, opposite = triangles[outer], opposite[outer]
    a, b, c = (reference[triangles[:, i]] for i in range(3))
    inward = np.einsum("ij,ij->i", np.cross(b - a, c - a), reference[opposite] - a) > 0
    triangles[inward] = triangles[inward][:, [0, 2, 1]]
    return triangles


def z_normal_areas(positions, triangles):
    """Each triangle's area times the z component of its normal (the signed area of its
    projection on a plane z = constant)."""
    a, b, c = (positions[triangles[:, i]] for i in range(3))
    return 0.5 * np.cross(b - a, c - a)[:, 2]


def facing_down(reference, triangles):
    """The triangles whose outward normal points to -z in the reference configuration."""
    return triangles[z_normal_areas(reference, triangles) < 0]


def volume_below(positions, triangles):
    """-int z n_z dA over the (outward oriented) triangles: for faces that face down, the volume
    between them and the plane z = 0 (negative where they lie below it)."""
    mean_z = positions[triangles].mean(axis=1)[:, 2]
    return -float((z_normal_areas(positions, triangles) * mean_z).sum())


def enclosed_volume(positions, triangles):
    """The volume a closed, outward oriented triangulation encloses (divergence theorem)."""
    a, b, c = (positions[triangles[:, i]] for i in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6)
