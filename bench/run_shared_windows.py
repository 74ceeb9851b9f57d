"""Windows sharing the first window's coefficients (two passes) against
independent windows and one block, PCA at a KG target, on the reference
animations: the bytes of each file over one block's, with its KG error.

Run:  build/bin/animgc-pvpython --no-mpi bench/run_shared_windows.py [--kg 0.5] [--windows 25,50,100]
Prints a Markdown table (docs/BENCHMARKS.md, "Windows sharing the first
window's coefficients"); each cell comes from bench/animgc_bench shared-windows.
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
parser.add_argument("sequences", nargs="*", default=["cow", "chicken", "dance", "horse-gallop", "sheet"],
                    help="animations of --data, or sheet (bench/make_sheet_pvd.py's)")
parser.add_argument("--sheet-points", type=int, default=10000)
parser.add_argument("--sheet-frames", type=int, default=400)
parser.add_argument("--launcher", default=os.path.join(HERE, "..", "build", "bin", "animgc-pvpython"))
parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
parser.add_argument("--tool", default=os.path.join(HERE, "..", "build", "bin", "animgc_bench"))
parser.add_argument("--kg", type=float, default=0.5)
parser.add_argument("--windows", default="25,50,100")
parser.add_argument("--directions", type=int, default=0, help="the sketch's L (0: the encoder's default)")
args = parser.parse_args()
work = scratch_directory("animgc-shared-windows-")
print("| sequence (frames) | W | one block: bytes, KG %, components, bits | independent windows | two passes: bytes x one "
      "block, KG %, windows sharing, key components, key bits (coefficients') |")
print("|---|---|---|---|---|")
for name in args.sequences:
    pvd = os.path.join(args.data, name, name + ".pvd")
    if name == "sheet":
        pvd = os.path.join(work, "sheet", "sheet.pvd")
        subprocess.run([args.launcher, "--no-mpi", os.path.join(HERE, "make_sheet_pvd.py"), str(args.sheet_points),
                        str(args.sheet_frames), os.path.dirname(pvd)], check=True, capture_output=True)
        name = "sheet of %d points" % args.sheet_points
    source = simple.PVDReader(FileName=pvd)
    times = list(source.TimestepValues)
    raw, tri = os.path.join(work, "trajectories.f64"), os.path.join(work, "triangles.i64")
    series.dump_trajectories(raw, series.trajectories(source, times))
    series.dump_triangles(tri, series.fetch(source, times[0]))
    for w in (int(x) for x in args.windows.split(",")):
        command = [args.tool, "shared-windows", raw, tri, str(w), str(args.kg), "1"]
        if args.directions:
            command.append(str(args.directions))
        d = json.loads(subprocess.run(command, check=True, capture_output=True, text=True).stdout)
        one, two = d["one_block_bytes"], d["two_passes"]
        print("| %s (%d) | %d | %d, %.3f, %d, %d | %.2fx (%.3f) | %.3fx, %.3f, %d of %d, %d, %d (%d) |" % (
            name, len(times), w, one, d["one_block_kg"], d["one_block_components"], d["one_block_bits"],
            d["independent_bytes"] / one, d["independent_kg"], two["bytes"] / one, two["kg"], two["sharing_windows"],
            d["windows"] - 1, two["key_components"], d["key_bits"], d["key_coefficient_bits"]), flush=True)
