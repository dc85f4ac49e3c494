#!/usr/bin/python3
"""Why the closed 2D valve leaks in diastole: the leaflets ring on their stops, and the ringing
comes from the explicit coupling's time step. prm/valve_2d.prm's scene for the first 0.5 s at
other time steps and with a Kelvin-Voigt viscosity in the leaflets (Material 0/Viscosity),
tabulated in doc/valve-2d-ringing.md.

    bench/valve_2d_ringing.py [--reuse] [--jobs N] [--position-update BDF2]
                              (from the repository root, after scripts/setup)

Per run: the mean backflow through the closed valve at the first closure (0.02-0.05 s) and
after the systolic one (0.36-0.46 s), the range of the upper leaflet's elastic energy and of its
fastest point's speed over 2 ms windows of early diastole (the ringing: a closed leaflet at rest
would show neither), and the wall time. About 8 minutes per run on one core (16 at half the step).

--position-update BDF2: instead, the elastic leaflets and the shipped scene's with the parts moved
by BDF2 positions (Coupling/Position update), beside the elastic leaflets with the midpoint rule
in the same invocation (doc/coupling.md: the midpoint rule with the fluid's BDF2 grows an
oscillation by (omega dt)^2 / 4 per step), in doc/valve-2d-ringing-bdf2.md.
"""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench" / "scenes"))
sys.path.insert(0, str(ROOT / "bench"))
from study_tools import check_options, option_value  # noqa: E402
if __name__ == "__main__":
    check_options(__doc__, flags=("--reuse",), values={"--jobs": int, "--position-update": ("BDF2",)})
from valve_2d_designs import mean_backflow, run_all, run_scene, status_text  # noqa: E402
from valve_2d_scene import valve_2d_scene  # noqa: E402

WORK = ROOT / "output" / "bench_valve_2d_ringing"
END = 0.5
RUNS = [  # tag, what, valve_2d_scene arguments
    ("base", "elastic leaflets, dt 2.5e-5 s (the scene before)", dict()),
    ("dt-half", "elastic leaflets, dt 1.25e-5 s", dict(time_step=1.25e-5, output_interval=800)),
    ("viscosity-2", "leaflet viscosity 2 P, dt 2.5e-5 s", dict(leaflet_viscosity=2)),
    ("viscosity-5", "leaflet viscosity 5 P, dt 2.5e-5 s", dict(leaflet_viscosity=5)),
    ("viscosity-10", "leaflet viscosity 10 P, dt 2.5e-5 s", dict(leaflet_viscosity=10)),
    ("viscosity-5-stop-1", "leaflet viscosity 5 P, stop damping 1 (not 3) kPa s/cm^2, dt 2.5e-5 s",
     dict(leaflet_viscosity=5, stop_damping=1)),
    ("viscosity-10-overlap", "leaflet viscosity 10 P, tips overlapping by 0.1 cm when closed, dt 2.5e-5 s (prm/valve_2d.prm)",
     dict(leaflet_viscosity=10, tip_y=0.0)),  # prm/valve_2d.prm
    ("viscosity-10-IB6", "leaflet viscosity 10 P, IB_6 kernel, dt 2.5e-5 s", dict(leaflet_viscosity=10, kernel="IB_6")),
]
POSITION_UPDATE = option_value("--position-update", ("BDF2",))
if POSITION_UPDATE:
    WORK = WORK.with_name("bench_valve_2d_ringing_bdf2")
    RUNS = [RUNS[0],
            ("base-bdf2", "elastic leaflets, dt 2.5e-5 s, BDF2 positions", dict(position_update="BDF2")),
            ("shipped-bdf2", "leaflet viscosity 10 P, tips overlapping by 0.1 cm when closed, dt 2.5e-5 s (prm/valve_2d.prm), "
             "BDF2 positions", dict(leaflet_viscosity=10, tip_y=0.0, position_update="BDF2"))]
WINDOWS = [0.38, 0.42, 0.46]  # starts of the 2 ms windows of early diastole


def run(design):
    tag, _, arguments = design
    # Against the elastic leaflets with touching tips that the design study chose (grad-div 1).
    arguments = {"output_interval": 400, "leaflet_viscosity": 0, "tip_y": 0.05, "grad_div": 1,
                 "position_update": "midpoint", **arguments}
    text = valve_2d_scene(end_time=END, output=str(WORK / tag), description=f"valve 2D ringing: {tag}", **arguments)
    return (tag, *run_scene(WORK, tag, text))


def window_ranges(rows, key):
    """max - min of @p key over each 2 ms window, as 'a / b / c'."""
    spans = []
    for start in WINDOWS:
        values = [float(r[key]) for r in rows if start <= float(r["time"]) < start + 0.002]
        spans.append(f"{max(values) - min(values):.0f}" if values else "-")
    return " / ".join(spans)


def main():
    results = run_all(WORK, run, RUNS)
    what = {tag: text for tag, text, _ in RUNS}
    windows = ", ".join(f"{w:g}" for w in WINDOWS)
    lines = ["# The 2D valve: ringing of the closed leaflets, time step and leaflet viscosity", "",
             f"`bench/valve_2d_ringing.py`: `prm/valve_2d.prm`'s scene (cells of 0.2 cm, IB_4, Q2 leaflets 0.2 cm thick, "
             f"c = 100 kPa, stop damping 3 kPa s/cm^2 unless given), t = 0 to {END} s, one core per run. Backflow: the mean "
             "of -Q through the closed valve (ml/s, 2D values times D_eff). Ringing: the range (max - min) of the upper "
             f"leaflet's elastic energy (erg per cm of depth) and of its fastest point's speed (cm/s) within 2 ms windows "
             f"starting at t = {windows} s (early diastole). Wall times are rough: runs shared the two cores."
             + (" `--position-update BDF2`: the first row moves the leaflets by the scene's midpoint rule, the others by "
                "BDF2 positions (Coupling/Position update, doc/coupling.md), all in this invocation." if POSITION_UPDATE else ""), "",
             "| run | status | backflow 0.02-0.05 s (ml/s) | backflow 0.36-0.46 s (ml/s) | energy range (erg/cm) | "
             "speed range (cm/s) | peak fluid speed 0.36-0.5 s (cm/s) | wall time (s) |",
             "|---|---|---|---|---|---|---|---|"]
    for tag, summary, rows in results:
        status = status_text(summary, rows)
        cells = [mean_backflow(rows, 0.02, 0.05), mean_backflow(rows, 0.36, 0.46)]
        late = [float(r["max_velocity"]) for r in rows if float(r["time"]) >= 0.36]
        lines.append(f"| {what[tag]} | {status} | "
                     + " | ".join("-" if c is None else f"{c:.1f}" for c in cells)
                     + f" | {window_ranges(rows, 'leaflet-upper_elastic_energy')} | "
                     f"{window_ranges(rows, 'leaflet-upper_max_velocity')} | {max(late) if late else 0:.0f} | "
                     f"{summary.get('wall_time', 0):.0f} |")
    (ROOT / "doc" / ("valve-2d-ringing-bdf2.md" if POSITION_UPDATE else "valve-2d-ringing.md")).write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
