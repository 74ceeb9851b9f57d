"""AnimGC benchmark on the reference sequences of ../shared/data.

Run: build/bin/animgc-pvpython bench/run_benchmarks.py [--method PCA] [--energy 99.9] [--bits 12]
Prints a Markdown table (the one in docs/BENCHMARKS.md). For each sequence:
the end-to-end save through ParaView (SaveData to .agc, including reading the
.pvd frames), the file size and errors measured on what the reader plays
back, and the codec alone (bench/animgc_bench: encode, decode of all frames,
peak resident memory of that process).
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import time

import numpy as np
from animgc import scratch_directory
from animgc_tools import series
from paraview import simple

HERE = os.path.dirname(os.path.abspath(__file__))
SEQUENCES = ["cow", "chicken", "dance", "horse-gallop"]

parser = argparse.ArgumentParser()
parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
parser.add_argument("--build", default=os.path.join(HERE, "..", "build"))
parser.add_argument("--energy", type=float, default=99.9)
parser.add_argument("--bits", type=int, default=12)
parser.add_argument("--method", default="PCA", choices=["PCA", "CPCA", "S-CPCA"])
args = parser.parse_args()
bench_tool = os.path.join(args.build, "bin", "animgc_bench")

rows = []
work = scratch_directory("animgc-bench-")
for name in SEQUENCES:
    pvd = os.path.join(args.data, name, name + ".pvd")
    if not os.path.exists(pvd):
        print("skipping %s: %s not found" % (name, pvd), file=sys.stderr)
        continue
    source = simple.PVDReader(FileName=pvd)
    times = list(source.TimestepValues)
    original = series.trajectories(source, times)
    nv, nf = original.shape[0], len(times)

    agc = os.path.join(work, name + ".agc")
    start = time.perf_counter()
    simple.SaveData(agc, proxy=source, Method=args.method, EnergyThreshold=args.energy, QuantizationBits=args.bits)
    save_seconds = time.perf_counter() - start
    decoded = simple.OpenDataFile(agc)
    start = time.perf_counter()
    reconstructed = series.trajectories(decoded, times)
    playback_seconds = time.perf_counter() - start
    distances = np.linalg.norm((original - reconstructed).reshape(nv, nf, 3), axis=2)

    raw = os.path.join(work, name + ".f64")
    series.dump_trajectories(raw, original)
    method_number = {"PCA": 1, "CPCA": 2, "S-CPCA": 3}[args.method]
    codec = json.loads(subprocess.run([bench_tool, "codec", raw, str(args.energy), str(args.bits), str(method_number)],
                                      check=True,
                                      capture_output=True, text=True).stdout)
    os.remove(raw)
    size = os.path.getsize(agc)
    series_size = sum(os.path.getsize(p) for p in glob.glob(os.path.join(args.data, name, "*.vtp")))
    rows.append([name, nv, nf, 12 * nv * nf, series_size, size, "%.3f" % (8.0 * size / (nv * nf)),
                 "%.3f" % (8.0 * codec["geometry_bytes"] / (nv * nf)), codec["components"],
                 "%.4f" % series.kg_error(original, reconstructed), "%.4g" % distances.max(),
                 "%.2f" % codec["encode_seconds"], "%.3f" % codec["decode_seconds"],
                 "%.0f (%.1fx)" % (codec["encode_peak_mb"], codec["encode_peak_mb"] * 2 ** 20 / (12 * nv * nf)),
                 "%.0f" % codec["decode_peak_mb"],
                 "%.1f" % save_seconds, "%.1f" % playback_seconds])
    print("done", name, file=sys.stderr)

header = ["sequence", "N_v", "N_f", "raw float32 B", ".vtp series B", ".agc B", "bpvf", "geometry bpvf",
          "components", "KG %", "max vertex error", "encode s", "decode all frames s", "encode peak MiB (x raw)",
          "decode peak MiB",
          "ParaView save s", "ParaView playback s"]
print("%s, EnergyThreshold %g %%, QuantizationBits %d\n" % (args.method, args.energy, args.bits))
print("| " + " | ".join(header) + " |")
print("|" + "---|" * len(header))
for row in rows:
    print("| " + " | ".join(str(v) for v in row) + " |")
