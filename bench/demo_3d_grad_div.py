#!/usr/bin/python3
"""What does a stronger grad-div stabilization cost the 3D valve's opening? The aortic-root demo
(prm/aortic_root_demo.prm, its window 0.05-0.085 s: the closed valve, the flow turning forward
and the leaflets opening) as shipped, at each Fluid/Grad-div stabilization value given (the
scene: 10). Grad-div 100 held the wall of the closed valve at n = 12 over a long diastole
(bench/demo_3d_sealing.py), where 10 let it grow; this tells whether it also slows the opening
(in 2D it cost 3 % of the forward volume, doc/valve-2d-sealing.md).

For each value: the wall time, GMRES iterations per step, the forward and backward volume, the
peak inflow, the peak speed, the leaflets' largest displacement and node speed at the end, the
wall's largest elastic energy and the velocity divergence (L2) at the end; in brackets the
difference from the first value. Writes doc/demo-3d-grad-div.md (--grid 8) or
doc/demo-3d-grad-div-n<grid>.md.

    bench/demo_3d_grad_div.py [--reuse] [--grad-div 10,100] [--grid 8]
                              (from the repository root, after scripts/run-demo built the model)
n = 8 takes about 2 minutes per value on this machine's 2 cores, n = 12 about 8.
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from study_tools import check_options, flow_volumes, numbers, option_value, with_grad_div  # noqa: E402
if __name__ == "__main__":
    check_options(__doc__, flags=("--reuse",), values={"--grad-div": numbers(float), "--grid": int})
# demo_3d_accuracy reads its options at import: after the check.
import demo_3d_accuracy as study  # noqa: E402

GRAD_DIVS = option_value("--grad-div", numbers(float), [10, 100])
GRID = option_value("--grid", int, 8)
WORK = study.ROOT / "output" / "bench_demo_3d_grad_div"
END = 0.085  # the demo's End time


def run(grad_div):
    dt = study.TIME_STEPS[GRID]
    name = f"{study.tag(GRID, dt)}-grad-div-{grad_div:g}"
    text = with_grad_div(study.scene(GRID, dt, end=END, work=WORK, leaflets_with_grid=GRID != 8, kernel=None), grad_div)
    text = text.replace(f"set Output directory = {WORK / study.tag(GRID, dt)}", f"set Output directory = {WORK / name}")
    summary, _, rows = study.run_scene(text, WORK, name)
    if summary["status"] != "completed":
        sys.exit(f"bench/demo_3d_grad_div.py: the run at grad-div {grad_div:g} did not complete; see {WORK / name}.log")
    t = [float(r["time"]) for r in rows]
    q = [float(r["Q_in"]) for r in rows]
    forward, backward = flow_volumes(t, q)
    last = rows[-1]
    leaflet = lambda quantity: max(float(last[k]) for k in last if k.startswith("leaflet-") and k.endswith(quantity))
    return dict(grad_div=grad_div, wall=summary["wall_time"], dt=dt,
                iterations=sum(float(r["linear_iterations"]) for r in rows) / len(rows),
                forward=forward, backward=backward, peak_inflow=max(q),
                peak_speed=max(float(r["max_velocity"]) for r in rows),
                displacement=leaflet("_max_displacement"), leaflet_speed=leaflet("_max_velocity"),
                wall_energy=max(float(r["wall_elastic_energy"]) for r in rows),
                divergence=float(last["divergence_l2"]))


COLUMNS = [("wall", "wall time (s)", ".0f"), ("iterations", "GMRES per step", ".1f"),
           ("forward", "forward volume (ml)", ".3f"), ("backward", "backward volume (ml)", ".3f"),
           ("peak_inflow", "peak inflow (ml/s)", ".1f"), ("peak_speed", "peak speed (cm/s)", ".1f"),
           ("displacement", f"leaflet displacement at {END} s (cm)", ".3f"),
           ("leaflet_speed", "leaflet node speed at the end (cm/s)", ".1f"),
           ("wall_energy", "largest wall elastic energy (erg)", ".0f"),
           ("divergence", "velocity divergence L2 at the end", ".1f")]


def main():
    rows = [run(g) for g in GRAD_DIVS]
    first = rows[0]
    lines = ["# Grad-div stabilization in the 3D valve's opening", "",
             f"`bench/demo_3d_grad_div.py --grad-div {','.join(f'{g:g}' for g in GRAD_DIVS)} --grid {GRID}`: "
             f"`prm/aortic_root_demo.prm` from 0.05 to {END} s on {GRID} x {GRID} x {2 * GRID} Q2 cells, "
             f"dt {first['dt']:g} s, 2 ranks, one run at a time"
             + (" (--reuse: a run whose scene is unchanged is read from an earlier invocation)" if "--reuse" in sys.argv else
                ", all in one invocation")
             + f". In brackets: the difference from grad-div {first['grad_div']:g} in per cent.", "",
             "| grad-div (P) | " + " | ".join(title for _, title, _ in COLUMNS) + " |",
             "|---|" + "---|" * len(COLUMNS)]
    for r in rows:
        cells = []
        for key, _, fmt in COLUMNS:
            cell = format(r[key], fmt)
            if r is not first and first[key]:
                cell += f" ({100 * (r[key] - first[key]) / abs(first[key]):+.1f} %)"
            cells.append(cell)
        lines.append(f"| {r['grad_div']:g} | " + " | ".join(cells) + " |")
    lines.append("")
    out = study.ROOT / "doc" / ("demo-3d-grad-div.md" if GRID == 8 else f"demo-3d-grad-div-n{GRID}.md")
    out.write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
