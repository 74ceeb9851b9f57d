"""The rate-distortion cost of windows (issue 32): each sequence written
at one KG target as one block and in windows of W frames (FramesPerWindow),
the file's size as a ratio to the one-block file's.

Run:  build/bin/animgc-pvpython --no-mpi bench/run_windows.py [--windows 25,50,100] [--target-kg 0.5]
Prints a Markdown table for docs/BENCHMARKS.md. The sheet is
bench/make_sheet_pvd.py's (--sheet-points x --sheet-frames).
"""
import argparse
import os
import subprocess

import animgc
from animgc import scratch_directory

HERE = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser()
parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
parser.add_argument("--sequences", default="cow,chicken,dance,horse-gallop")
parser.add_argument("--methods", default="PCA,S-CPCA")
parser.add_argument("--windows", default="25,50,100")
parser.add_argument("--target-kg", type=float, default=0.5)
parser.add_argument("--sheet-points", type=int, default=10000)
parser.add_argument("--sheet-frames", type=int, default=400)
parser.add_argument("--launcher", default=os.path.join(HERE, "..", "build", "bin", "animgc-pvpython"))
args = parser.parse_args()
work = scratch_directory("animgc-windows-")

inputs = [(name, os.path.join(args.data, name, name + ".pvd")) for name in args.sequences.split(",")]
sheet = os.path.join(work, "sheet")
subprocess.run([args.launcher, "--no-mpi", os.path.join(HERE, "make_sheet_pvd.py"), str(args.sheet_points),
                str(args.sheet_frames), sheet], check=True, capture_output=True)
inputs.append(("sheet %d x %d" % (args.sheet_points, args.sheet_frames), os.path.join(sheet, "sheet.pvd")))
windows = [int(w) for w in args.windows.split(",")]

print("KG target %g %%; each cell: the file's bytes as a ratio to one block's (its KG error)\n" % args.target_kg)
print("| sequence | method | one block (B, KG %%) | %s |" % " | ".join("W = %d" % w for w in windows))
print("|---|---|---|" + "---|" * len(windows))
for name, pvd in inputs:
    for method in args.methods.split(","):
        agc = os.path.join(work, "out.agc")
        one = animgc.compress(pvd, agc, method=method, target_kg=args.target_kg)
        cells = []
        for w in windows:
            f = animgc.compress(pvd, agc, method=method, target_kg=args.target_kg, FramesPerWindow=w)
            cells.append("%.2fx (%.3f)" % (f["CompressedBytes"] / one["CompressedBytes"], f["KGError"]))
        print("| %s | %s | %d, %.3f | %s |" % (name, method, one["CompressedBytes"], one["KGError"], " | ".join(cells)),
              flush=True)
