#!/usr/bin/python3
"""Does the closed 3D valve hold the full diastolic load, and at which grid? The aortic-root demo
(prm/aortic_root_demo.prm) started in late diastole, t = 0.60 s, where the LV pressure is
5 mmHg against the Windkessel's 80 mmHg: the valve, meshed closed, takes 75 mmHg at once and
must hold it. Run for 20 ms (or to --end) on n x n x 2n Q2 cells (n = 8 [the demo], 12, 16), the leaflet meshes
refined with the grid (bench/demo_3d_accuracy.py --leaflets-with-grid's models), dt half that
study's, 2 ranks, one run at a time.

For each grid: the backflow volume of the window, the backflow over its last 5 ms (the leak
through the closed valve once the leaflets have stopped moving: their speed is reported), and
that rate times a 0.5 s diastole, against the goal of under 1 ml per beat; the settled backflow from 0.64 s
(the mean once the leaflets no longer sweep), also in 10 ms pieces when the window runs 20 ms
or more past 0.64 s (the leaflets rock, and leak in bursts), and from the leaflets' first output
after 0.64 s to their last, that backflow less what the leaflets' own motion pushed out of the
inlet (as the load changes they bulge toward the LV or back: the change of the volume below their
LV-facing faces, leaflet_sweep; the rough estimate before, their mean axial displacement change
times their projected area, is reported beside it).
A window that runs past the valve's opening (the LV pressure above the aortic one, from about
0.85 s) has these figures up to the opening.
Where the backflow
passes at the end: the flux through the plane z = 1 cm (across the leaflets) split into the
lumen, the wall's band and the pocket outside it: what passes in the pocket bypasses the valve
and crosses the wall below the leaflets. --open-pocket also
runs each grid without the scene's Fluid/Excluded region (the pocket between wall and box
then holds blood, open to the outlet): the model before 21 December 2026. Writes
doc/demo-3d-sealing.md (with --end, --dt or --leaflet-kernel: doc/demo-3d-sealing-to0.68.md and the like).
--table-only (implies --reuse) starts no run: it tabulates those of the given grids and values that
completed, so that runs made by separate invocations share one table. A rewrite keeps what follows
the line "<!-- notes: kept when the bench rewrites this file -->" in the earlier report.
--extend-from T: each run resumes from the last checkpoint of the same run to --end T (this
bench's folder for that end, which must have completed: a run writes a checkpoint at its end)
and goes on to --end; its timeseries holds the whole window, and the wall time is both parts'.
--start T: the runs start at T (0.30-0.80 s; 0.60 if not given), the Windkessel at the pressure
that decays freely to the scene's 80 mmHg at 0.60 s (R_p C = 1.38 s: 99 mmHg at 0.30 s, where the
LV pressure falls below it): from 0.30 s the meshed-closed valve takes the load as it builds.
--window-output: every field written once per 10 ms, and a table of those windows from the start:
the inlet's backflow, the leaflets' own share of it, and the leak (backflow less that share).

    bench/demo_3d_sealing.py [--reuse] [--grids 8,12,16] [--leaflet-kernel IB_4] [--end 0.68] [--dt 5e-5]
                             [--open-pocket] [--grad-div 10,100] [--leaflet-points quadrature] [--table-only]
                             [--extend-from 0.66] [--start 0.30] [--window-output]
                             (from the repository root, after scripts/run-demo built the model)
n = 16 takes about 40 minutes on this machine's 2 cores for the 20 ms.
"""
import glob
import re
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from study_tools import check_options, earlier_part, flow_volumes, KERNEL_NAMES, numbers, option_value, LOADED_LEAFLET_STEPS, with_grad_div, with_leaflets_at_quadrature, record_total_wall_time, without_excluded_region, write_keeping_notes  # noqa: E402
if __name__ == "__main__":
    check_options(__doc__, flags=("--reuse", "--open-pocket", "--table-only", "--window-output"),
                  values={"--grids": numbers(int), "--leaflet-kernel": KERNEL_NAMES,
                          "--end": float, "--dt": float, "--grad-div": numbers(float),
                          "--leaflet-points": ("nodes", "quadrature"), "--extend-from": float, "--start": float})
