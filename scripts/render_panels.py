"""Renderings of a run's VTU output as one PNG of panels, with ParaView (run by scripts/render
under pvpython; see there for the commands). Each panel is rendered off screen by ParaView
without its colour legend; matplotlib (Debian's, which pvpython's interpreter shares) then lays
the panels out in a grid with titles and one colour bar per field, so that panels of one field
share one colour range and can be compared by eye."""
import argparse
import glob
import os
import sys
import tempfile

import numpy as np
from paraview import servermanager
from paraview.simple import (ColorBy, CreateView, Delete, GetColorTransferFunction, PVDReader,
                             Render, ResetCamera, SaveScreenshot, Show, WarpByVector)
from vtk.numpy_interface import dataset_adapter

COLORMAP = "Viridis (matplotlib)"   # the same map as matplotlib's "viridis", for the colour bars
PANEL_PIXELS = (900, 700)

# Leaflet fields: (array, component, title with unit). Only those present in a run are drawn.
LEAFLET_FIELDS = [("displacement", "Magnitude", "|displacement| (cm)"),
                  ("fibre_stretch", None, "fibre stretch"),
                  ("von_Mises_kPa", None, "von Mises stress (kPa)")]


def fail(message):
    sys.exit(f"scripts/render: {message}")


def collection(path):
    """A .pvd file's reader and its time values."""
    if not os.path.isfile(path):
        fail(f"{path} does not exist: give the output folder of a run (Scene/Output directory).")
    reader = PVDReader(FileName=path)
    times = reader.TimestepValues
    times = [float(t) for t in times] if hasattr(times, "__len__") else [float(times)]
    return reader, times


def nearest_time(times, wanted, path):
    if wanted == "last":
        return times[-1]
    value = float(wanted)
    best = min(times, key=lambda t: abs(t - value))
    if abs(best - value) > 1e-9 + 0.5 * (max(times) - min(times)) / max(1, len(times) - 1):
        fail(f"{path} has no output near t = {value:g} s (it has {min(times):g} to {max(times):g} s).")
    return best


def array_values(source, name, component, time):
    """A point array's values (magnitudes for component 'Magnitude') at one time, or None."""
    source.UpdatePipeline(time)
    data = dataset_adapter.WrapDataObject(servermanager.Fetch(source))
    values = data.PointData[name]
    if isinstance(values, dataset_adapter.VTKNoneArray) or len(values) == 0:
        return None
    values = np.array(values, dtype=float)   # a copy: the fetched data object is not kept
    if component == "Magnitude":
        values = np.linalg.norm(values.reshape(len(values), -1), axis=1)
    return values


def colour_range(arrays):
    """One colour range (low, high, clipped max or None) for panels showing these arrays.
    A few hot spots (a held edge, a kinked tip) would leave the rest of a field in one colour,
    so the range ends at the 95th percentile when that is well below the max."""
    values = np.concatenate(arrays)
    low, high, percentile = values.min(), values.max(), np.percentile(values, 95)
    clip = percentile < low + 0.8 * (high - low)
    return (low, percentile if clip else high, high if clip else None)


def points_of(source, time):
    source.UpdatePipeline(time)
    data = dataset_adapter.WrapDataObject(servermanager.Fetch(source))
    return np.array(data.Points, dtype=float)


