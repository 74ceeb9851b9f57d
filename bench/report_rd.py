"""Plots and tables of the rate-distortion benchmark (docs/BENCHMARKS.md).

Run after bench/run_rd.py:  /usr/bin/python3 bench/report_rd.py > bench/results/rd-report.md
(Debian's Python with python3-matplotlib; build/bin/animgc-pvpython works too)
Reads bench/results/rd-*.jsonl, writes docs/images/rd-<sequence>.png and
prints the Markdown report. Rates are geometry-only bits per vertex per frame;
KG is the per-frame-centroid form (docs/METRICS.md).
"""
import glob
import json
import math
import os
import sys

import warnings

import matplotlib

matplotlib.use("Agg")
warnings.filterwarnings("ignore", category=RuntimeWarning)  # empty CPCA bands outside a seed's range
import matplotlib.pyplot as plt
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
IMAGES = os.path.join(HERE, "..", "docs", "images")
OURS = ["S-CPCA non-uniform", "S-CPCA uniform", "CPCA", "PCA", "SVD"]
# The same coders without PRED (issue 18), for the prediction's gain, and
# S-CPCA with the parallelogram instead of the default least-squares prediction.
UNPREDICTED = ["S-CPCA without prediction", "CPCA without prediction", "S-CPCA parallelogram prediction"]
PEERS = ["SZ3", "quant+delta+zstd", "ZFP", "Draco", "meshoptimizer+zstd"]
# Issue 18: fewer geometry bits than the best peer by this factor (5x elsewhere).
TARGET_RATIO = {"horse-gallop": 3.0}
TARGETS = [2.0, 0.5, 0.1]
THESIS = {"cow": "S-CPCA (thesis Table 2.5): KG 0.1740 at 2.09 bpvf, 0.0737 at 3.33, 0.0294 at 5.07; "
                 "CPCA (Sattler et al.): 1.47 at 2, 0.5 at 3.8",
          "chicken": "S-CPCA (thesis Table 2.6): KG 0.0059 at 1.84 bpvf, 0.0031 at 2.93; CPCA: 0.139 at 2.8"}


def front(points, metric="kg"):
    """Lower envelope: points sorted by rate whose error beats every cheaper one."""
    best = math.inf
    out = []
    for p in sorted(points, key=lambda p: p["bpvf"]):
        if p[metric] < best and p[metric] > 0:
            out.append(p)
            best = p[metric]
    return out


def rate_at(points, target, metric="kg"):
    """bpvf where the front crosses target (log-log interpolation), or None.
    When even the cheapest point beats the target, its rate is an upper
    bound of what is needed: returned as a negative number."""
    f = front(points, metric)
    for a, b in zip(f, f[1:]):
        if a[metric] >= target >= b[metric]:
            t = (math.log(target) - math.log(a[metric])) / (math.log(b[metric]) - math.log(a[metric]))
            return math.exp(math.log(a["bpvf"]) + t * (math.log(b["bpvf"]) - math.log(a["bpvf"])))
    if f and f[0][metric] <= target:
        return -f[0]["bpvf"]
    return None


def error_at(points, rate, metric="kg"):
    """Error of the front at a rate (log-log interpolation), or None outside it."""
    f = front(points, metric)
    for a, b in zip(f, f[1:]):
        if a["bpvf"] <= rate <= b["bpvf"]:
            t = (math.log(rate) - math.log(a["bpvf"])) / (math.log(b["bpvf"]) - math.log(a["bpvf"]))
            return math.exp(math.log(a[metric]) + t * (math.log(b[metric]) - math.log(a[metric])))
    return None


def fmt(v, digits=3):
    if v is None:
        return "-"
    return ("<= %.*f" % (digits, -v)) if v < 0 else ("%.*f" % (digits, v))


