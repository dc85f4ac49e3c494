#!/usr/bin/python3
"""What the 2D valve's closing volume costs: prm/valve_2d.prm's scene with the leaflets meshed
(stress-free) at other angles from their closed position, each run for the first 0.5 s of the
cycle (closure under the diastolic load from t = 0, opening, systole, closure, early diastole),
tabulated in doc/valve-2d-closing.md.

    bench/valve_2d_closing.py [--reuse] [--jobs N]   (from the repository root, after scripts/setup)

The closing volume (study_tools.closing_volume, as ISO 5840 defines it) is the fluid the
leaflets sweep back after the flow reverses: leaflets whose stress-free shape is nearer to
closed should start closing earlier, as the forward flow slows, but they open less and cost
pressure in systole. Per angle: the forward volume, the closing volume and how long the closure
took, the leakage through the closed valve (0.36-0.5 s), the peak pressure drop across the valve
(LV minus aortic pressure in systole), the peak fluid speed, and the wall time. The scene's 25
degrees is the reference row. Volumes are 2D values times D_eff (ml). About 7 minutes per run
on one core.
"""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench" / "scenes"))
sys.path.insert(0, str(ROOT / "bench"))
from study_tools import check_options, closing_volume, flow_volumes  # noqa: E402
if __name__ == "__main__":
    check_options(__doc__, flags=("--reuse",), values={"--jobs": int})
from valve_2d_designs import run_all, run_scene, status_text  # noqa: E402
from valve_2d_scene import EFFECTIVE_DEPTH, valve_2d_scene  # noqa: E402

WORK = ROOT / "output" / "bench_valve_2d_closing"
END = 0.5
SCENE_ANGLE = 25  # degrees, prm/valve_2d.prm's open_degrees
ANGLES = [25, 15, 10, 5]
LEAK_WINDOW = (0.36, 0.5)


def run(angle):
    tag = f"open-{angle}"
    text = valve_2d_scene(end_time=END, output=str(WORK / tag), output_interval=400, open_degrees=angle,
                          description=f"valve 2D, leaflets meshed {angle} degrees open", position_update="midpoint")
    return (angle, *run_scene(WORK, tag, text))


def column(rows, name):
    return [float(r[name]) for r in rows]


CLOSING_HEADER = ("status | forward volume (ml) | closing volume (ml) | closure took (ms) | leakage (ml) | "
                  "peak pressure drop (mmHg) | peak fluid speed (cm/s) | wall time (s)")
CLOSING_DEFINITIONS = ("The closing volume runs from the end of forward flow to the closure, when the backflow has "
                       "fallen below a fifth of its peak; the leakage is the backflow volume over "
                       f"{LEAK_WINDOW[0]}-{LEAK_WINDOW[1]} s, after the closure. The pressure drop is the peak of "
                       "P_in - P_out (the inlet's and the outlet's mean pressures) while the flow is forward. "
                       "2D volumes times D_eff (ml).")


def closing_cells(summary, rows):
    """The table cells of CLOSING_HEADER for one 0.5 s run: its status, forward, closing and
    leakage volumes, the closure's duration, the peak pressure drop and fluid speed, wall time."""
    t, q, dt = column(rows, "time"), column(rows, "Q_out"), column(rows, "dt")
    forward, _ = flow_volumes(t, q)
    closing = closing_volume(t, q, dt) if t[-1] >= LEAK_WINDOW[0] else None
    after = [i for i in range(len(t)) if LEAK_WINDOW[0] <= t[i] < LEAK_WINDOW[1]]
    leakage = (flow_volumes([t[i] for i in after], [q[i] for i in after])[1] * EFFECTIVE_DEPTH
               if t[-1] >= LEAK_WINDOW[1] - 1e-9 else None)
    drop = max((p_lv - p_ao for p_lv, p_ao, flow in zip(column(rows, "P_in"), column(rows, "P_out"), q) if flow > 0),
               default=0.0)
    return [status_text(summary, rows), f"{forward * EFFECTIVE_DEPTH:.1f}",
            "-" if closing is None else f"{closing[0] * EFFECTIVE_DEPTH:.2f}",
            "-" if closing is None else f"{1000 * (closing[2] - closing[1]):.0f}",
            "-" if leakage is None else f"{leakage:.2f}", f"{drop:.1f}",
            f"{max(column(rows, 'max_velocity')):.0f}", f"{summary.get('wall_time', 0):.0f}"]


def main():
    results = run_all(WORK, run, ANGLES)
    lines = ["# The 2D valve: the leaflets' stress-free angle against the closing volume", "",
             f"`bench/valve_2d_closing.py`: `prm/valve_2d.prm`'s scene (dt 2.5e-5 s, cells of 0.2 cm, IB_4, leaflets "
             "c = 100 kPa with 10 P viscosity, grad-div 10) with the leaflets meshed at other angles from their closed "
             f"position (the scene: {SCENE_ANGLE} degrees), t = 0 to {END} s, one core per run. " + CLOSING_DEFINITIONS,
             "", "| meshed open (degrees) | " + CLOSING_HEADER + " |", "|---|---|---|---|---|---|---|---|---|"]
    for angle, summary, rows in results:
        name = f"{angle} (the scene)" if angle == SCENE_ANGLE else f"{angle}"
        lines.append(f"| {name} | " + " | ".join(closing_cells(summary, rows)) + " |")
    (ROOT / "doc" / "valve-2d-closing.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