class Panel:
    """One view at one time. layers: (source, array, component, (low, high)) coloured by the
    array, or (source, None, None, rgb) in one colour, drawn above the layers before it.
    camera: (position, focal point, view up) looked along, or a 2D box (x0, x1, y0, y1) framed,
    or None for ParaView's own framing."""

    def __init__(self, layers, time, camera=None):
        self.layers, self.time, self.camera = layers, time, camera

    def render(self, filename):
        view = CreateView("RenderView")
        view.ViewSize = list(PANEL_PIXELS)
        view.ViewTime = self.time
        view.OrientationAxesVisibility = 0
        view.Background = [1, 1, 1]
        if hasattr(view, "UseColorPaletteForBackground"):
            view.UseColorPaletteForBackground = 0
        for depth, (source, name, component, colours) in enumerate(self.layers):
            display = Show(source, view)
            display.Position = [0, 0, 1e-3 * depth]   # in 2D, later layers on top
            display.Ambient, display.Diffuse = 0.3, 0.7   # facets of curved P2 cells less dark
            if name is None:
                display.ColorArrayName = ["POINTS", ""]
                display.AmbientColor = display.DiffuseColor = list(colours)
                continue
            ColorBy(display, ("POINTS", name, component) if component else ("POINTS", name))
            lut = GetColorTransferFunction(f"{name}_{component or 'value'}_{id(source)}")
            lut.ApplyPreset(COLORMAP, True)
            if component:
                lut.VectorMode = "Magnitude"
            lut.RescaleTransferFunction(*colours)
            display.LookupTable = lut
            display.SetScalarBarVisibility(view, False)
        view.CameraParallelProjection = 1
        ResetCamera(view)
        if self.camera is not None and len(self.camera) == 3:
            position, focal, up = self.camera
            view.CameraFocalPoint, view.CameraPosition, view.CameraViewUp = focal, position, up
            ResetCamera(view)
        elif self.camera is not None:
            x0, x1, y0, y1 = self.camera
            centre = [(x0 + x1) / 2, (y0 + y1) / 2, 0]
            view.CameraFocalPoint, view.CameraPosition, view.CameraViewUp = centre, centre[:2] + [10], [0, 1, 0]
            aspect = PANEL_PIXELS[0] / PANEL_PIXELS[1]
            view.CameraParallelScale = 0.55 * max(y1 - y0, (x1 - x0) / aspect)
        Render(view)
        SaveScreenshot(filename, view, ImageResolution=list(PANEL_PIXELS))
        Delete(view)


def face_on_camera(points):
    """Looks along the direction in which the points spread least (a leaflet's mean normal),
    with the direction of largest spread horizontal."""
    centre = points.mean(axis=0)
    _, _, axes = np.linalg.svd(points - centre, full_matrices=False)
    normal, up = axes[2], axes[1]
    return (list(centre + 10 * normal), list(centre), list(up))


