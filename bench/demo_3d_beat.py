#!/usr/bin/python3
"""The 3D valve through systole and its closure from open: `prm/aortic_root_demo.prm` on its own
grid (n = 8) from the demo's start (t = 0.05 s, the valve meshed closed and at rest, LV 63 mmHg,
Windkessel 80 mmHg) on through the opening, the ejection and the closure to --end, with every
field written once per 10 ms.

From the inlet flow Q_in (+ toward the aorta) and the pressures: the opening (LV above aortic),
the forward volume, the peak flow, speed and pressures, the end of ejection (aortic above LV
again), the closing volume (study_tools.closing_volume, as ISO 5840 defines it: the backflow from
the flow's reversal to the closure, when the backflow has fallen below a fifth of its peak) and
how much of it was the leaflets' own sweep (bench/leaflet_sweep.py, by their LV-facing faces),
and, in 10 ms windows from the reversal on, the inlet's backflow, the leaflets' share of it and
the leak through the closed valve (the backflow less that share). The regurgitant volume of the
run is the closing volume plus the leak after the closure. Bounded: the largest elastic energies,
node speeds and the leaflets' step limit against dt. Writes doc/demo-3d-beat.md (with options:
doc/demo-3d-beat-to0.45-grad-div-100.md and the like) and its pressures and flows as a PNG
(scripts/plot-hemodynamics).

    bench/demo_3d_beat.py [--reuse] [--grid 12] [--end 0.42] [--dt 1e-4] [--grad-div 100]
                          [--leaflet-kernel IB_3] [--leaflet-kernel-from 0.85] [--leaflet-points quadrature] [--leaflet-opening 0.15]
                          [--extend-from 0.08] [--leaflet-matrix 100] [--commissure-grading 0.9]
                          [--wall-tether-damping 1] [--wall-damping-from 0.11]
                          [--position-update BDF2] [--position-update-from 0.11] [--earlier-dt 2.5e-4]
                          (from the repository root, after scripts/run-demo built the model)

--grid N: n x n x 2n Q2 cells, N = 8 (the demo's, if not given), 12 or 16, with the leaflets
refined with the grid (bench/demo_3d_accuracy.py --leaflets-with-grid).
--end T: the run's end (0.42 s if not given; the LV pressure falls below the aortic near 0.30 s). A run
past the next systole's onset (0.8 s, the waveform's period) is analysed beat by beat, one column
each: from the start to that onset, then every whole period it runs (--end 1.65: 0.8-1.6 s), and
the rest as a part beat if it is 0.1 s or longer (--end 1: 0.8-1 s, the opening and the ejection).
--dt DT: the step (if not given, study_tools.LOADED_LEAFLET_STEPS: 1e-4, 6.25e-5 and 4e-5 s at
n = 8, 12 and 16, below the loaded leaflets' step limit; 10 ms must be a whole number of steps). --grad-div G: Fluid/Grad-div
stabilization (the scene's 10 if not given). --leaflet-kernel K: the leaflets' delta kernel instead
of the scene's IB_6; --leaflet-kernel-from T: from T, as --wall-damping-from (below). --leaflet-points quadrature: the leaflets coupled at Gauss points (about 3
times the cost per step) instead of their nodes (the scene). --leaflet-opening A: the leaflets meshed
partly open (the model's Leaflets/Free edge opening, A in (0, 0.8]) instead of closed with
their free edges touching. --leaflet-matrix C1: the leaflets' matrix modulus c1 (kPa; the paper's
sets all have 10) with the fresh set's fibres (Parameter set = custom). --commissure-grading G: the
model's Leaflets/Commissure grading (0.75 shipped; 0.9 keeps n = 12 leaflets meshed half open
uninverted). --wall-tether-damping ETA: the wall's Tether/Damping (kPa s/cm^2 per volume; the scene has none):
a drag -eta U on the tethered wall, for the wall's nodes that ring at the tether's frequency,
sqrt(kappa / rho), and grow after 0.1 s in every undamped run (doc/results.md).
--wall-damping-from T: the damping starts at T, resumed from the undamped run to T (needs
--extend-from, T at or before it). --position-update BDF2: the parts move by the fluid's BDF2
(Coupling/Position update) instead of the scene's midpoint rule, which grows the wall's ringing
(doc/coupling.md); --position-update-from T: from T, as --wall-damping-from. --extend-from T: the run resumes from the end of the same run to
--end T (this bench's folder for that end, which must have completed: a run writes a checkpoint
at its end) and goes on to --end; its time series holds the whole run, and the wall time is both
parts'. --earlier-dt DT0: with --extend-from, the run to T was made with the step DT0 and this one
goes on with --dt (the ejection at a larger step, the closure at the one that closes the valve;
the first step after the change is BDF1). A run of several steps extends such a run in turn:
--extend-from T1,T2 --earlier-dt DT1,DT2 resumes at T2 the run made at DT2 from T1 on, which
itself resumed at T1 the run made at DT1 (e.g. the ejection at 2.5e-4 s to 0.3 s, the closure
at 1.25e-4 s to 0.45 s, the diastole at 2.5e-4 s again). The folder and report name each earlier
part by its step and end (_dt2.5e-4_to0.3 ...); past 70 characters of these, by their digest
(_parts and 10 hex digits), which keeps the checkpoints' paths within Open MPI's limit
(doc/checkpoints.md, "Limits"). --reuse: a run of the same settings
that finished (or that the stability guard stopped) is read instead of run again.
Per step with the nodes, alone on this machine's 2 cores (doc/performance.md): 0.59 s at n = 8,
1.50 s at n = 12, 2.83 s at n = 16 (0.05-0.42 s at n = 8: about 36 minutes).
"""
import csv
import hashlib
import re
import subprocess
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from study_tools import (check_options, closing_volume, earlier_part, flow_volumes, KERNEL_NAMES, LOADED_LEAFLET_STEPS, MMHG,  # noqa: E402
                         numbers, option_value, record_total_wall_time, whole_beats, windkessel_periodic_onset, with_grad_div, with_leaflets_at_quadrature,
                         with_position_update, write_keeping_notes)
