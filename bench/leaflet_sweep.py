"""What a 3D run's leaflet outputs tell: how much blood the leaflets push toward the aorta between
two of them (by their LV-facing faces, bench/surface_volume.py, and by the rough estimate of the
benches before), the leak windows that follow from it, and how far the leaflets have parted from
the axis. Shared by bench/demo_3d_sealing.py and bench/demo_3d_beat.py."""
import functools

import numpy as np
from scipy.spatial import ConvexHull

import surface_volume
import vtu


LEAFLETS = (1, 2, 3)


def leaflet_outputs(folder, k):
    """leaflet-k's outputs in a run's folder: (time, file name) from its .pvd."""
    return vtu.outputs(folder, f"leaflet-{k}")


def leaflet_shape(folder, time):
    """The three leaflets at their output at `time`: the radius of the disc about the axis (x = y = 0)
    that none covers (their deformed points' smallest distance from it: 0 while they meet there, as
    meshed; pi r^2 is the least geometric orifice once they part), their highest deformed point (z,
    cm), the 99th percentile of their fibre stretch and their largest von Mises stress (kPa)."""
    deformed, stretch, stress = [], [], []
    for k in LEAFLETS:
        name = next(name for t, name in leaflet_outputs(folder, k) if abs(t - time) < 1e-9)
        output = read_output(str(folder / name))
        deformed.append(output["points"] + output["displacement"])
        stretch.append(output["fibre_stretch"])
        stress.append(output["von_Mises_kPa"])
    deformed = np.vstack(deformed)
    return dict(free_radius=float(np.hypot(deformed[:, 0], deformed[:, 1]).min()), top=float(deformed[:, 2].max()),
                stretch=float(np.percentile(np.concatenate(stretch), 99)), von_mises=float(np.concatenate(stress).max()))


@functools.lru_cache(maxsize=None)
def read_output(pvtu):
    """One output's pieces with their cells, read once: each window's end is the next one's start."""
    return vtu.read_tetrahedra(pvtu.replace(".pvtu", ".*.vtu"))


@functools.lru_cache(maxsize=None)
def ventricular_faces(pvtu):
    """The leaflet's boundary triangles that face the LV (down, -z) in the reference configuration."""
    output = read_output(pvtu)
    reference = output["points"].astype(float)
    return surface_volume.facing_down(reference, surface_volume.boundary_triangles(reference, output["tetrahedra"]))


def leaflet_sweep(folder, since, until):
    """How much blood the leaflets push toward the aorta between their first output at or after
    `since` and their last at or before `until`: (t0, t1, ml by their faces, ml rough), negative when they bulge further
    toward the LV (which the inlet reads as backflow without any passing the valve). By their faces: the
    change of the volume between their LV-facing faces and the annulus plane (bench/surface_volume.py).
    Rough, the estimate before: the mean change of the axial displacement over the output's points (one
    set per cell, so cell-weighted) times the area of the three leaflets' deformed projection on the
    annulus plane."""
    outputs = {k: leaflet_outputs(folder, k) for k in LEAFLETS}
    times = [t for t, _ in outputs[1] if since - 1e-9 <= t <= until + 1e-9]
    if len(times) < 2:
        return None
    shift, projection, by_faces = [], [], 0.0
    for k in LEAFLETS:
        names = [str(folder / name) for t, name in outputs[k] if t in (times[0], times[-1])]
        first, last = (read_output(name) for name in names)
        faces = ventricular_faces(str(folder / outputs[k][0][1]))
        deformed = lambda output: output["points"] + output["displacement"]
        by_faces += surface_volume.volume_below(deformed(last), faces) - surface_volume.volume_below(deformed(first), faces)
        shift.append((last["displacement"][:, 2] - first["displacement"][:, 2]).mean())
        projection.append(deformed(last)[:, :2])
    area = ConvexHull(np.vstack(projection)).volume
    return times[0], times[-1], by_faces, area * float(np.mean(shift))


def window_leaks(folder, bounds, backflow_volume, load):
    """For each window (a, b) of bounds whose ends are both leaflet outputs, in ml/s: the inlet's
    backflow (backflow_volume(a, b) / (b - a)), the leaflets' own share of it (+ when they bulge
    toward the LV) by their faces and by the rough estimate, and the leak, the backflow less the
    share by the faces; with load(t), the aortic - LV pressure (mmHg) at mid-window."""
    rows = []
    for a, b in bounds:
        sweep = leaflet_sweep(folder, a, b)
        if sweep is None or abs(sweep[0] - a) > 1e-6 or abs(sweep[1] - b) > 1e-6:
            continue
        _, _, toward_aorta, rough = sweep
        backflow, length = backflow_volume(a, b), b - a
        rows.append(dict(t0=a, t1=b, backflow=backflow / length, leaflets=-toward_aorta / length,
                         rough=-rough / length, leak=(backflow + toward_aorta) / length, dp=load(0.5 * (a + b))))
    return rows


WINDOW_TABLE_HEADER = ["| window (s) | aortic - LV pressure, mid-window (mmHg) | backflow | leaflets' share | rough | leak |",
                       "|---|---|---|---|---|---|"]


def output_time(time):
    """An output's time for a table: to 10 ms (the benches' output grid) or, off it (after a
    change of step, say), to 1 ms."""
    return f"{time:.2f}" if abs(time - round(time, 2)) < 1e-9 else f"{time:.3f}"


def window_table(rows):
    """window_leaks' rows as a markdown table (its header WINDOW_TABLE_HEADER first)."""
    return WINDOW_TABLE_HEADER + [f"| {output_time(w['t0'])}-{output_time(w['t1'])} | {w['dp']:.1f} | {w['backflow']:.2f} | {w['leaflets']:.2f} | "
                                  f"{w['rough']:.2f} | {w['leak']:.2f} |" for w in rows]
