"""The scalable SVD codec (issue 6) on cow, chicken and dance: the layer
tables of thesis Tables 3.2-3.4 at the thesis's full-layer rate, Table 3.1
(SVD of B against A), and the time the reader takes to switch layers.

Run:  build/bin/animgc-pvpython bench/run_svd.py > /tmp/svd.md
Prints the Markdown of the SVD section of docs/BENCHMARKS.md.
"""
import argparse
import json
import os
import subprocess
import time

from animgc import scratch_directory
from animgc_tools import series
from paraview import simple

HERE = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser()
parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
parser.add_argument("--tool", default=os.path.join(HERE, "..", "build", "bin", "svd_bench"))
args = parser.parse_args()

# The thesis's corners of Tables 3.2-3.4: (SL, TL) -> (bpvf, KG, STED); its
# full-layer rate is the target our files are encoded to.
THESIS_LAYERS = {
    "cow": {(1, 1): (0.2043, 0.7385, 0.0255), (1, 4): (0.4219, 0.7749, 0.0263),
            (8, 1): (1.0930, 0.7407, 0.0320), (8, 4): (1.3106, 0.7730, 0.0327)},
    "chicken": {(1, 1): (0.2969, 0.0509, 0.0172), (1, 4): (0.5324, 0.0553, 0.0176),
                (8, 1): (1.0242, 0.0532, 0.0114), (8, 4): (1.2597, 0.0572, 0.0120)},
    "dance": {(1, 1): (0.3024, 0.0129, 0.0004), (1, 4): (0.5093, 0.0130, 0.0004),
              (8, 1): (2.2828, 0.0112, 0.0005), (8, 4): (2.4897, 0.0112, 0.0005)},
}
# Table 3.1 (99.99 %, 12 bits): matrix -> (SVD s, CR, components, bpvf, KG).
THESIS_MATRICES = {
    "cow": {"B": (0.355, 25.267, 20, 0.093, 1.320), "A": (0.975, 5.695, 35, 0.203, 1.329)},
    "chicken": {"B": (1.295, 95.486, 9, 0.057, 1.590), "A": (3.332, 34.827, 11, 0.109, 1.586)},
}


def run(*command):
    out = subprocess.run([args.tool, *command], check=True, capture_output=True, text=True).stdout
    return [json.loads(line) for line in out.splitlines()]


work = scratch_directory("animgc-svd-")
dumps = {}
for name in THESIS_LAYERS:
    source = simple.PVDReader(FileName=os.path.join(args.data, name, name + ".pvd"))
    times = list(source.TimestepValues)
    raw, tri = os.path.join(work, name + ".f64"), os.path.join(work, name + ".i64")
    series.dump_trajectories(raw, series.trajectories(source, times))
    series.dump_triangles(tri, series.fetch(source, times[0]))
    dumps[name] = (source, times, raw, tri)

print("### Layers (Tables 3.2-3.4)\n")
print("Each file is encoded by the rate control to at most the thesis's full-layer rate "
      "(`svd_bench layers ... bpvf=R 12 8 4`); bpvf counts the file up to the layers "
      "(connectivity, side data, base, and the enhancement layers held) per vertex and "
      "frame of the full sequence, as the thesis does; KG and STED compare a layer's points "
      "and frames with the same points and frames of the original, STED on the layer's own "
      "triangles.\n")