if __name__ == "__main__":
    check_options(__doc__, flags=("--reuse",),
                  values={"--end": float, "--dt": float, "--grad-div": float, "--grid": tuple(map(str, LOADED_LEAFLET_STEPS)),
                          "--leaflet-points": ("nodes", "quadrature"), "--leaflet-kernel": KERNEL_NAMES, "--leaflet-kernel-from": float,
                          "--leaflet-opening": float, "--extend-from": numbers(float), "--leaflet-matrix": float,
                          "--commissure-grading": float, "--wall-tether-damping": float, "--wall-damping-from": float,
                          "--position-update": ("BDF2",), "--position-update-from": float, "--earlier-dt": numbers(float)})
import demo_3d_accuracy as study  # noqa: E402
from leaflet_sweep import leaflet_outputs, leaflet_shape, leaflet_sweep, output_time, window_leaks, window_table  # noqa: E402

GRID = int(option_value("--grid", tuple(map(str, LOADED_LEAFLET_STEPS)), "8"))  # the demo's: 8
END = option_value("--end", float, 0.42)
DT = option_value("--dt", float, LOADED_LEAFLET_STEPS[GRID])
KERNEL = option_value("--leaflet-kernel", KERNEL_NAMES)  # the scene's: IB_6
KERNEL_FROM = option_value("--leaflet-kernel-from", float)  # s; the run's start if not given
GRAD_DIV = option_value("--grad-div", float)
LEAFLET_POINTS = option_value("--leaflet-points", ("nodes", "quadrature"), "nodes")
OPENING = option_value("--leaflet-opening", float, 0.0)
MATRIX = option_value("--leaflet-matrix", float)  # kPa; the paper's sets: 10
GRADING = option_value("--commissure-grading", float)  # the shipped model's: 0.75
WALL_DAMPING = option_value("--wall-tether-damping", float)  # kPa s/cm^2; the scene's: none
WALL_DAMPING_FROM = option_value("--wall-damping-from", float)  # s; the run's start if not given
POSITION_UPDATE = option_value("--position-update", ("BDF2",))  # the scene's: midpoint
POSITION_UPDATE_FROM = option_value("--position-update-from", float)  # s; the run's start if not given
# s: the steps of the runs extended from, one for each time of --extend-from; --dt if not given
EARLIER_DTS = option_value("--earlier-dt", numbers(float))
if not 0 <= OPENING <= 0.8:
    sys.exit(f"bench/demo_3d_beat.py: --leaflet-opening {OPENING:g}: give a fraction in (0, 0.8] (the model's "
             "Leaflets/Free edge opening; 0 or none: meshed closed)")
WINDOW = 0.01  # s: the fields' output interval, and the leak's windows
if abs(WINDOW / DT - round(WINDOW / DT)) > 1e-6 * WINDOW / DT:
    sys.exit(f"bench/demo_3d_beat.py --dt {DT:g}: the fields are written every {WINDOW * 1000:g} ms, which must be a "
             f"whole number of steps (e.g. --dt {WINDOW / (int(WINDOW / DT) + 1):g} or {WINDOW / max(1, int(WINDOW / DT)):g})")
LAST_WINDOWS = 3  # the leak rate at the end: the mean of the last windows'
PART_BEAT = 0.1  # s: a run this far past its last systole's onset holds the next beat's opening and peak flow
LONGEST_PARTS_TAG = 70  # characters of the earlier parts' tags spelled out (the four-part chains run so far: 66)
CLOSED_UNTIL = 0.853  # s: where the demo beat's LV pressure passes the aortic again (doc/results.md)


