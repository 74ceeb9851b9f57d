"""Parallel compression (issue 9, writer side): a sequence written to .agc
(PCA by default, --method CPCA, S-CPCA, OPCA or SVD) by 1 pvbatch process
from the whole series, and by 2 processes from the series split into two
pieces per step (each process reads and keeps only its piece; the sums are
reduced, process 0 writes the file).

Run:  build/bin/animgc-pvpython bench/run_parallel_write.py [--sequence dance]
      build/bin/animgc-pvpython bench/run_parallel_write.py --sheet 1415 [--frames 20]
          (a generated 1415 x 1415 = 2,002,225-point sheet; several minutes)
Prints a Markdown table: wall time of the writer's whole update (reading
the steps included) on the slowest process, peak resident memory of each
process, the file size and the rate (--target-kg: the one the search chose).
"""
import argparse
import os
import tempfile

import parallel_runs

from animgc import scratch_directory
from animgc_tools import collection, series
from paraview import simple

HERE = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser()
parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
parser.add_argument("--sequence", default="dance")
parser.add_argument("--launcher", default=os.path.join(HERE, "..", "build", "bin", "animgc-pvbatch"))
parser.add_argument("--sheet", type=int, help="instead, a generated waving sheet of SHEET x SHEET points")
parser.add_argument("--frames", type=int, default=20, help="frames of the generated sheet")
parser.add_argument("--method", default="PCA", choices=["PCA", "CPCA", "S-CPCA", "OPCA", "SVD"])
parser.add_argument("--target-kg", type=float, default=0.0,
                    help="a TargetKGError (percent) for the writer's rate search, instead of the fixed rate")
parser.add_argument("--keep", action="store_true", help="keep the temporary directory")
args = parser.parse_args()

WRITE = r'''
import json, resource, sys, time
from paraview import simple
from paraview.modules.vtkRemotingCore import vtkProcessModule
rank = vtkProcessModule.GetProcessModule().GetPartitionId()
reader = simple.OpenDataFile(sys.argv[1])
writer = simple.CreateWriter(sys.argv[2], reader)
writer.Method = sys.argv[3]
writer.TargetKGError = float(sys.argv[4])
start = time.perf_counter()
writer.UpdatePipeline()
seconds = time.perf_counter() - start
writer.UpdatePropertyInformation()
print("RESULT " + json.dumps({"rank": rank, "seconds": seconds,
      "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
      "energy": writer.GetProperty("SelectedEnergyThreshold").GetElement(0),
      "bits": writer.GetProperty("SelectedQuantizationBits").GetElement(0)}), flush=True)
'''

work = (tempfile.mkdtemp if args.keep else scratch_directory)(prefix="animgc-parallel-write-")
if args.sheet:
    label = "sheet %d x %d, %d frames" % (args.sheet, args.sheet, args.frames)
    whole = collection.write_series(os.path.join(work, "whole"), "sheet", collection.waving_sheet(args.sheet, args.frames))
    pieces = collection.write_pieces(os.path.join(work, "pieces"), "sheet",
                                     collection.waving_sheet(args.sheet, args.frames))
else:
    label = args.sequence
    source = simple.OpenDataFile(os.path.join(args.data, args.sequence, args.sequence + ".pvd"))
    # Both inputs rewritten alike (zlib-compressed binary .vtp, geometry
    # only), so that neither run pays for another file format or more arrays.
    def bare(t):
        frame = series.fetch(source, t)
        for attributes in (frame.GetPointData(), frame.GetCellData(), frame.GetFieldData()):
            attributes.Initialize()
        return frame

    whole = collection.write_series(os.path.join(work, "whole"), args.sequence,
                                    ((t, bare(t)) for t in source.TimestepValues))
    pieces = collection.write_pieces(os.path.join(work, "pieces"), args.sequence,
                                     ((t, series.fetch(source, t)) for t in source.TimestepValues))
script = os.path.join(work, "write.py")
with open(script, "w") as out:
    out.write(WRITE)
if args.target_kg > 0:
    label += ", TargetKGError %g" % args.target_kg
print("| %s, %s | input | write (s) | peak memory per process (MB) | file (bytes) | energy, bits |" % (
    label, args.method))
print("|---|---|---|---|---|---|")
for processes, source in ((1, whole), (2, pieces)):
    agc = os.path.join(work, "out-%d.agc" % processes)
    results = parallel_runs.run(args.launcher, processes, script, source, agc, args.method, args.target_kg)
    print("| %d process%s | %s | %.1f | %s | %d | %.6g, %d |" % (
        processes, "" if processes == 1 else "es", "whole steps" if processes == 1 else "2 pieces per step",
        max(r["seconds"] for r in results),
        ", ".join("%.0f" % r["peak_mb"] for r in results), os.path.getsize(agc),
        results[0]["energy"], results[0]["bits"]))
