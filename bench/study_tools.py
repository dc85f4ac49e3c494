"""Helpers shared by the benches: the executables, a scene's short variant, the root scene without
its excluded region or with another grad-div, flow volumes, the closing volume, a report that keeps its notes, the error-against-time plot,
and the check of a bench's command line."""
import json
import math
import os
import re
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BINARY_VARIABLES = {"valsalva": "VALSALVA_BINARY", "valsalva-model": "VALSALVA_MODEL_BINARY"}


def executable(name):
    """build/app/<name> (valsalva or valsalva-model), or the file the environment variable
    VALSALVA_BINARY (or VALSALVA_MODEL_BINARY) names: a copy of a build, so that a long bench
    can go on while the tree is rebuilt."""
    return Path(os.environ.get(BINARY_VARIABLES[name], ROOT / "build" / "app" / name))


MMHG = 1333.2239  # dyn/cm^2 in one mmHg


# The 3D demo's step at n x n x 2n cells once the leaflets carry a load. Under the full diastolic
# load the Driessen leaflets stiffen, and their thin-wall step limit falls below the accuracy study's
# steps (at n = 8, 1.7e-4 s against dt = 2e-4 s after 5 ms). Half the study's steps, shrinking as
# h^(3/2). Once the fibres are fully stretched (c 1-3 MPa) these are still 0.7-1.1 times the
# re-estimated limit and the runs warn (doc/results.md).
LOADED_LEAFLET_STEPS = {8: 1e-4, 12: 6.25e-5, 16: 4e-5}


def numbers(kind):
    """A parser of a comma-separated list of kind (int or float) values, such as 8,12,16."""
    def parse(text):
        return [kind(x) for x in text.split(",")]
    parse.what = f"a comma-separated list of {'integers' if kind is int else 'numbers'}"
    return parse


VALUE_KINDS = {int: "an integer", float: "a number", str: "a value"}
# The delta kernels a part can name (source/coupling/delta_kernels.cc, kernel_names()).
KERNEL_NAMES = ("variational", "IB_3", "IB_4", "IB_6")


def check_options(doc, flags=(), values=None, positional=False):
    """Checks the bench's command line before it starts any run: with -h or --help prints doc (the
    bench's docstring, its usage) and exits; exits with a message that names the argument when it is
    not one of flags (options alone) or values (option -> int, float, str, numbers(kind), or a tuple
    of the valid words), or when an option of values lacks its value or the value does not parse.
    With positional, arguments that are not options (no leading --) are the bench's to read.
    The benches read sys.argv by hand: without this a mistyped option would be ignored and hours of
    runs started with the defaults."""
    values = values or {}
    script = f"bench/{Path(sys.argv[0]).name}"
    arguments = sys.argv[1:]
    if "-h" in arguments or "--help" in arguments:
        print(doc.strip())
        sys.exit(0)
    options = " ".join(sorted(list(flags) + [f"{v} VALUE" for v in values])) or "no options"
    index = 0
    while index < len(arguments):
        argument = arguments[index]
        if argument in flags or (positional and not argument.startswith("--")):
            index += 1
            continue
        if argument not in values:
            sys.exit(f"{script}: unknown argument '{argument}'; it takes {options} (--help shows what they do)")
        kind = values[argument]
        if index + 1 == len(arguments) or arguments[index + 1].startswith("--"):
            sys.exit(f"{script}: {argument} needs a value ({script} --help)")
        value = arguments[index + 1]
        if isinstance(kind, tuple):
            if value not in kind:
                sys.exit(f"{script}: {argument} {value}: expected one of {', '.join(kind)}")
        else:
            try:
                parsed(kind, value)
            except ValueError:
                what = getattr(kind, "what", VALUE_KINDS.get(kind, "a valid value"))
                sys.exit(f"{script}: {argument} {value}: expected {what}")
        index += 2


def positional_arguments(valued_options):
    """The command line's arguments that are neither options (a leading --) nor the value after
    one of valued_options (for a bench whose check_options was given positional=True)."""
    arguments = sys.argv[1:]
    return [a for i, a in enumerate(arguments) if not a.startswith("--") and (i == 0 or arguments[i - 1] not in valued_options)]


def parsed(kind, text):
    """text read as kind (as check_options takes it): a tuple of words keeps the word."""
    return text if isinstance(kind, tuple) else kind(text)


def option_value(name, kind, default=None):
    """The value that follows the option name on the command line, read as kind (int, float, str,
    numbers(kind) or a tuple of words, as for check_options), or default when name is absent. The
    benches' one reader of their values: check_options has made sure they parse."""
    return parsed(kind, sys.argv[sys.argv.index(name) + 1]) if name in sys.argv else default