def suffix(end, damped=True, bdf2=True, kernel=True, dt=None, earlier=None):
    """The options' tag of the output folder and report for a run to `end` with the step dt (--dt
    if None; without the wall's damping unless damped, without the BDF2 positions unless bdf2,
    with the scene's kernel unless kernel, with the steps of the first `earlier` parts it extends
    (all if None))."""
    dt = DT if dt is None else dt
    damping = (f"_wall_damping{WALL_DAMPING:g}" + (f"_from{WALL_DAMPING_FROM:g}" if WALL_DAMPING_FROM is not None else "")
               if damped and WALL_DAMPING is not None else "")
    damping += ("_bdf2" + (f"_from{POSITION_UPDATE_FROM:g}" if POSITION_UPDATE_FROM is not None else "")
                if bdf2 and POSITION_UPDATE else "")
    parts = "".join(f"_dt{d:g}_to{t:g}" for d, t in EARLIER_PARTS[:earlier])
    if len(parts) > LONGEST_PARTS_TAG:
        # Open MPI 4.1 aborts on checkpoint paths past 240 characters (doc/checkpoints.md):
        # a long chain's parts are named by a digest of their tags instead.
        parts = "_parts" + hashlib.sha1(parts.encode()).hexdigest()[:10]
    damping += parts
    kernel_tag = (f"_{KERNEL.lower()}" + (f"_from{KERNEL_FROM:g}" if KERNEL_FROM is not None else "")
                  if kernel and KERNEL else "")
    return ((f"_n{GRID}" if GRID != 8 else "") + kernel_tag
            + (f"_to{end:g}" if end != 0.42 else "") + (f"_dt{dt:g}" if dt != LOADED_LEAFLET_STEPS[GRID] else "")
            + (f"_grad_div_{GRAD_DIV:g}" if GRAD_DIV is not None else "")
            + ("_quadrature" if LEAFLET_POINTS == "quadrature" else "") + (f"_open{OPENING:g}" if OPENING else "")
            + (f"_c1_{MATRIX:g}" if MATRIX is not None else "") + (f"_grading{GRADING:g}" if GRADING is not None else "")
            + damping)


EXTEND_CHAIN = option_value("--extend-from", numbers(float), [])  # s: where each earlier part ended
EXTEND_FROM = EXTEND_CHAIN[-1] if EXTEND_CHAIN else None  # the one this run resumes from
EARLIER_PARTS = list(zip(EARLIER_DTS or (), EXTEND_CHAIN))  # (step, end) of each part before this run
listed = lambda values: ",".join(f"{v:g}" for v in values)  # noqa: E731 (a list option as it was given)
if EARLIER_DTS is not None and len(EARLIER_DTS) != len(EXTEND_CHAIN):
    sys.exit(f"bench/demo_3d_beat.py --earlier-dt {listed(EARLIER_DTS)}: give one step for each "
             f"time of --extend-from (the time the run made with that step ended; {len(EXTEND_CHAIN)} given)")
if len(EXTEND_CHAIN) > 1 and EARLIER_DTS is None:
    sys.exit(f"bench/demo_3d_beat.py --extend-from {listed(EXTEND_CHAIN)}: several parts need "
             "--earlier-dt, the step of each")
if any(a >= b for a, b in zip(EXTEND_CHAIN, EXTEND_CHAIN[1:])):
    sys.exit(f"bench/demo_3d_beat.py --extend-from {listed(EXTEND_CHAIN)}: expected the times "
             "in increasing order, one for each part's end")
SUFFIX = suffix(END)
WORK = study.ROOT / "output" / ("bench_demo_3d_beat" + SUFFIX)
DOC = "demo-3d-beat" + SUFFIX.replace("_", "-")
if EXTEND_FROM is not None and not 0.05 < EXTEND_FROM < END:
    sys.exit(f"bench/demo_3d_beat.py --extend-from {EXTEND_FROM:g}: expected a time between the start 0.05 and --end {END:g}")
if WALL_DAMPING_FROM is not None and (WALL_DAMPING is None or EXTEND_FROM is None or WALL_DAMPING_FROM > EXTEND_FROM):
    sys.exit(f"bench/demo_3d_beat.py --wall-damping-from {WALL_DAMPING_FROM:g}: give it with --wall-tether-damping and "
             "--extend-from, at or before the time extended from (the damped run resumes from the undamped one there)")
if KERNEL_FROM is not None and (KERNEL is None or EXTEND_FROM is None or KERNEL_FROM > EXTEND_FROM):
    sys.exit(f"bench/demo_3d_beat.py --leaflet-kernel-from {KERNEL_FROM:g}: give it with --leaflet-kernel and "
             "--extend-from, at or before the time extended from (the run resumes from the one with the scene's kernel there)")