# demo_3d_accuracy reads its options at import: after the check.
import demo_3d_accuracy as study  # noqa: E402
from leaflet_sweep import leaflet_sweep, window_leaks, window_table  # noqa: E402
import vtu  # noqa: E402

TAIL = 0.005
# --start T: the run starts at T instead of 0.60 s (late diastole). The valve is meshed closed, so
# a start in the closed phase's first half (from 0.30 s, where the LV pressure falls below the
# aortic one) takes the load as it builds, and the beat's highest load (85 mmHg at 0.41 s).
START = option_value("--start", float, 0.60)
if not 0.30 <= START <= 0.80:
    sys.exit(f"bench/demo_3d_sealing.py --start {START:g}: expected a time in the demo beat's closed phase, 0.30-0.80 s")
# The leaflets take about 40 ms to stop sweeping under the load; after that they still rock
# (periods of 10-20 ms), so the leak is the mean backflow from START + SETTLE to the end.
SETTLE = 0.04
WINDOW = 0.01  # s: the settled backflow is also listed in pieces this long
# --window-output: every field (and so the leaflets) written once a WINDOW, so that the leaflets'
# own motion is taken out of each window's backflow (without it they write at the runs' ends only).
WINDOW_OUTPUT = "--window-output" in sys.argv
LAST_WINDOWS = 3  # the leak at the end of a windowed run: the mean of its last windows
# --end T: a longer window (the leaflets take about 35 ms to settle under the load).
END = option_value("--end", float, 0.62)
TIME_STEPS = dict(LOADED_LEAFLET_STEPS)
# --dt DT: this step on every grid instead (to tell the step's share of what a run does).
DT = option_value("--dt", float)
if DT is not None:
    TIME_STEPS = dict.fromkeys(TIME_STEPS, DT)
# --grad-div G1,G2: each grid at each of these Fluid/Grad-div stabilization values (the scene: 10),
# which penalises the Taylor-Hood velocity's discrete divergence at the leaflets' pressure jump.
GRAD_DIVS = option_value("--grad-div", numbers(float), [None])
# --leaflet-points quadrature: the leaflets coupled at Gauss points chosen by Point density (the
# force density spread) instead of their P2 nodes (the scene), to tell whether the nodes' gaps leak.
LEAFLET_POINTS = option_value("--leaflet-points", ("nodes", "quadrature"), "nodes")
DIASTOLE = 0.5  # s of a 0.8 s beat with the valve closed
KERNEL = study.LEAFLET_KERNEL
SUFFIX = ((f"_{KERNEL.lower()}" if KERNEL else "") + (f"_to{END:g}" if END != 0.62 else "")
          + (f"_dt{DT:g}" if DT is not None else "") + ("_open_pocket" if "--open-pocket" in sys.argv else "")
          + ("_grad_div" if "--grad-div" in sys.argv else "") + ("_quadrature" if LEAFLET_POINTS == "quadrature" else "")
          + (f"_from{START:g}" if START != 0.60 else "") + ("_window_output" if WINDOW_OUTPUT else ""))
WORK = study.ROOT / "output" / ("bench_demo_3d_sealing" + SUFFIX)
EXTEND_FROM = option_value("--extend-from", float)
if EXTEND_FROM is not None:
    if not START < EXTEND_FROM < END:
        sys.exit(f"bench/demo_3d_sealing.py --extend-from {EXTEND_FROM:g}: expected a time between the start {START:g} and --end {END:g}")
    EARLIER_WORK = study.ROOT / "output" / ("bench_demo_3d_sealing" + SUFFIX.replace(f"_to{END:g}", f"_to{EXTEND_FROM:g}" if EXTEND_FROM != 0.62 else ""))


SPLIT_PLANE = 1.0  # cm: across the leaflets (annulus at 0, commissures at about 1.6)