def compose(panels, row_labels, column_titles, colour_ranges, filename, title):
    """Lays out the rendered panel images in a grid; one colour bar under each column."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    pictures = [[plt.imread(p) for p in row] for row in panels]
    # Crop the white margin that no panel uses (one box for all, so that all keep one scale).
    ink = np.any(np.stack([np.any(p[..., :3] < 0.98, axis=2) for row in pictures for p in row]), axis=0)
    rows_used, columns_used = np.where(ink.any(axis=1))[0], np.where(ink.any(axis=0))[0]
    if rows_used.size:
        top, bottom = max(0, rows_used[0] - 10), rows_used[-1] + 11
        left, right = max(0, columns_used[0] - 10), columns_used[-1] + 11
        pictures = [[p[top:bottom, left:right] for p in row] for row in pictures]
    rows, columns = len(panels), len(panels[0])
    aspect = pictures[0][0].shape[0] / pictures[0][0].shape[1]
    figure, axes = plt.subplots(rows, columns, figsize=(4.2 * columns, 4.2 * aspect * rows + 1.2), squeeze=False)
    for i in range(rows):
        for j in range(columns):
            axis = axes[i][j]
            axis.imshow(pictures[i][j])
            axis.set_xticks([])
            axis.set_yticks([])
            for spine in axis.spines.values():
                spine.set_visible(False)
            if i == 0:
                axis.set_title(column_titles[j], fontsize=11)
            if j == 0:
                axis.set_ylabel(row_labels[i], fontsize=11)
    for j in range(columns):
        low, high, clipped = colour_ranges[j]
        bar = figure.colorbar(ScalarMappable(Normalize(low, high), cmap="viridis"), ax=[axes[r][j] for r in range(rows)],
                              orientation="horizontal", fraction=0.05 / rows, pad=0.02,
                              extend="max" if clipped else "neither")
        if clipped:
            bar.set_label(f"colours clipped at the 95th percentile; max {clipped:.4g}", fontsize=8)
        bar.ax.tick_params(labelsize=8)
    figure.suptitle(title, fontsize=12)
    figure.savefig(filename, dpi=110)
    print(f"scripts/render: wrote {filename}")


def render_leaflets(arguments, scratch):
    directories = arguments.directories
    labels = arguments.labels or [os.path.basename(os.path.normpath(d)) for d in directories]
    if len(labels) != len(directories):
        fail(f"--labels gives {len(labels)} labels for {len(directories)} folders; give one per folder.")
    runs = []
    for directory in directories:
        files = sorted(glob.glob(os.path.join(directory, "leaflet*.pvd")))
        if not files:
            fail(f"{directory} has no leaflet*.pvd: give the output folder of a run with leaflet parts.")
        parts = []
        for path in files:
            reader, times = collection(path)
            time = nearest_time(times, arguments.time, path)
            parts.append((WarpByVector(Input=reader, Vectors=["POINTS", "displacement"], ScaleFactor=1.0), time))
        runs.append(parts)
    fields = [f for f in LEAFLET_FIELDS
              if all(array_values(s, f[0], f[1], t) is not None for parts in runs for s, t in parts)]
    if not fields:
        fail("the leaflets have none of the arrays " + ", ".join(f[0] for f in LEAFLET_FIELDS) + ".")
    ranges = []
    for name, component, _ in fields:
        ranges.append(colour_range([array_values(s, name, component, t) for parts in runs for s, t in parts]))
    reference = np.vstack([points_of(s, t) for s, t in runs[0]])
    camera = face_on_camera(reference)
    images = []
    for i, parts in enumerate(runs):
        row = []
        for j, (name, component, _) in enumerate(fields):
            filename = os.path.join(scratch, f"leaflets_{i}_{j}.png")
            Panel([(s, name, component, ranges[j][:2]) for s, _ in parts], parts[0][1], camera).render(filename)
            row.append(filename)
        images.append(row)
    times = ", ".join(sorted({f"{t:g} s" for parts in runs for _, t in parts}))
    compose(images, labels, [f[2] for f in fields], ranges, arguments.out,
            arguments.title or f"Leaflets in their deformed shape (t = {times})")


def render_flow(arguments, scratch):
    """Rows: the chosen times. Columns: the fluid's |u| with the leaflets in white, and the
    leaflets alone, framed on the box they sweep, coloured by von Mises stress."""
    directory = arguments.directories[0]
    if len(arguments.directories) != 1:
        fail("flow takes one output folder.")
    fluid, times = collection(os.path.join(directory, "fluid.pvd"))
    leaflets = [collection(path) for path in sorted(glob.glob(os.path.join(directory, "leaflet*.pvd")))]
    warped = [WarpByVector(Input=reader, Vectors=["POINTS", "displacement"], ScaleFactor=1.0) for reader, _ in leaflets]
    chosen = [nearest_time(times, t, os.path.join(directory, "fluid.pvd")) for t in arguments.times]
    speed_range = (0.0, max(array_values(fluid, "velocity", "Magnitude", t).max() for t in chosen), None)
    columns = ["|u| (cm/s), leaflets in white"]
    ranges = [speed_range]
    if warped:
        stress = [array_values(s, "von_Mises_kPa", None, t) for s in warped for t in chosen]
        points = np.vstack([points_of(s, t) for s in warped for t in chosen])
        margin = 0.1 * np.ptp(points[:, :2], axis=0).max()
        box = (points[:, 0].min() - margin, points[:, 0].max() + margin,
               points[:, 1].min() - margin, points[:, 1].max() + margin)
        columns.append("leaflets: von Mises stress (kPa)")
        ranges.append(colour_range(stress))
    images = []
    for i, time in enumerate(chosen):
        row = [os.path.join(scratch, f"flow_{i}.png")]
        Panel([(fluid, "velocity", "Magnitude", speed_range[:2])] + [(s, None, None, (1, 1, 1)) for s in warped],
              time).render(row[0])
        if warped:
            row.append(os.path.join(scratch, f"leaflets_{i}.png"))
            Panel([(s, "von_Mises_kPa", None, ranges[1][:2]) for s in warped], time, box).render(row[1])
        images.append(row)
    compose(images, [f"t = {t:g} s" for t in chosen], columns, ranges, arguments.out,
            arguments.title or f"{os.path.basename(os.path.normpath(directory))}")


def main():
    parser = argparse.ArgumentParser(prog="scripts/render", description=__doc__)
    parser.add_argument("mode", choices=["leaflets", "flow"])
    parser.add_argument("directories", nargs="+", help="output folders of runs")
    parser.add_argument("--labels", nargs="+", help="leaflets: one row label per folder")
    parser.add_argument("--time", default="last", help="leaflets: the output time (s) or 'last'")
    parser.add_argument("--times", nargs="+", default=["last"], help="flow: output times (s), one row each")
    parser.add_argument("--title", help="the figure's title")
    parser.add_argument("--out", required=True, help="the PNG to write")
    arguments = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        (render_leaflets if arguments.mode == "leaflets" else render_flow)(arguments, scratch)


main()
