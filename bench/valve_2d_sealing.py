#!/usr/bin/python3
"""What it takes for the closed 2D valve to seal: prm/valve_2d.prm's scene as it was before this
study (viscous leaflets, tips overlapping by 0.1 cm, grad-div 1) for the first 0.5 s with one
resolution, contact or fluid knob changed at a time, tabulated in doc/valve-2d-sealing.md.

    bench/valve_2d_sealing.py [--reuse] [--jobs N]   (from the repository root, after scripts/setup)

Per run: the forward volume, the volume that flows back from the end of systole to 0.36 s (the
valve closing), the mean backflow through the closed valve over 0.36-0.5 s (early diastole),
the peak |u| and the wall time. A beat's regurgitant volume is about the closing volume plus
0.45 s of the diastolic backflow. Volumes and flows are 2D values times D_eff (ml, ml/s).
About 9 minutes per run on one core, 18 at half the step.

Not in the table: the fluid cells around the leaflets refined once (valve_2d_scene(band_level=1),
0.1 cm) rang at dt 2.5e-5 s (leaflet points at 300 cm/s, fluid at 900 cm/s through the first
closure, measured): the finer kernel couples less fluid mass to each point, and at dt/2 the run
takes about 45 minutes.
"""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench" / "scenes"))
sys.path.insert(0, str(ROOT / "bench"))
from study_tools import check_options  # noqa: E402
if __name__ == "__main__":
    check_options(__doc__, flags=("--reuse",), values={"--jobs": int})
from valve_2d_designs import mean_backflow, run_all, run_scene, status_text  # noqa: E402
from valve_2d_scene import EFFECTIVE_DEPTH, valve_2d_scene  # noqa: E402

WORK = ROOT / "output" / "bench_valve_2d_sealing"
END = 0.5
CLOSING = (0.25, 0.36)  # from before the end of forward flow to the closed valve
RUNS = [  # tag, what, valve_2d_scene arguments
    ("scene", "the scene before: cells of 0.2 cm, IB_4, 2 points per spacing, dt 2.5e-5 s, grad-div 1", dict()),
    ("IB_3", "the narrower IB_3 kernel", dict(kernel="IB_3")),
    ("points-3", "3 Lagrangian points per Eulerian spacing", dict(point_density=3)),
    ("overlap-0.2", "tips overlapping by 0.2 cm when closed", dict(tip_y=-0.05)),
    ("dt-half", "dt 1.25e-5 s", dict(time_step=1.25e-5, output_interval=800)),
    ("grad-div-10", "grad-div stabilization 10 (not 1)", dict(grad_div=10)),
    ("grad-div-100", "grad-div stabilization 100", dict(grad_div=100)),
]


def run(design):
    tag, _, arguments = design
    # Against the scene as it was before this study: grad-div 1.
    arguments = {"output_interval": 400, "grad_div": 1, **arguments}
    text = valve_2d_scene(end_time=END, output=str(WORK / tag), description=f"valve 2D sealing: {tag}",
                          position_update="midpoint", **arguments)
    return (tag, *run_scene(WORK, tag, text))


def volume(rows, start, end, sign):
    """Integral of max(0, sign Q_out) over [start, end) times D_eff (ml)."""
    return sum(max(0.0, sign * float(r["Q_out"])) * float(r["dt"]) for r in rows
               if start <= float(r["time"]) < end) * EFFECTIVE_DEPTH


def main():
    results = run_all(WORK, run, RUNS)
    what = {tag: text for tag, text, _ in RUNS}
    lines = ["# The 2D valve: what it takes to seal", "",
             f"`bench/valve_2d_sealing.py`: `prm/valve_2d.prm`'s scene before this study (grad-div 1) with one knob changed, t = 0 to {END} s, one core "
             f"per run. Closing volume: the backflow (ml) over {CLOSING[0]}-{CLOSING[1]} s, while the valve closes; "
             "diastolic backflow: the mean of -Q through the closed valve (ml/s) over 0.36-0.5 s. A beat's regurgitant "
             "volume is about the closing volume plus 0.45 s of the diastolic backflow (the goal: under 1 ml). "
             "2D values times D_eff. Wall times are rough: runs shared the two cores.", "",
             "| run | status | forward volume (ml) | closing volume (ml) | diastolic backflow (ml/s) | "
             "regurgitant estimate (ml) | peak fluid speed (cm/s) | mean L2 norm of div u, 0.36-0.5 s (1/s cm) | "
             "GMRES iterations per step | wall time (s) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for tag, summary, rows in results:
        status = status_text(summary, rows)
        closing = volume(rows, *CLOSING, -1)
        diastolic = mean_backflow(rows, 0.36, END)
        estimate = "-" if diastolic is None else f"{closing + 0.45 * diastolic:.2f}"
        late = [float(r["divergence_l2"]) for r in rows if 0.36 <= float(r["time"]) < END]
        divergence = sum(late) / len(late) if late else float("nan")
        lines.append(f"| {what[tag]} | {status} | {volume(rows, 0, END, 1):.1f} | {closing:.2f} | "
                     + ("-" if diastolic is None else f"{diastolic:.2f}")
                     + f" | {estimate} | {max(float(r['max_velocity']) for r in rows):.0f} | {divergence:.0f} | "
                     f"{summary['average_linear_iterations']:.1f} | {summary.get('wall_time', 0):.0f} |")
    lines += ["", "The diastolic leak is a fluid effect, not a structural one. Closed under load, the tips stay 0.13-0.16 cm "
              "apart (1.5 node spacings, inside each other's IB_4 kernel, which reaches 2) whether the stop presses them "
              "0.1 or 0.2 cm into each other, and in the scene before the velocity near the closed leaflets alternated by "
              "+-50 cm/s from node to node (t = 0.45 s). Neither more Lagrangian points, a narrower kernel nor half the time step "
              "changes the leak. What does is the discrete divergence of the Taylor-Hood velocity at the pressure jump "
              "across the leaflets: the grad-div term penalises it (its L2 norm falls 6 and 27 times at 10 and 100), and "
              "the leak falls with it. prm/valve_2d.prm now uses grad-div 10: at 100 the forward volume falls by 3 % and "
              "the closing volume grows, so the total regurgitation is no smaller."]
    (ROOT / "doc" / "valve-2d-sealing.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