if POSITION_UPDATE_FROM is not None and (POSITION_UPDATE is None or EXTEND_FROM is None or POSITION_UPDATE_FROM > EXTEND_FROM):
    sys.exit(f"bench/demo_3d_beat.py --position-update-from {POSITION_UPDATE_FROM:g}: give it with --position-update and "
             "--extend-from, at or before the time extended from (the run resumes from the midpoint one there)")


def beat_scene():
    """The demo's scene with this bench's end, step, output interval, grad-div and leaflet points."""
    text = study.scene(GRID, DT, end=END, work=WORK, leaflets_with_grid=True, kernel=KERNEL, opening=OPENING,
                       grading=GRADING)
    text = text.replace("set Field output interval = 0", f"set Field output interval = {round(WINDOW / DT)}")
    if GRAD_DIV is not None:
        text = with_grad_div(text, GRAD_DIV)
    if LEAFLET_POINTS == "quadrature":
        text = with_leaflets_at_quadrature(text)
    if MATRIX is not None:
        # The custom set's other entries default to the fresh set's fibres (k1 0.7 kPa, k2 9.9, 10.7 degrees).
        text, count = re.subn(r"\n( *)set Parameter set( *)= fresh", rf"\n\1set Parameter set\2= custom\n\1set c1 = {MATRIX:g}", text)
        assert count == 3, "the demo's three leaflets are expected to use the fresh set"
    if WALL_DAMPING is not None:
        text, count = re.subn(r"(subsection Part wall\n(?:.*\n)*?( *)subsection Tether\n *set Stiffness *= *\S+\n)",
                              rf"\1\2  set Damping   = {WALL_DAMPING:g}\n", text)
        assert count == 1, "the demo's wall is expected to have a tether"
    if POSITION_UPDATE:
        text = with_position_update(text, POSITION_UPDATE)
    return text


def column(rows, name):
    return np.array([float(r[name]) for r in rows])


def largest(rows, part_prefix, quantity):
    """The largest value of <part>_<quantity> over the run and the parts whose name starts with part_prefix."""
    names = [k for k in rows[0] if k.startswith(part_prefix) and k.endswith("_" + quantity)]
    return max(column(rows, k).max() for k in names)


def first_time(t, condition, after=-np.inf):
    """The first time after `after` at which condition holds, or None."""
    hits = [i for i in range(len(t)) if t[i] > after and condition[i]]
    return t[hits[0]] if hits else None


def opening_windows(folder, outputs, t, gradient, backflow_volume, density, at):
    """Per window between the fields' outputs from the first with forward flow while the inlet's
    pressure is above the outlet's: the mean flow (ml/s), the mean
    pressure drop from inlet to outlet (mmHg), the effective orifice area that flow and drop give by
    Bernoulli's steady jet, Q / sqrt(2 dp / rho) (cm^2; the clinical Gorlin / continuity measure,
    which the flow's acceleration makes an underestimate early in the ejection), and at the window's
    end the radius of the disc about the axis free of leaflets with its area (the least geometric
    orifice), the leaflets' highest point, their fibre stretch's 99th percentile and their largest
    von Mises stress, and from the time series at(name, time) the wall's elastic energy and the
    fluid's largest speed at the window's end."""
    rows = []
    for a, b in zip(outputs[:-1], outputs[1:]):
        flow = -backflow_volume(a, b) / (b - a)
        drop = float(np.mean(gradient[(t > a + 1e-9) & (t <= b + 1e-9)]))
        if not rows and (flow <= 0 or drop <= 0):
            continue  # not yet open (a later beat can start with the diastolic recoil's forward flow)
        if drop <= 0:
            break  # the ejection has ended
        shape = leaflet_shape(folder, b)
        rows.append(dict(t0=a, t1=b, flow=flow, drop=drop, disc=np.pi * shape["free_radius"] ** 2, **shape,
                         wall_energy=at("wall_elastic_energy", b), speed=at("max_velocity", b),
                         area=flow / np.sqrt(2 * drop * MMHG / density) if flow > 0 else None))
    return rows


