"""Helpers shared by the accuracy-against-cost benches: flow volumes and the error-against-time plot."""


def flow_volumes(t, q):
    """Forward and backward volumes of the flow q over the times t (trapezoidal rule)."""
    forward = sum(0.5 * (max(q[i], 0) + max(q[i - 1], 0)) * (t[i] - t[i - 1]) for i in range(1, len(t)))
    backward = sum(0.5 * (max(-q[i], 0) + max(-q[i - 1], 0)) * (t[i] - t[i - 1]) for i in range(1, len(t)))
    return forward, backward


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