def flux_split(folder, z0=SPLIT_PLANE):
    """The last fluid field's flux (ml/s, +z) through the node plane nearest z0, split into the
    lumen (inside the wall's inner radius, per 15 degrees of angle with its neighbours), the wall's band and the
    pocket beyond its outer radius. Simpson's rule on the Q2 nodes of the uniform mesh."""
    last = sorted(glob.glob(str(folder / "fluid_*.pvtu")))[-1]
    fluid = vtu.read(last.replace(".pvtu", ".*.vtu"))
    wall = vtu.read(sorted(glob.glob(str(folder / "wall_*.pvtu")))[0].replace(".pvtu", ".*.vtu"))
    p, w = fluid["points"], fluid["velocity"][:, 2]
    heights = np.unique(np.round(p[:, 2], 6))
    z = heights[np.argmin(abs(heights - z0))]
    on_plane = np.abs(p[:, 2] - z) < 1e-5
    nodes = {}
    for (x, y), value in zip(np.round(p[on_plane, :2], 6), w[on_plane]):
        nodes[(x, y)] = value
    xs, ys = np.unique([k[0] for k in nodes]), np.unique([k[1] for k in nodes])
    speed = np.array([[nodes[(x, y)] for y in ys] for x in xs])

    def simpson(n, h):
        weights = np.zeros(n)
        for i in range(0, n - 1, 2):
            weights[i:i + 3] += np.array([1, 4, 1]) * h / 3
        return weights

    area = np.outer(simpson(len(xs), xs[1] - xs[0]), simpson(len(ys), ys[1] - ys[0]))
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    bins = 24
    angle_bin = lambda a: ((a + np.pi) / (2 * np.pi) * bins).astype(int) % bins
    wp = wall["points"]
    near = np.abs(wp[:, 2] - z) < 0.2
    wall_radius, wall_bin = np.hypot(wp[near, 0], wp[near, 1]), angle_bin(np.arctan2(wp[near, 1], wp[near, 0]))
    # Each bin with its neighbours, so that no bin is empty.
    around = lambda b: np.isin(wall_bin, [(b - 1) % bins, b, (b + 1) % bins])
    inner = np.array([wall_radius[around(b)].min() for b in range(bins)])
    outer = np.array([wall_radius[around(b)].max() for b in range(bins)])
    r, b = np.hypot(X, Y), angle_bin(np.arctan2(Y, X))
    lumen, pocket = r < inner[b], r > outer[b]
    flux = speed * area
    return dict(plane=z, total=flux.sum(), lumen=flux[lumen].sum(), pocket=flux[pocket].sum(),
                band=flux[~lumen & ~pocket].sum())


def entry(text, name):
    """The number a scene text sets for the entry name (its first occurrence)."""
    return float(re.search(rf"set {re.escape(name)} *= *(\S+)", text).group(1))


def windkessel_at_start(text):
    """The Windkessel's pressure (mmHg) at START: the scene's Initial pressure at 0.60 s (the runs
    from there), decaying freely over R_p C while the valve is closed (no inflow, distal pressure 0),
    so that a run from an earlier START comes to 0.60 s near the state those runs start from."""
    assert "set Distal pressure" not in text, "the decay assumes the default distal pressure of 0"
    decay_time = entry(text, "Peripheral resistance") * entry(text, "Compliance")  # s: mmHg s/ml * ml/mmHg
    return entry(text, "Initial pressure") * np.exp((0.60 - START) / decay_time)


def lv_pressure(t):
    """The scene's LV waveform (mmHg) at t, linearly interpolated (the code's is monotone cubic)."""
    table = np.loadtxt(study.ROOT / "data" / "circulation" / "lv_pressure_idealized.csv", delimiter=",", comments="#")
    return float(np.interp(t, table[:, 0], table[:, 1]))