def analyse(rows, folder, density, beat_end, windkessel):
    """One beat's figures from its rows (to beat_end, the next systole's onset, or None for a run
    that ends before it); windkessel: the outlet's (peripheral resistance, compliance, cycle)."""
    t, q, dt = column(rows, "time"), column(rows, "Q_in"), column(rows, "dt")
    # The pressures across the valve: the inlet's (the LV's less the source resistance's drop) and the outlet's.
    lv, aortic = column(rows, "P_in"), column(rows, "P_out")
    forward, backward = flow_volumes(list(t), list(q))
    result = dict(beat_end=beat_end, start=t[0], start_aortic=aortic[0], end=t[-1], forward=forward, backward=backward, peak_flow=q.max(), t_peak_flow=t[q.argmax()],
                  peak_speed=column(rows, "max_velocity").max(), peak_lv=column(rows, "P_LV").max(), peak_inlet=lv.max(), peak_aortic=aortic.max(),
                  end_aortic=aortic[-1], opens=first_time(t, lv >= aortic),
                  displacement=largest(rows, "leaflet-", "max_displacement"),
                  leaflet_speed=largest(rows, "leaflet-", "max_velocity"),
                  leaflet_energy=largest(rows, "leaflet-", "elastic_energy"),
                  wall_energy=largest(rows, "wall", "elastic_energy"), wall_displacement=largest(rows, "wall", "max_displacement"),
                  wall_speed=largest(rows, "wall", "max_velocity"), wall_speed_end=column(rows, "wall_max_velocity")[-1])
    if beat_end is not None:
        # Where the Windkessel would go if every beat sent this one's outflow: how far from
        # periodic the run's start was.
        a, _, periodic = windkessel_periodic_onset(list(t), list(column(rows, "Q_out")), *windkessel)
        result.update(periodic_onset=periodic, onset_decay=a)
    limits = np.min([column(rows, k) for k in rows[0] if k.startswith("leaflet-") and k.endswith("_step_limit")], axis=0)
    result.update(step_limit=limits.min(), below_dt=float(np.mean(limits < dt)))
    # dt over that limit at most, in the phases the closure splits the beat into (set below).
    over = dt / np.where(limits > 0, limits, np.inf)
    over_limit = lambda a, b: float(over[(t >= a) & (t < b)].max(initial=0))
    result["phase_over_limit"] = [over_limit(t[0], np.inf)]  # split at the closure, if there is one, below
    result["ejection_end"] = first_time(t, aortic > lv, after=result["t_peak_flow"])
    # The volume through the inlet between two times (+ backward), trapezoidal as flow_volumes.
    backflow_volume = lambda a, b: -sum(0.5 * (q[i] + q[i - 1]) * (t[i] - t[i - 1])
                                        for i in range(1, len(t)) if a + 1e-9 < t[i] <= b + 1e-9)
    # The fields' times: every WINDOW, or off that grid after a change of step (--earlier-dt).
    outputs = np.array([time for time, _ in leaflet_outputs(folder, 1) if t[0] - 1e-9 <= time <= t[-1] + 1e-9])
    series = {name: column(rows, name) for name in ("wall_elastic_energy", "max_velocity")}
    at = lambda name, time: float(np.interp(time, t, series[name]))
    result["opening"] = opening_windows(folder, outputs, t, lv - aortic, backflow_volume, density, at)
    rest = leaflet_shape(folder, outputs[0])
    result.update(rest_top=rest["top"], rest_free_radius=rest["free_radius"])
    if result["ejection_end"] is None:
        return result
    # The closure follows the end of the ejection: from there the flow decelerates, reverses and
    # stops (a dip of a choked valve's flow under a forward gradient is no closure).
    k = int(np.searchsorted(t, result["ejection_end"]))
    while k > 0 and q[k] <= 0:  # the flow can reverse before the pressures cross (2.4 ms before, n = 12 half open)
        k -= 1
    # From there: a diastole's later forward flow (the leaflets' recoil) is no peak to start from.
    closing = closing_volume(list(t[k:]), list(q[k:]), list(dt[k:]), from_start=True)
    reversal = closing[1] if closing else next((t[i] for i in range(k + 1, len(t)) if q[i - 1] > 0 >= q[i]), None)
    if reversal is not None:
        closure = closing[2] if closing else np.inf  # a run that stops while the valve closes
        result["phase_over_limit"] = [over_limit(t[0], reversal), over_limit(reversal, closure),
                                      over_limit(closure, np.inf) if closing else None]
    if closing is None:
        return result
    volume, reversal, closure = closing
    result.update(closing=volume, reversal=reversal, closure=closure)
    sweep = leaflet_sweep(folder, reversal, closure)
    if sweep is not None:
        t0, t1, toward_aorta, _ = sweep
        result["closing_sweep"] = dict(t0=t0, t1=t1, backflow=backflow_volume(t0, t1), leaflets=-toward_aorta)
    # 10 ms windows between the leaflets' outputs, from the one holding the reversal to the end.
    bounds = [(a, b) for a, b in zip(outputs[:-1], outputs[1:]) if b > reversal]
    result["windows"] = window_leaks(folder, bounds, backflow_volume, lambda time: np.interp(time, t, aortic - lv))
    after = [w for w in result["windows"] if w["t0"] >= closure - 1e-9]
    if after:
        result.update(leak_after=sum(w["leak"] * (w["t1"] - w["t0"]) for w in after), after_from=after[0]["t0"],
                      end_leak_rate=np.mean([w["leak"] for w in after[-LAST_WINDOWS:]]))
    return result


def resumed_run_setting(t):
    """How the run a part resumed from at t differed from the part itself: an option switched on at t."""
    return ((" without the damping" if t == WALL_DAMPING_FROM else "")
            + (" with the midpoint positions" if t == POSITION_UPDATE_FROM else "")
            + (" with the scene's kernel, IB_6" if t == KERNEL_FROM else ""))


