#!/usr/bin/python3
"""The benches' flow volumes (bench/study_tools.py flow_volumes, closing_volume) on a beat whose
volumes are known in closed form. The flow: a forward half-sine A sin(pi t / T) over [0, T], a
backward half-sine -B sin(pi (t - T) / tau) over [T, T + tau] (the closing flow) and then a steady
leak -L (L < B / 5) to the end E. Expected, analytically:
- forward volume 2 A T / pi; backward volume 2 B tau / pi + L (E - T - tau) (trapezoidal rule:
  second order in the step);
- reversal at T; closure, where the backflow falls below a fifth of its peak B (ISO 5840's split of
  the regurgitant volume into closing and leakage volume), at T + tau (1 - asin(0.2) / pi);
- closing volume B tau / pi (1 + sqrt(1 - 0.2^2)), the integral of the closing flow up to there
  (closing_volume sums each step's flow times its step and detects the closure at a sample: its
  error is bounded by one step's flow at the peak, B dt);
- no closing volume for a flow with no forward part or no reversal;
- from_start (bench/demo_3d_beat.py: the series from just before the reversal): the same closing
  volume when a later forward bump (the leaflets' diastolic recoil, 1.3 ml/s in the 3D beat)
  exceeds the flow at the series' start, where taking the series' peak would start there;
- whole_beats: a run's whole beats under a waveform of period 0.8 s (the LV waveform's), by the
  definition of a beat as the time from one systole's onset to the next's: from the start to the
  first onset and then whole periods, a run that reaches no onset as one part beat; with
  part_after, the rest after the last onset as a last part beat if it is at least that long;
- windkessel_periodic_onset: the Windkessel C dP/dt = Q - P / R_p (the demo's R_p 0.79 mmHg s/ml,
  C 1.75 ml/mmHg) over a period of 0.8 s: a = exp(-0.8 / (R_p C)); a steady flow Q0 all period
  holds P = Q0 R_p; the forward half-sine above over [0.05, 0.05 + T] and nothing else gives
  b = A (pi / T) (1 + exp(-T / tau)) / (C (1 / tau^2 + (pi / T)^2)) (the convolution of the
  flow with exp(-t / tau), tau = R_p C, in closed form), second order in the step.
Each at three steps, within the rule's error of the closed forms (tolerances in the checks below),
and the forward volume's error falling at the trapezoidal rule's second order."""
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
from study_tools import closing_volume, flow_volumes, whole_beats, windkessel_periodic_onset  # noqa: E402
from checks import check, exit_status, verdict  # noqa: E402

A, T, B, TAU, L, E = 400.0, 0.3, 150.0, 0.02, 3.0, 0.5  # ml/s and s: the size of the 3D demo's beat


def flow(t):
    if t <= T:
        return A * math.sin(math.pi * t / T)
    if t <= T + TAU:
        return -B * math.sin(math.pi * (t - T) / TAU)
    return -L


forward_exact, backward_exact = 2 * A * T / math.pi, 2 * B * TAU / math.pi + L * (E - T - TAU)
closure_exact = T + TAU * (1 - math.asin(0.2) / math.pi)
closing_exact = B * TAU / math.pi * (1 + math.sqrt(1 - 0.2 ** 2))
errors = []
for steps in (2000, 4000, 8000):
    dt = E / steps
    t = [k * dt for k in range(steps + 1)]
    q = [flow(x) for x in t]
    forward, backward = flow_volumes(t, q)
    # The flow is smooth but for the kinks at T, T + tau: second order away from them, first at them.
    check(f"forward volume, dt {dt:g}", forward, forward_exact, 2e-3 * forward_exact * (2000 / steps))
    check(f"backward volume, dt {dt:g}", backward, backward_exact, 2e-3 * backward_exact * (2000 / steps))
    volume, reversal, closure = closing_volume(t, q, [dt] * len(t))
    check(f"reversal, dt {dt:g}", reversal, T, 1.01 * dt)
    check(f"closure, dt {dt:g}", closure, closure_exact, 1.01 * dt)
    check(f"closing volume, dt {dt:g}", volume, closing_exact, B * dt)
    errors.append(abs(forward - forward_exact))
check("forward volume's convergence rate", math.log2(errors[0] / errors[2]) / 2, 2, 0.3)

