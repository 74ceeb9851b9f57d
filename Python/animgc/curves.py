"""Rate-distortion curves: every method at every target rate, compressed
and compared (compression.compress, which measures with comparison.compare)."""
import os

from .compression import compress
from .inputs import open_input
from .scratch import scratch_directory


def rd_curve(source, methods=("PCA", "S-CPCA"), rates=(0.5, 1.0, 2.0, 4.0), png=None, workdir=None, progress=None,
             **properties):
    """Rate-distortion points: every method at every target rate (whole-file bpvf).

    Returns a list of dicts (Method, TargetBitsPerVertexFrame, the achieved
    GeometryBitsPerVertexFrame and BitsPerVertexFrame, KGError, STED, ...);
    with png, also draws KG error against the achieved geometry rate (the
    part the methods differ in) with matplotlib.
    The files go to workdir (by default a temporary directory, removed when
    the process exits)."""
    proxy = open_input(source)
    scratch = workdir or scratch_directory("animgc-rd-")
    os.makedirs(scratch, exist_ok=True)
    rows = []
    total = len(methods) * len(rates)
    for m, method in enumerate(methods):
        for r, rate in enumerate(rates):
            out = os.path.join(scratch, "%s-%g.agc" % (method, rate))
            figures = compress(proxy, out, method=method, target_bpvf=rate, all_metrics=True, **properties)
            figures["TargetBitsPerVertexFrame"] = rate
            rows.append(figures)
            if progress:
                progress((m * len(rates) + r + 1) / total)
    if png:
        plot_rd(rows, png)
    return rows


def plot_rd(rows, png, metric="KGError"):
    """KG error (or another metric) against geometry bits per vertex-frame, a line per method."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(6, 4.2), dpi=100)
    for method in dict.fromkeys(row["Method"] for row in rows):
        points = sorted((row["GeometryBitsPerVertexFrame"], row[metric]) for row in rows if row["Method"] == method)
        axes.plot([p[0] for p in points], [p[1] for p in points], marker="o", label=method)
    axes.set_xlabel("geometry bits per vertex per frame")
    axes.set_ylabel(metric + (" (%)" if metric.startswith("KG") else ""))
    axes.set_yscale("log")
    axes.grid(True, which="both", alpha=0.3)
    axes.legend()
    figure.tight_layout()
    figure.savefig(png)
    plt.close(figure)
    return png