def report(summary, beats):
    """The report's lines: the run, then a table of each beat's figures (one column per whole beat)
    and per beat its opening's and closure's 10 ms windows."""
    points = "nodes" if LEAFLET_POINTS == "nodes" else "Gauss points (Point density 2)"
    options = [a for a in sys.argv[1:] if a != "--reuse"]  # --reuse reads the same run's figures again
    lines = ["# The 3D valve through systole and its closure", "",
             f"`bench/demo_3d_beat.py{' ' + ' '.join(options) if options else ''}`: `prm/aortic_root_demo.prm` on its "
             f"{GRID} x {GRID} x {2 * GRID} Q2 cells from 0.05 s (the valve at rest, "
             + (f"meshed partly open, Leaflets/Free edge opening {OPENING:g}" if OPENING else "meshed closed") + f") to {END:g} s, dt {DT:g} s, "
             f"grad-div {GRAD_DIV if GRAD_DIV is not None else 10:g}, the leaflets at their {points}"
             + (f", their matrix c1 = {MATRIX:g} kPa (the fresh set's fibres)" if MATRIX is not None else "")
             + (f", their delta kernel {KERNEL}" + (f" from {KERNEL_FROM:g} s" if KERNEL_FROM is not None else "")
                if KERNEL else "")
             + (f", the wall's tether damped with eta = {WALL_DAMPING:g} kPa s/cm^2"
                + (f" from {WALL_DAMPING_FROM:g} s" if WALL_DAMPING_FROM is not None else "") if WALL_DAMPING is not None else "")
             + (", the parts moved by BDF2 positions (Coupling/Position update)"
                + (f" from {POSITION_UPDATE_FROM:g} s" if POSITION_UPDATE_FROM is not None else "") if POSITION_UPDATE else "") + ", "
             f"fields every {WINDOW * 1000:.0f} ms, 2 ranks, alone on the machine of doc/performance.md: "
             f"{summary['wall_time']:.0f} s wall time ({summary['wall_time'] / summary['steps']:.2f} s per step)"
             + (f"; resumed at {EXTEND_FROM:g} s from the end of the same run to there"
                + (f" at dt {EARLIER_DTS[-1]:g} s" if EARLIER_DTS else "")
                + resumed_run_setting(EXTEND_FROM)
                + "".join(f", itself resumed at {t:g} s from a run at dt {d:g} s" + resumed_run_setting(t)
                          for d, t in reversed(EARLIER_PARTS[:-1]))
                + " (its checkpoint), the wall time "
                + ("both parts'." if len(EARLIER_PARTS) <= 1 else f"all {len(EARLIER_PARTS) + 1} parts'.")
                if EXTEND_FROM is not None else "."), ""]
    if summary["status"] != "completed":
        lines += [f"**The run stopped at {summary['final_time']:g} s ({summary['status']}):** "
                  + summary.get("error", "").split("\n")[0].strip() + " The figures below are those up to there.", ""]
    whole = beats[0]["beat_end"] is not None
    whole_ones = [r for r in beats if r["beat_end"] is not None]
    part = beats[-1] if whole and beats[-1]["beat_end"] is None else None  # the next beat, to the run's end
    if whole:
        ends = ", ".join(f"{r['beat_end']:g}" for r in whole_ones)
        lines += [("One beat: the figures below are to" if len(whole_ones) == 1 else f"{len(whole_ones)} beats: the figures below are per beat, to")
                  + f" {ends} s, the next systole's onset (the LV waveform's period)"
                  + (f"; the last column is the next beat from {part['start']:g} s to the run's end, {part['end']:g} s "
                     f"(at least {PART_BEAT:g} s: its opening and ejection)." if part else
                     f"; from there to {END:g} s the LV's contraction bulges the closed leaflets toward the aorta and "
                     "opens them again (the plot shows the whole run)." if END > beats[-1]["beat_end"] + 1e-9 else "."), ""]
    lines += [f"![pressures, flows and leaflet displacement]({DOC}.png)", ""]
    if len(beats) == 1:
        lines += ["| quantity | value |", "|---|---|"]
    else:
        lines += ["| quantity | " + " | ".join(f"beat {k + 1}, {r['start']:g}-{r['beat_end']:g} s" if r["beat_end"] is not None
                                               else f"beat {k + 1}, {r['start']:g}-{r['end']:g} s (part, to the run's end)"
                                               for k, r in enumerate(beats)) + " |",
                  "|---|" + "---|" * len(beats)]

    def row(name, value, needs=None):
        """A row of value(r) per beat ("" where a beat lacks the figure `needs`)."""
        lines.append(f"| {name} | " + " | ".join(value(r) if needs is None or needs in r else "" for r in beats) + " |")

    if len(beats) > 1:
        row("aortic pressure at the beat's start (mmHg)", lambda r: f"{r['start_aortic']:.1f}")
    row("valve opens (inlet pressure above the outlet's)", lambda r: f"{r['opens']:.4f} s" if r["opens"] is not None else "not in the run")
    row("forward volume (ml)", lambda r: f"{r['forward']:.2f}")
    row("peak flow (ml/s)", lambda r: f"{r['peak_flow']:.1f} at {r['t_peak_flow']:.3f} s")
    row("peak speed (cm/s)", lambda r: f"{r['peak_speed']:.0f}")
    row("peak pressure: LV / inlet / outlet (aortic) (mmHg)", lambda r: f"{r['peak_lv']:.1f} / {r['peak_inlet']:.1f} / {r['peak_aortic']:.1f}")
    row("ejection ends (outlet pressure above the inlet's)",
        lambda r: f"{r['ejection_end']:.4f} s" if r["ejection_end"] is not None else "not in the run")
    if any("closing" in r for r in beats):
        row("flow reverses, valve closed (backflow under a fifth of its peak)", lambda r: f"{r['reversal']:.4f} s, {r['closure']:.4f} s", "closing")
        row("closing volume (ml)", lambda r: f"{r['closing']:.3f}", "closing")
        row("of it, between the leaflets' outputs (s): backflow / the leaflets' own sweep (ml)",
            lambda r: f"{output_time(r['closing_sweep']['t0'])}-{output_time(r['closing_sweep']['t1'])}: "
                      f"{r['closing_sweep']['backflow']:.3f} / {r['closing_sweep']['leaflets']:.3f}", "closing_sweep")
    else:
        row("closing volume", lambda r: "no end of the ejection, reversal and closure in the run")
    if any("leak_after" in r for r in beats):
        row("leak after the closure (s: ml)", lambda r: f"{r['after_from']:.2f}-{r['end']:g}: {r['leak_after']:.3f}", "leak_after")
        row(f"leak rate, the last {LAST_WINDOWS} windows (ml/s)", lambda r: f"{r['end_leak_rate']:.2f}", "leak_after")
        if whole:
            row("regurgitant volume: closing + leak to the next systole's onset" + (" (the part beat: to the run's end)" if part and "leak_after" in part else "") + " (ml)",
                lambda r: f"{r['closing']:.3f} + {r['leak_after']:.3f} = **{r['closing'] + r['leak_after']:.2f}**", "leak_after")
        else:
            extrapolated = lambda r: r["end_leak_rate"] * (CLOSED_UNTIL - END)
            row(f"regurgitant volume: closing + leak to {END:g} s + the end rate to {CLOSED_UNTIL} s (ml)",
                lambda r: f"{r['closing']:.3f} + {r['leak_after']:.3f} + {extrapolated(r):.3f} = "
                          f"**{r['closing'] + r['leak_after'] + extrapolated(r):.2f}**", "leak_after")
    row(f"aortic pressure at the end{' of the beat' if whole else ''} (mmHg)", lambda r: f"{r['end_aortic']:.1f}")
    row("the Windkessel's periodic pressure at the onset if every beat sent this one's outflow (mmHg), and the "
        "factor by which a beat shrinks the gap to it (study_tools.windkessel_periodic_onset)",
        lambda r: f"{r['periodic_onset']:.1f}, {r['onset_decay']:.2f}", "periodic_onset")
    row("largest leaflet displacement (cm) / node speed (cm/s)", lambda r: f"{r['displacement']:.3f} / {r['leaflet_speed']:.0f}")
    row("largest wall displacement (cm)", lambda r: f"{r['wall_displacement']:.3f}")
    row("the wall's fastest node: over the beat / at its end (cm/s; it rings at the tether's frequency if it grows, doc/coupling.md)",
        lambda r: f"{r['wall_speed']:.0f} / {r['wall_speed_end']:.0f}")
    row("largest elastic energy, a leaflet / the wall (erg)", lambda r: f"{r['leaflet_energy']:.0f} / {r['wall_energy']:.0f}")
    row("the leaflets' step limit: lowest (s), steps with dt above it", lambda r: f"{r['step_limit']:.2g}, {100 * r['below_dt']:.0f} %")
    row("dt over the leaflets' step limit at most: to the flow's reversal / to the closure (or the run's end) / after it "
        "(over the beat if the flow did not reverse)",
        lambda r: " / ".join(f"{x:.1f}" if x is not None else "-" for x in r["phase_over_limit"]))
    for k, r in enumerate(beats):
        title = f" (beat {k + 1})" if len(beats) > 1 else ""
        start = "at rest" if k == 0 else "at the beat's start"
        if r.get("opening"):
            lines += ["", f"The opening{title}, {WINDOW * 1000:.0f} ms windows from the first forward flow while the inlet's pressure is above the outlet's: the mean flow and pressure drop "
                      "from inlet to outlet, the effective orifice area they give, Q / sqrt(2 dp / rho) (Bernoulli's steady jet, "
                      "the clinical measure; the flow's acceleration makes it read low early on), and at the window's end the "
                      f"disc about the axis that no leaflet covers (the leaflets' smallest distance from the axis; {start} "
                      f"{r['rest_free_radius']:.2f} cm; no area where the flow is backward), the leaflets' highest point (z; {start} "
                      f"{r['rest_top']:.2f} cm), the 99th percentile of their fibre stretch, their largest von Mises stress, the wall's elastic energy and the fluid's largest speed.", "",
                      "| window (s) | flow (ml/s) | pressure drop (mmHg) | effective orifice area (cm^2) | free radius (cm) | free disc (cm^2) "
                      "| highest point (cm) | fibre stretch, 99th percentile | largest von Mises (kPa) | wall energy (erg) | largest speed (cm/s) |",
                      "|---|---|---|---|---|---|---|---|---|---|---|"]
            lines += [f"| {output_time(w['t0'])}-{output_time(w['t1'])} | {w['flow']:.1f} | {w['drop']:.1f} | "
                      + (f"{w['area']:.2f}" if w["area"] is not None else "") + f" | {w['free_radius']:.2f} | {w['disc']:.2f} | {w['top']:.2f} | {w['stretch']:.3f} | {w['von_mises']:.0f} | {w['wall_energy']:.0f} | {w['speed']:.0f} |"
                      for w in r["opening"]]
        if r.get("windows"):
            lines += ["", f"{WINDOW * 1000:.0f} ms windows{title} from the one holding the flow's reversal (ml/s): the inlet's backflow, "
                      "the leaflets' own share of it (+ when they sweep or bulge toward the LV: the change of the volume below "
                      "their LV-facing faces; rough: the estimate of bench/demo_3d_sealing.py before) and the leak, the backflow "
                      "less the share by the faces. Before the closure the \"leak\" holds the closing flow between the leaflets.", ""]
            lines += window_table(r["windows"])
    lines.append("")
    return lines