for name, corners in THESIS_LAYERS.items():
    _, _, raw, tri = dumps[name]
    lines = run("layers", raw, tri, "bpvf=%g" % corners[(8, 4)][0], "12", "8", "4")
    setting, rows, summary = lines[0], lines[1:-1], lines[-1]
    print("**%s**: %d components, energy %.6g %%, %d bits; encode %.1f s, decode %.3f s, "
          "slowest reconstruction of a layer's frames %.3f s.\n" % (
              name, summary["components"], setting["energy"], setting["bits"], summary["encode_seconds"],
              summary["decode_seconds"], summary["slowest_layer_reconstruction_seconds"]))
    print("| layers | points | " + " | ".join("TL=%d bpvf / KG / STED" % t for t in range(1, 5)) + " |")
    print("|---|---|" + "---|" * 4)
    by = {(r["sl"], r["tl"]): r for r in rows}
    for sl in range(1, 9):
        cells = ["%.4f / %.4f / %.4f" % (by[sl, tl]["bpvf"], by[sl, tl]["kg"], by[sl, tl]["sted"]) for tl in range(1, 5)]
        print("| SL=%d | %d | %s |" % (sl, by[sl, 1]["points"], " | ".join(cells)))
    print("\n| corner | ours bpvf | thesis bpvf | ours KG | thesis KG | ours STED | thesis STED |")
    print("|---|---|---|---|---|---|---|")
    for (sl, tl), (bpvf, kg, sted) in corners.items():
        r = by[sl, tl]
        print("| SL=%d TL=%d | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f |" % (sl, tl, r["bpvf"], bpvf, r["kg"], kg, r["sted"], sted))
    print()

print("### SVD of B against A (Table 3.1: 99.99 %, 12 bits uniform)\n")
print("`svd_bench matrices ... 99.99 12`: both factors quantized uniformly with 12 bits over "
      "each column's range and range coded; CR against 12 bits per coordinate as in the thesis.\n")
print("| sequence | matrix | SVD s (thesis) | CR (thesis) | components (thesis) | bpvf (thesis) | KG (thesis) |")
print("|---|---|---|---|---|---|---|")
for name, thesis in THESIS_MATRICES.items():
    for r in run("matrices", dumps[name][2], "99.99", "12"):
        t = thesis[r["matrix"]]
        print("| %s | %s (%d x %d) | %.3f (%.3f) | %.2f (%.2f) | %d (%d) | %.3f (%.3f) | %.3f (%.3f) |" % (
            name, r["matrix"], r["rows"], r["cols"], r["svd_seconds"], t[0], r["cr"], t[1], r["components"], t[2],
            r["bpvf"], t[3], r["kg"], t[4]))

print("\n### Quality scalability (refinement planes, cow)\n")
print("`svd_bench quality ... 100 10 4`: the file through its last temporal layer, then through each plane; "
      "for comparison, files without planes at more bits.\n")
print("| file | bpvf | KG |")
print("|---|---|---|")
_, _, raw, tri = dumps["cow"]
for r in run("quality", raw, tri, "100", "10", "4"):
    print("| 10 bits + %d planes | %.4f | %.4f |" % (r["planes"], r["bpvf"], r["kg"]))
for bits in (11, 12, 13, 14):
    r = run("quality", raw, tri, "100", str(bits), "0")[-1]
    print("| %d bits, no planes | %.4f | %.4f |" % (bits, r["bpvf"], r["kg"]))

print("\n### Switching layers in the reader (dance)\n")
source, times, _, _ = dumps["dance"]
agc = os.path.join(work, "dance.agc")
simple.SaveData(agc, proxy=source, Method="SVD", EnergyThreshold=100, QuantizationBits=14)
start = time.perf_counter()
reader = simple.OpenDataFile(agc)
reader.UpdatePipeline(times[100])
first = time.perf_counter() - start
switches = []
for sl in [1, 2, 3, 4, 5, 6, 7, 8, 0]:
    reader.SpatialLayer = sl
    start = time.perf_counter()
    reader.UpdatePipeline(times[100])
    switches.append(time.perf_counter() - start)
temporal = []
for tl in [1, 2, 3, 4, 0]:
    reader.TemporalLayer = tl
    start = time.perf_counter()
    reader.UpdatePipelineInformation()
    reader.UpdatePipeline(times[96])
    temporal.append(time.perf_counter() - start)
print("Open and first frame (decode once): %.3f s; switching the spatial layer and updating one frame: "
      "%.4f s on average, %.4f s at most; switching the temporal layer: %.4f s at most." % (
          first, sum(switches) / len(switches), max(switches), max(temporal)))