# From the last forward sample before the reversal, with a forward bump of C > that sample later on
# (C sin over [E - 0.1, E]): from_start closes at the same place; the series' peak is the bump.
C = 2.0
dt = E / 4000
t = [k * dt for k in range(4001)]
q = [flow(x) + (C * math.sin(math.pi * (x - E + 0.1) / 0.1) + L if x > E - 0.1 else 0) for x in t]
start = max(k for k in range(len(t)) if t[k] < T and q[k] > 0 and q[k] < C)
tail = (t[start:], q[start:], [dt] * (len(t) - start))
volume, reversal, closure = closing_volume(*tail, from_start=True)
check("from_start: reversal", reversal, T, 1.01 * dt)
check("from_start: closing volume", volume, closing_exact, B * dt)
peak_start = closing_volume(*tail)
verdict(f"without from_start the bump is taken for the peak: {peak_start}",
        peak_start is None or peak_start[1] > E - 0.1)

# Nothing to close: no forward flow at all, or forward flow that never reverses.
t = [k * 1e-3 for k in range(101)]
for name, q in (("no forward flow", [-1.0] * len(t)), ("no reversal", [math.sin(math.pi * x) + 0.1 for x in t])):
    result = closing_volume(t, q, [1e-3] * len(t))
    verdict(f"{name} -> {result}", result is None)


def same_beats(beats, expected):
    """Whether the (start, end or None) pairs of beats are those expected."""
    return len(beats) == len(expected) and all(abs(a - x) < 1e-9 and (b is None if y is None else abs(b - y) < 1e-9)
                                               for (a, b), (x, y) in zip(beats, expected))


# Whole beats of runs from 0.05 s (the demo's start) and from mid-beat, period 0.8 s.
for start, end, expected in ((0.05, 0.42, [(0.05, None)]), (0.05, 0.85, [(0.05, 0.8)]), (0.05, 1.6, [(0.05, 0.8), (0.8, 1.6)]),
                             (0.05, 1.65, [(0.05, 0.8), (0.8, 1.6)]), (0.85, 1.65, [(0.85, 1.6)]), (0.8, 1.7, [(0.8, 1.6)])):
    beats = whole_beats(start, end, 0.8)
    verdict(f"whole beats of {start:g}-{end:g} s: {beats}", same_beats(beats, expected))
# With part_after 0.1 s: also the next beat after the last onset when the run goes on 0.1 s past it.
for start, end, expected in ((0.05, 0.85, [(0.05, 0.8)]), (0.05, 0.9, [(0.05, 0.8), (0.8, None)]),
                             (0.05, 1.0, [(0.05, 0.8), (0.8, None)]), (0.05, 0.42, [(0.05, None)])):
    beats = whole_beats(start, end, 0.8, part_after=0.1)
    verdict(f"beats of {start:g}-{end:g} s with the part after 0.1 s: {beats}", same_beats(beats, expected))
# The Windkessel's periodic onset.
RP, C, CYCLE = 0.79, 1.75, 0.8
TAU_WK = RP * C
a, b, periodic = windkessel_periodic_onset([0.0, CYCLE], [100.0, 100.0], RP, C, CYCLE)
check("decay over a period a", a, math.exp(-CYCLE / TAU_WK), 1e-12)
check("steady 100 ml/s: periodic pressure (mmHg)", periodic, 100.0 * RP, 1e-9)
exact_b = A * (math.pi / T) * (1 + math.exp(-T / TAU_WK)) / (C * (1 / TAU_WK ** 2 + (math.pi / T) ** 2))
errors = []
for n in (100, 200, 400):
    times = [0.05 + T * k / n for k in range(n + 1)]
    _, b, periodic = windkessel_periodic_onset(times, [A * math.sin(math.pi * (x - 0.05) / T) for x in times], RP, C, CYCLE)
    errors.append(abs(b - exact_b))
    check(f"half-sine ejection, {n} steps: b (mmHg)", b, exact_b, 1e-3 * exact_b)
    check("  periodic onset b / (1 - a) (mmHg)", periodic, exact_b / (1 - math.exp(-CYCLE / TAU_WK)), 1e-3 * exact_b)
order = math.log2(errors[1] / errors[2])
verdict(f"its error falls at order {order:.2f} (second)", 1.8 < order < 2.2)
exit_status()
