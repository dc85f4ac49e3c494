#!/usr/bin/python3
"""What makes the 2D valve close sooner: prm/valve_2d.prm's scene (BDF2 positions, as shipped)
with one leaflet or root property changed at a time, each run for the first 0.5 s of the cycle
(closure under the diastolic load from t = 0, opening, systole, closure, early diastole),
tabulated in doc/valve-2d-closure-knobs.md.

    bench/valve_2d_closure_knobs.py [--reuse] [--jobs N]   (from the repository root, after scripts/setup)

The scene's regurgitant volume per beat (2.3-2.6 ml, doc/results.md) is mostly closing volume,
1.7-1.9 ml: the backflow while the leaflets swing shut after the flow reverses. The stress-free
angle does not change it much (bench/valve_2d_closing.py, midpoint positions). The knobs here are
the others that could make the leaflets start closing before the reversal: stiffer leaflets
(their recoil towards the stress-free shape), thicker ones (bending stiffness), deeper sinuses
(the sinus vortex behind the leaflets) and no leaflet viscosity (which resists the motion). The
same columns as valve_2d_closing.py; the scene is the reference row. About 7 minutes per run on
one core.
"""
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench" / "scenes"))
sys.path.insert(0, str(ROOT / "bench"))
import vtu  # noqa: E402
from study_tools import check_options, closing_volume  # noqa: E402
if __name__ == "__main__":
    check_options(__doc__, flags=("--reuse",), values={"--jobs": int})
from valve_2d_closing import CLOSING_DEFINITIONS, CLOSING_HEADER, END, closing_cells, column  # noqa: E402
from valve_2d_designs import run_all, run_scene  # noqa: E402
from valve_2d_scene import EFFECTIVE_DEPTH, valve_2d_scene  # noqa: E402

WORK = ROOT / "output" / "bench_valve_2d_closure_knobs"
OUTPUT_INTERVAL = 80  # steps of 2.5e-5 s
PLOT_WINDOW = (0.15, 0.4)  # s: the ejection's second half, the reversal and the closure
KNOBS = [  # tag, what, valve_2d_scene arguments (the rest as prm/valve_2d.prm)
    ("scene", "the scene: c = 100 kPa, 0.2 cm thick, 10 P, sinuses 0.5 cm deep", dict()),
    ("c200", "leaflets c = 200 kPa", dict(leaflet_modulus=200)),
    ("c400", "leaflets c = 400 kPa", dict(leaflet_modulus=400)),
    ("thick0.3", "leaflets 0.3 cm thick (3.4 times the bending stiffness)", dict(thickness=0.3)),
    ("sinus0.8", "sinuses 0.8 cm deep", dict(sinus_depth=0.8)),
    ("elastic", "no leaflet viscosity", dict(leaflet_viscosity=0)),
    ("c400-open10", "leaflets c = 400 kPa, meshed 10 degrees open", dict(leaflet_modulus=400, open_degrees=10)),
    ("c400-sinus0.8", "leaflets c = 400 kPa, sinuses 0.8 cm deep", dict(leaflet_modulus=400, sinus_depth=0.8)),
    ("outlet12.4", "the channel 6 cm longer downstream (1.75 times the fluid column)", dict(outlet_x=12.4)),
]


def run(knob):
    tag, _, arguments = knob
    # Fields every 2 ms: the leaflets' opening is read off them around the reversal.
    text = valve_2d_scene(end_time=END, output=str(WORK / tag), output_interval=OUTPUT_INTERVAL,
                          description=f"valve 2D closure: {tag}", **arguments)
    return (knob, *run_scene(WORK, tag, text))


def openings(folder):
    """The valve's opening at each field output: the gap between the leaflets' deformed shapes
    across the axis (the upper leaflet's lowest point minus the lower's highest; negative when
    the closed tips overlap), in cm. Returns (times, widths)."""
    times, widths = [], []
    pieces = lambda name: str(folder / name.replace(".pvtu", ".*.vtu"))
    for (t, upper), (_, lower) in zip(vtu.outputs(folder, "leaflet-upper"), vtu.outputs(folder, "leaflet-lower")):
        a, b = vtu.read(pieces(upper)), vtu.read(pieces(lower))
        times.append(t)
        widths.append((a["points"][:, 1] + a["displacement"][:, 1]).min() - (b["points"][:, 1] + b["displacement"][:, 1]).max())
    return np.array(times), np.array(widths)


def opening_cells(opening, rows):
    """From a run's openings (times, widths) and time series: the widest opening in systole and the
    opening at the flow's reversal (interpolated between outputs), in cm, and the second as a share
    of the first."""
    t, w = opening
    closing = closing_volume(column(rows, "time"), column(rows, "Q_out"), column(rows, "dt"))
    if closing is None:
        return ["-", "-", "-"]
    widest = w[t < closing[1]].max()
    at_reversal = float(np.interp(closing[1], t, w))
    return [f"{widest:.2f}", f"{at_reversal:.2f}", f"{100 * at_reversal / widest:.0f} %"]


def plot(results, opening, file_name):
    """The valve's opening (opening[tag]: times, widths) and the outlet flow against time around
    the closure, one line per run."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(8, 7))
    for (tag, what, _), _, rows in results:
        t, w = opening[tag]
        top.plot(t, w, label=what, lw=2.5 if tag == "scene" else 1)
        bottom.plot(column(rows, "time"), [q * EFFECTIVE_DEPTH for q in column(rows, "Q_out")], lw=2.5 if tag == "scene" else 1)
    top.set_ylabel("opening (cm)")
    top.legend(fontsize=7)
    bottom.axhline(0, color="k", lw=0.5)
    bottom.set_ylabel("outlet flow (ml/s)")
    bottom.set_xlabel("t (s)")
    bottom.set_xlim(*PLOT_WINDOW)
    bottom.set_ylim(-250, 500)
    top.set_title("2D valve: the opening left at the flow's reversal sets the closing volume")
    figure.tight_layout()
    figure.savefig(file_name, dpi=110)


def main():
    results = run_all(WORK, run, KNOBS)
    opening = {tag: openings(WORK / tag) for (tag, _, _), _, _ in results}  # every output read once
    lines = ["# The 2D valve: what makes it close sooner", "",
             "`bench/valve_2d_closure_knobs.py`: `prm/valve_2d.prm`'s scene (dt 2.5e-5 s, cells of 0.2 cm, IB_4, BDF2 "
             "positions, leaflets meshed 25 degrees open, grad-div 10) with one property changed per run, t = 0 to "
             f"{END} s, one core per run, two runs at a time. " + CLOSING_DEFINITIONS + " The opening is the gap "
             "across the axis between the two leaflets' deformed shapes (fields every 2 ms; negative: the closed tips "
             "overlap); the last column is its value at the flow's reversal as a share of its widest.", "",
             "| run | " + CLOSING_HEADER + " | widest opening (cm) | opening at the reversal (cm) | share |",
             "|---" * 12 + "|"]
    for (tag, what, _), summary, rows in results:
        lines.append(f"| {what} | " + " | ".join(closing_cells(summary, rows) + opening_cells(opening[tag], rows)) + " |")
    plot(results, opening, ROOT / "doc" / "valve-2d-closure-knobs.png")
    lines += ["", "![opening and outlet flow around the closure](valve-2d-closure-knobs.png)"]
    (ROOT / "doc" / "valve-2d-closure-knobs.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