def short_variant(text, output_directory, end_time, edits=()):
    """A scene's text with its output in output_directory, ending at end_time, without field
    output, and with each (old, new) of edits replaced."""
    text = re.sub(r"set Output directory *=.*", f"set Output directory = {output_directory}", text)
    text = re.sub(r"set End time *=.*", f"set End time  = {end_time}", text)
    text = re.sub(r"set Field output interval *=.*", "set Field output interval = 0", text)
    for old, new in edits:
        text = text.replace(old, new)
    return text


def without_excluded_region(text):
    """The scene with the blood pocket between wall and box (no Fluid/Excluded region)."""
    edited = re.sub(r"  subsection Excluded region\n.*?\n  end\n", "", text, count=1, flags=re.S)
    assert edited != text, "the demo scene is expected to have a Fluid/Excluded region"
    return edited


def with_grad_div(text, grad_div):
    """The scene with Fluid/Grad-div stabilization = grad_div."""
    text, count = re.subn(r"set Grad-div stabilization *=.*", f"set Grad-div stabilization = {grad_div:g}", text)
    assert count == 1, "the scene has no Fluid/Grad-div stabilization entry to replace"
    return text


def with_position_update(text, update):
    """The scene with Coupling/Position update = update (midpoint or BDF2), at the top of its one
    Coupling section."""
    text, count = re.subn(r"\nsubsection Coupling\n", f"\nsubsection Coupling\n  set Position update = {update}\n", text)
    assert count == 1, "the scene is expected to have one Coupling section"
    return text


def demo_scene_as_benched():
    """prm/aortic_root_demo.prm with the midpoint rule (Coupling/Position update's default) in
    place of its BDF2 positions and their comment: the 3D benches' documented runs predate the
    demo's BDF2 (24 December 2026), and so they rerun as documented and --reuse finds them. A
    bench's --position-update BDF2 (with_position_update) puts BDF2 back."""
    text = (ROOT / "prm" / "aortic_root_demo.prm").read_text()
    text, count = re.subn(r"\n(?:  #.*\n)*  set Position update = BDF2\n", "\n", text)
    assert count == 1, "prm/aortic_root_demo.prm is expected to set Coupling/Position update = BDF2 once"
    return text


def with_leaflets_at_quadrature(text):
    """The 3D scene with its three leaflets coupled at Gauss points (Point density) instead of their nodes."""
    text, count = re.subn(r"set Coupling points *= *nodes", "set Coupling points = quadrature", text)
    assert count == 3, "the scene does not couple its three leaflets at their nodes"
    return text


def flow_volumes(t, q):
    """Forward and backward volumes of the flow q over the times t (trapezoidal rule)."""
    forward = sum(0.5 * (max(q[i], 0) + max(q[i - 1], 0)) * (t[i] - t[i - 1]) for i in range(1, len(t)))
    backward = sum(0.5 * (max(-q[i], 0) + max(-q[i - 1], 0)) * (t[i] - t[i - 1]) for i in range(1, len(t)))
    return forward, backward


def closing_volume(t, q, dt, from_start=False):
    """The closing volume of one cycle's outlet flow q at times t with steps dt: the backflow from
    the end of forward flow (the first change of q from forward to backward after its peak, or
    with from_start after q's first value, forward) to the valve's closure, the first time after
    that when the backflow has fallen below a fifth of its peak (ISO 5840 splits the regurgitant
    volume so, into closing and leakage volume). Returns (volume, time of reversal, time of
    closure), or None when the cycle has no forward flow, no reversal or no closure."""
    if not q or max(q) <= 0:
        return None
    top = 0 if from_start else q.index(max(q))
    reversal = next((i for i in range(top + 1, len(q)) if q[i - 1] > 0 >= q[i]), None)
    if reversal is None:
        return None
    peak = 0.0
    for i in range(reversal, len(q)):
        peak = max(peak, -q[i])
        if -q[i] < 0.2 * peak and i > reversal:
            volume = sum(max(0.0, -q[j]) * dt[j] for j in range(reversal, i))
            return volume, t[reversal], t[i]
    return None