def main():
    text = beat_scene()
    name = study.tag(GRID, DT)
    restart, earlier_wall = None, 0
    if EXTEND_FROM is not None:
        earlier_dt = DT if EARLIER_DTS is None else EARLIER_DTS[-1]
        earlier_work = WORK.with_name("bench_demo_3d_beat" + suffix(EXTEND_FROM, damped=EXTEND_FROM != WALL_DAMPING_FROM,
                                                                     bdf2=EXTEND_FROM != POSITION_UPDATE_FROM,
                                                                     kernel=EXTEND_FROM != KERNEL_FROM,
                                                                     dt=earlier_dt, earlier=len(EXTEND_CHAIN) - 1))
        restart, earlier_wall = earlier_part("bench/demo_3d_beat.py", EXTEND_FROM, earlier_work, WORK, name,
                                             rerun=not ("--reuse" in sys.argv and study.ran_before(text, WORK, name)),
                                             earlier_name=study.tag(GRID, earlier_dt))
    summary, _, rows = study.run_scene(text, WORK, name, restart)
    if EXTEND_FROM is not None:
        summary = dict(summary, wall_time=record_total_wall_time(WORK / name, summary, earlier_wall))
    series = WORK / name / "timeseries.csv"
    if summary["status"] != "completed":
        # A run the stability guard stopped still tells what happened up to there.
        if summary["status"] == "missing" or not series.exists():
            sys.exit(f"bench/demo_3d_beat.py: the run did not start or wrote nothing ({summary['status']}); "
                     f"see {WORK / name}.log")
        rows = list(csv.DictReader(open(series)))
    density = float(re.search(r"set Density *= *(\S+)", text).group(1))
    cycle = float(re.search(r"set Cycle duration *= *(\S+)", text).group(1))
    windkessel = tuple(float(re.search(rf"set {entry} *= *(\S+)", text).group(1))
                       for entry in ("Peripheral resistance", "Compliance")) + (cycle,)
    # Whole beats, each from one systole's onset (the LV waveform's period) to the next: after the
    # last onset the LV's contraction bulges the closed leaflets and opens them, a beat not whole,
    # reported as a part beat when the run goes on PART_BEAT past it.
    times = [float(r["time"]) for r in rows]
    beats = [analyse([r for r, time in zip(rows, times) if start - 1e-9 <= time <= (end if end is not None else np.inf) + 1e-9],
                     WORK / name, density, end, windkessel) for start, end in whole_beats(times[0], times[-1], cycle, part_after=PART_BEAT)]
    lines = report(summary, beats)
    subprocess.run([str(study.ROOT / "scripts" / "plot-hemodynamics"), str(WORK / name),
                    str(study.ROOT / "doc" / f"{DOC}.png")], check=True)
    write_keeping_notes(study.ROOT / "doc" / f"{DOC}.md", lines)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