def run(n, open_pocket=False, grad_div=None):
    dt = TIME_STEPS[n]
    text = study.scene(n, dt, start=START, end=END, work=WORK, leaflets_with_grid=True, kernel=KERNEL)
    if START != 0.60:
        text = re.sub(r"set Initial pressure( *)= *\S+", rf"set Initial pressure\g<1>= {windkessel_at_start(text):.2f}", text)
    if WINDOW_OUTPUT:
        text = re.sub(r"set Field output interval *=.*", f"set Field output interval = {round(WINDOW / dt)}", text)
    if open_pocket:
        text = without_excluded_region(text)
    if grad_div is not None:
        text = with_grad_div(text, grad_div)
    if LEAFLET_POINTS == "quadrature":
        text = with_leaflets_at_quadrature(text)
    name = study.tag(n, dt) + ("-open-pocket" if open_pocket else "") + (f"-grad-div-{grad_div:g}" if grad_div is not None else "")
    text = re.sub(r"set Output directory *=.*", f"set Output directory = {WORK / name}", text)
    if "--table-only" in sys.argv and not study.ran_before(text, WORK, name):
        return None
    restart, earlier_wall = None, 0
    if EXTEND_FROM is not None:
        restart, earlier_wall = earlier_part("bench/demo_3d_sealing.py", EXTEND_FROM, EARLIER_WORK, WORK, name,
                                             rerun=not ("--reuse" in sys.argv and study.ran_before(text, WORK, name)))
    summary, _, rows = study.run_scene(text, WORK, name, restart)
    wall = (record_total_wall_time(WORK / name, summary, earlier_wall) if EXTEND_FROM is not None
            else summary.get("wall_time", 0))
    row = dict(n=n, dt=dt, spacing=5.5 / n / 2, status=summary["status"], wall=wall,
               pocket="blood" if open_pocket else "excluded",
               grad_div=entry(text, "Grad-div stabilization"))
    if summary["status"] != "completed":
        row["error"] = summary.get("error", "no summary").strip()[:200]
        return row
    t = [float(r["time"]) for r in rows]
    q = [float(r["Q_in"]) for r in rows]
    dp = [float(r["P_out"]) - float(r["P_in"]) for r in rows]
    # The valve is loaded closed until the LV pressure rises past the aortic one (isovolumetric
    # contraction, from 0.80 s of the 0.8 s beat): the leak figures stop there, at closed_end.
    last = next((i for i in range(len(t)) if t[i] > START + SETTLE and dp[i] <= 0), len(t) - 1)
    closed_end = t[last]
    t, q, dp = t[:last + 1], q[:last + 1], dp[:last + 1]

    def mean_backflow(since, until=closed_end):
        steps = [i for i in range(1, len(t)) if since - 1e-12 <= t[i] <= until + 1e-12]
        return -sum(0.5 * (q[i] + q[i - 1]) * (t[i] - t[i - 1]) for i in steps) / (t[steps[-1]] - t[steps[0] - 1])

    tail = [i for i in range(1, len(t)) if t[i] >= closed_end - TAIL - 1e-12]
    leak_rate = mean_backflow(closed_end - TAIL)
    settled_rate = mean_backflow(START + SETTLE) if closed_end > START + SETTLE + 2 * TAIL else None
    _, backward = flow_volumes(t, q)
    leaflet = lambda quantity: max(float(rows[last][k]) for k in rows[0] if k.startswith("leaflet-") and k.endswith(quantity))
    row.update(backward=backward, leak_rate=leak_rate, per_diastole=leak_rate * DIASTOLE, settled_rate=settled_rate,
               pressure_difference=sum(dp[i] for i in tail) / len(tail), peak_backflow=-min(q),
               displacement=leaflet("_max_displacement"), leaflet_speed=leaflet("_max_velocity"),
               split=flux_split(WORK / name), closed_end=closed_end, opened=closed_end < END - 1e-9)
    # The settled window's backflow in WINDOW-long pieces: the rocking's bursts and the leak between them.
    pieces = int((closed_end - START - SETTLE + 1e-9) // WINDOW)
    if pieces >= 2:
        row["windows"] = [mean_backflow(START + SETTLE + k * WINDOW + 1e-9, START + SETTLE + (k + 1) * WINDOW)
                          for k in range(pieces)]
    # Over the settled window the inlet's backflow is the leak plus what the leaflets' bulging
    # toward the LV pushes out; less that, the leak itself.
    sweep = leaflet_sweep(WORK / name, START + SETTLE, closed_end)
    if sweep is not None:
        t0, t1, toward_aorta, rough = sweep
        backflow = mean_backflow(t0 + 1e-9, t1) * (t1 - t0)
        row["sweep"] = dict(t0=t0, t1=t1, backflow=backflow, toward_aorta=toward_aorta, rough=rough,
                            leak_rate=(backflow + toward_aorta) / (t1 - t0))
    # With the leaflets written once a window, each window from the start less their own motion in it.
    if WINDOW_OUTPUT:
        bounds = [(START + k * WINDOW, START + (k + 1) * WINDOW) for k in range(int((closed_end - START + 1e-9) // WINDOW))]
        row["window_leaks"] = window_leaks(WORK / name, bounds, lambda a, b: mean_backflow(a + 1e-9, b) * (b - a),
                                           lambda time: np.interp(time, t, dp))
    return row


def main():
    grids = option_value("--grids", numbers(int), [8, 12, 16])
    if "--table-only" in sys.argv and "--reuse" not in sys.argv:
        sys.argv.append("--reuse")
    rows = [run(n, open_pocket, grad_div) for n in grids for grad_div in GRAD_DIVS
            for open_pocket in ([False, True] if "--open-pocket" in sys.argv else [False])]
    rows = [row for row in rows if row is not None]
    kernel = KERNEL or "IB_6"
    start_windkessel = windkessel_at_start((study.ROOT / "prm" / "aortic_root_demo.prm").read_text())
    lines = ["# The closed 3D valve under the full diastolic load", "",
             f"`bench/demo_3d_sealing.py{' --leaflet-kernel ' + KERNEL if KERNEL else ''}`: `prm/aortic_root_demo.prm` "
             f"from t = {START:g} s (LV {lv_pressure(START):.0f} mmHg, Windkessel {start_windkessel:.0f} mmHg) to {END:g} s on n x n x 2n Q2 cells, "
             f"leaflets refined with the grid and coupled at their {'nodes' if LEAFLET_POINTS == 'nodes' else 'Gauss points (Point density 2)'} with {kernel}, 2 ranks, one run at a time. "
             f"End backflow: the mean over the last {TAIL * 1000:.0f} ms; it is the leak through the closed valve only "
             "once the leaflets have stopped (their largest node speed at the end, the last column); "
             f"per diastole: that rate times {DIASTOLE} s (goal: under 1 ml per beat). The pocket between wall and box: "
             "excluded (Fluid/Excluded region, the scene) or blood (--open-pocket). The last four columns: the end flux "
             f"(ml/s, + toward the aorta) through the plane z = {SPLIT_PLANE} cm across the leaflets, in all, in the lumen, "
             "in the wall's band and in the pocket. Settled backflow: the mean from "
             f"{START + SETTLE:g} s (when the window runs on past that), the leaflets rocking but no longer sweeping."
             + (f" --extend-from {EXTEND_FROM:g}: each run resumed from the end of the same run to {EXTEND_FROM:g} s "
                "(its checkpoint); the wall time is both parts'." if EXTEND_FROM is not None else ""), "",
             f"| n | pocket | grad-div (P) | Q2 node spacing (cm) | dt (s) | wall time (s) | peak backflow (ml/s) | backflow in {(END - START) * 1000:.0f} ms (ml) | "
             "aortic - LV pressure, last 5 ms (mmHg) | end backflow (ml/s) | at that rate per diastole (ml) | "
             f"settled backflow (ml/s) | at that rate per diastole (ml) | leaflet displacement (cm) | "
             "leaflet speed at the end (cm/s) | plane flux | lumen | wall band | pocket |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["status"] != "completed":
            lines.append(f"| {r['n']} | {r['pocket']} | {r['grad_div']:g} | {r['spacing']:.3f} | {r['dt']:g} | {r['wall']:.0f} | "
                         f"failed: {r.get('error', '')} | | | | | | | | | | | | |")
            continue
        split = r["split"]
        lines.append(f"| {r['n']} | {r['pocket']} | {r['grad_div']:g} | {r['spacing']:.3f} | {r['dt']:g} | {r['wall']:.0f} | {r['peak_backflow']:.1f} | "
                     f"{r['backward']:.3f} | {r['pressure_difference']:.1f} | {r['leak_rate']:.2f} | {r['per_diastole']:.2f} | "
                     + (f"{r['settled_rate']:.2f} | {r['settled_rate'] * DIASTOLE:.2f} | " if r['settled_rate'] is not None else "| | ")
                     + f"{r['displacement']:.3f} | {r['leaflet_speed']:.0f} | {split['total']:.1f} | {split['lumen']:.1f} | "
                     f"{split['band']:.1f} | {split['pocket']:.1f} |")
    lines.append("")
    for r in rows:
        if r.get("opened"):
            lines.append(f"n = {r['n']}, grad-div {r['grad_div']:g}: the LV pressure passed the aortic one at "
                         f"{r['closed_end']:g} s and the valve opened: the backflow columns, the windows and the "
                         "leaflets' share stop there (the plane flux is at the end, in systole).")
            lines.append("")
        if r.get("windows"):
            lines.append(f"n = {r['n']}, grad-div {r['grad_div']:g}: mean backflow (ml/s) in {WINDOW * 1000:.0f} ms windows "
                         f"from {START + SETTLE:g} s: " + ", ".join(f"{w:.2f}" for w in r["windows"]) + ".")
            lines.append("")
        if r.get("sweep"):
            w = r["sweep"]
            lines.append(f"n = {r['n']}, grad-div {r['grad_div']:g}, from the leaflets' output at {w['t0']:g} s to "
                         f"{w['t1']:g} s: {w['backflow']:.3f} ml backflow at the inlet; the leaflets moved "
                         f"{abs(w['toward_aorta']):.3f} ml toward the {'aorta' if w['toward_aorta'] > 0 else 'LV'} "
                         f"(the volume below their LV-facing faces; {w['rough']:+.3f} ml, + toward the aorta, by the rough estimate "
                         "of their mean axial displacement change times their projected area); the leak, that "
                         f"backflow {'plus' if w['toward_aorta'] > 0 else 'less'} the leaflets' share: "
                         f"{w['leak_rate']:.2f} ml/s, **{w['leak_rate'] * DIASTOLE:.2f} ml per diastole** at that rate.")
            lines.append("")
        if r.get("window_leaks"):
            lines += [f"n = {r['n']}, grad-div {r['grad_div']:g}, {WINDOW * 1000:.0f} ms windows from the leaflets' outputs "
                      "(ml/s): the inlet's backflow, the leaflets' own share of it (+ when they bulge toward the LV: "
                      "the change of the volume below their LV-facing faces, and the rough estimate before, their mean "
                      "axial displacement change times their projected area) and the leak, the backflow less the "
                      "leaflets' share by their faces.", "",
                      ] + window_table(r["window_leaks"])
            # Volumes over all the windows (the closure's with them: a rate over those is no diastole's),
            # and the rate of the last LAST_WINDOWS, once the leaflets have settled into the load.
            windows = r["window_leaks"]
            volume = lambda key: sum(w[key] for w in windows) * WINDOW
            end_leak = np.mean([w["leak"] for w in windows[-LAST_WINDOWS:]])
            lines += ["", f"Over the {len(windows)} windows ({windows[0]['t0']:.2f}-{windows[-1]['t1']:.2f} s): "
                      f"{volume('backflow'):.3f} ml back at the inlet, {volume('leaflets'):.3f} ml of it the leaflets' "
                      f"own motion ({volume('rough'):.3f} by the rough estimate), {volume('leak'):.3f} ml leak. The last {LAST_WINDOWS} windows' leak: {end_leak:.2f} ml/s, "
                      f"**{end_leak * DIASTOLE:.2f} ml per diastole** at that rate.", ""]
    out = study.ROOT / "doc" / ("demo-3d-sealing" + SUFFIX.replace("_", "-") + ".md")
    write_keeping_notes(out, lines)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