report = []
for path in sorted(glob.glob(os.path.join(HERE, "results", "rd-*.jsonl"))):
    name = os.path.basename(path)[3:-6]
    rows = [json.loads(line) for line in open(path) if line.strip()]
    by_codec = {}
    extra = {}
    for r in rows:
        if "bpvf" in r:
            by_codec.setdefault(r["codec"], []).append(r)
        else:
            extra[r["codec"]] = r["bytes"]
    seeds = sorted({r["setting"].split("seed=")[1] for r in by_codec.get("CPCA", [])})
    cpca_by_seed = {s: [r for r in by_codec.get("CPCA", []) if r["setting"].endswith("seed=" + s)] for s in seeds}

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
    for ax, metric, label in ((axes[0], "kg", "KG error (%)"), (axes[1], "sted", "STED")):
        for codec in OURS[:2] + ["PCA", "SVD"] + UNPREDICTED[:1] + PEERS:
            pts = front(by_codec.get(codec, []), metric)
            if pts:
                ax.plot([p["bpvf"] for p in pts], [p[metric] for p in pts], marker="o", ms=3,
                        lw=2.2 if codec.startswith("S-CPCA") else 1.2, label=codec)
        if cpca_by_seed:
            grid = np.geomspace(0.3, 40, 60)
            curves = np.array([[error_at(v, g, metric) or np.nan for g in grid] for v in cpca_by_seed.values()])
            mean = np.nanmean(curves, axis=0)
            ax.plot(grid, mean, lw=1.2, color="grey", label="CPCA (mean of %d seeds)" % len(seeds))
            ax.fill_between(grid, np.nanmin(curves, axis=0), np.nanmax(curves, axis=0), color="grey", alpha=0.25)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("bits per vertex per frame (geometry)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle("%s: rate-distortion" % name)
    fig.tight_layout()
    os.makedirs(IMAGES, exist_ok=True)
    fig.savefig(os.path.join(IMAGES, "rd-%s.png" % name), dpi=90)
    plt.close(fig)

    report.append("### %s\n" % name)
    report.append("![%s](images/rd-%s.png)\n" % (name, name))
    report.append("Geometry bpvf needed for a KG error of:\n")
    report.append("| codec | KG 2 % | KG 0.5 % | KG 0.1 % |")
    report.append("|---|---|---|---|")
    needed = {}
    for codec in OURS + [c for c in UNPREDICTED if c in by_codec] + PEERS:
        if codec == "CPCA":
            values = [[rate_at(v, t) for t in TARGETS] for v in cpca_by_seed.values()]
            cells = []
            for k in range(len(TARGETS)):
                got = [abs(v[k]) for v in values if v[k] is not None]
                cells.append("%.3f (%.3f-%.3f, %d seeds)" % (np.mean(got), min(got), max(got), len(got)) if got else "-")
            report.append("| CPCA | " + " | ".join(cells) + " |")
            continue
        needed[codec] = [rate_at(by_codec.get(codec, []), t) for t in TARGETS]
        report.append("| %s | %s |" % (codec, " | ".join(fmt(v) for v in needed[codec])))
    for codec in ("float32+zstd", "float32+shuffle+zstd"):
        if codec in by_codec:
            report.append("| %s (lossless) | %s |" % (codec, " | ".join([fmt(by_codec[codec][0]["bpvf"])] * 3)))
    report.append("")
    ours = needed["S-CPCA non-uniform"]
    goal = TARGET_RATIO.get(name, 5.0)
    lines = []
    for k, t in enumerate(TARGETS):
        peers = [abs(needed[p][k]) for p in PEERS if needed[p][k] is not None]
        bounded = any(needed[p][k] is not None and needed[p][k] < 0 for p in PEERS)
        if ours[k] is None or not peers:
            lines.append("KG %g %%: not measured on both sides" % t)
            continue
        ratio = min(peers) / abs(ours[k])
        best = min((p for p in PEERS if needed[p][k] is not None), key=lambda p: abs(needed[p][k]))
        lines.append("KG %g %%: best peer (%s) / S-CPCA = %s%.1fx (%s)" % (
            t, best, "at most " if bounded else "", ratio, "met" if ratio >= goal else "NOT met"))
    report.append("Target *S-CPCA needs at least %gx fewer bits than the best peer*: " % goal + "; ".join(lines) + ".\n")
    # S-CPCA against PCA and CPCA at each S-CPCA front point.
    scpca = front(by_codec["S-CPCA non-uniform"])
    beats = {}
    for other in ("PCA", "S-CPCA uniform"):
        comparable = [(p, error_at(by_codec[other], p["bpvf"])) for p in scpca]
        comparable = [(p, e) for p, e in comparable if e is not None]
        beats[other] = (sum(1 for p, e in comparable if p["kg"] < e), len(comparable))
    cp = [(p, [error_at(v, p["bpvf"]) for v in cpca_by_seed.values()]) for p in scpca]
    cp = [(p, [e for e in es if e is not None]) for p, es in cp]
    cp = [(p, es) for p, es in cp if es]
    beats["CPCA (every seed)"] = (sum(1 for p, es in cp if all(p["kg"] < e for e in es)), len(cp))
    report.append("S-CPCA (non-uniform) has the lower KG at " + "; ".join(
        "%d of %d comparable rate points against %s" % (b[0], b[1], o) for o, b in beats.items()) + ".\n")
    at2 = error_at(by_codec["S-CPCA non-uniform"], 2.0)
    if name in THESIS:
        reach = "KG %s %%" % fmt(at2, 4) if at2 is not None else "beyond the measured points (its front ends lower)"
        report.append("At 2 bpvf (geometry) S-CPCA reaches %s. %s.\n" % (reach, THESIS[name]))
    vertex_frames = by_codec["PCA"][0]["geometry_bytes"] * 8.0 / by_codec["PCA"][0]["bpvf"]
    for k, v in extra.items():
        report.append("%s: %d bytes (%.3f bpvf spread over the sequence).\n" % (k, v, 8.0 * v / vertex_frames))
print("\n".join(report))