def windkessel_periodic_onset(t, q, peripheral_resistance, compliance, cycle):
    """Where a beat's outflow q (ml/s) at times t would leave the Windkessel, C dP/dt = Q - P / R_p
    (mmHg), if every beat had it: the flow of t as given and none in the rest of a period of cycle
    s (before the beat's first time: the valve still shut). Exact over each step for the flow held
    at its mean over the step (second order in the step). Returns (a, b, periodic) for P_end = a P_start + b over one period
    (a = exp(-cycle / (R_p C))) and the pressure at the onset that the beat repeats,
    periodic = b / (1 - a); the onsets of k such beats from P0 approach it as a^k."""
    tau = peripheral_resistance * compliance
    b = 0.0
    for i in range(1, len(t)):
        h = t[i] - t[i - 1]
        b = b * math.exp(-h / tau) + 0.5 * (q[i] + q[i - 1]) * peripheral_resistance * (1 - math.exp(-h / tau))
    # The period's rest comes first and without flow: it decays P_start (in a), and adds nothing to b.
    a = math.exp(-cycle / tau)
    return a, b, b / (1 - a)


def whole_beats(start, end, cycle, part_after=None):
    """The whole beats of a run from start to end under a waveform of period cycle: the first from
    start to the next systole's onset (the next multiple of cycle), then each period [k cycle,
    (k + 1) cycle] that the run reaches the end of. A run that reaches no onset is one part beat,
    (start, None); the part after the last onset reached is left out, unless the run goes on
    part_after (s) or more past it: then it ends the list as a part beat, (onset, None)."""
    onsets = [cycle * k for k in range(int(math.floor(start / cycle + 1e-9)) + 1, int(math.floor(end / cycle + 1e-9)) + 1)]
    if not onsets:
        return [(start, None)]
    last_part = [(onsets[-1], None)] if part_after is not None and end - onsets[-1] >= part_after - 1e-9 else []
    return list(zip([start] + onsets[:-1], onsets)) + last_part


def earlier_part(bench, extend_from, earlier_work, work, name, rerun, earlier_name=None):
    """For a bench's --extend-from T: the run earlier_work/earlier_name (name if None) to T must
    have completed (a run writes a checkpoint at its end), else the bench exits with a message that
    says so. Returns the checkpoint to resume from, in a copy of that run at work/name (None unless
    rerun: a --reuse of the extended run reads it as it is), and the wall time of the parts before
    (the run's, or the total of the runs it extends itself)."""
    earlier = earlier_work / (earlier_name or name)
    summary_file = earlier / "summary.json"
    summary = json.loads(summary_file.read_text()) if summary_file.exists() else {"status": "missing"}
    if summary["status"] != "completed" or not summary.get("latest_checkpoint"):
        sys.exit(f"{bench} --extend-from {extend_from:g}: {earlier} holds no completed run "
                 f"(status: {summary['status']}); run the bench with --end {extend_from:g} first")
    total = earlier / "total_wall_time.txt"
    earlier_wall = float(total.read_text()) if total.exists() else summary["wall_time"]
    if not rerun:
        return None, earlier_wall
    shutil.rmtree(work / name, ignore_errors=True)
    shutil.copytree(earlier, work / name)
    # The copy's summary is the earlier run's: a restart that dies before it writes its own must
    # read as missing, not as that run completed (a report of the earlier part under this name).
    (work / name / "summary.json").unlink()
    return work / name / "checkpoints" / Path(summary["latest_checkpoint"]).name, earlier_wall


def record_total_wall_time(folder, summary, earlier_wall):
    """The extended run's wall time with its earlier parts', written to folder/total_wall_time.txt
    (which earlier_part reads when this run is extended in turn)."""
    wall = summary.get("wall_time", 0) + earlier_wall
    if "wall_time" in summary:
        (folder / "total_wall_time.txt").write_text(f"{wall}\n")
    return wall


NOTES_MARKER = "<!-- notes: kept when the bench rewrites this file -->"


def write_keeping_notes(path, lines):
    """Writes the report lines to path, followed by what the earlier file held below NOTES_MARKER:
    what a user wrote there (when and how a run was made) outlives a bench's rewrite."""
    earlier = path.read_text() if path.exists() else ""
    if NOTES_MARKER in earlier:
        lines = lines + [NOTES_MARKER + earlier.split(NOTES_MARKER, 1)[1].rstrip("\n"), ""]
    path.write_text("\n".join(lines))


def plot_differences_against_time(rows, reference, series, name_of, file_name, xlabel, reference_name, marker="o"):
    """Relative difference of each (key, label) in series from the reference run, against the
    runs' wall time; each run is annotated with name_of(run) at its first series' point."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    others = [r for r in rows if r is not reference]
    relative = lambda r, key: abs(r[key] - reference[key]) / abs(reference[key]) + 1e-4
    for key, label in series:
        ax.loglog([r["wall"] for r in others], [relative(r, key) for r in others], marker, label=label)
    for r in others:
        ax.annotate(name_of(r), (r["wall"], relative(r, series[0][0])), fontsize=7)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(f"relative difference from {reference_name}")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(file_name, dpi=100)
