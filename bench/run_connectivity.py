"""Connectivity bytes of each reference sequence under each coder, as a
Markdown table for docs/BENCHMARKS.md.

Run:  build/bin/animgc-pvpython bench/run_connectivity.py [sequence ...]
"""
import argparse
import json
import os
import subprocess

from animgc import scratch_directory
from animgc_tools import series
from paraview import simple

HERE = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser()
parser.add_argument("sequences", nargs="*", default=["cow", "chicken", "dance", "horse-gallop"])
parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
parser.add_argument("--tool", default=os.path.join(HERE, "..", "build", "bin", "animgc_bench"))
args = parser.parse_args()
work = scratch_directory("animgc-connectivity-")
columns = [("uint32_zstd_bytes", "uint32 + zstd"), ("general_bytes", "general delta coder"),
           ("edgebreaker_order_kept_bytes", "Edgebreaker, orders kept (default)"),
           ("edgebreaker_coder_order_bytes", "Edgebreaker, coder's order")]
print("| sequence | N_v | N_f | triangles | " + " | ".join(name + " B (bpvf)" for _, name in columns) +
      " | encode s (kept / coder) |")
print("|---" * (5 + len(columns)) + "|")
for name in args.sequences:
    source = simple.PVDReader(FileName=os.path.join(args.data, name, name + ".pvd"))
    times = list(source.TimestepValues)
    first = series.fetch(source, times[0])
    triangles = os.path.join(work, name + ".i64")
    series.dump_triangles(triangles, first)
    points = first.GetNumberOfPoints()
    row = json.loads(subprocess.run([args.tool, "connectivity", triangles, str(points)], check=True,
                                    capture_output=True, text=True).stdout)
    cells = ["%d (%.3f)" % (row[key], 8.0 * row[key] / (points * len(times))) for key, _ in columns]
    print("| %s | %d | %d | %d | %s | %.3f / %.3f |" % (name, points, len(times), row["triangles"], " | ".join(cells),
                                                       row["order_kept_seconds"], row["coder_order_seconds"]))
