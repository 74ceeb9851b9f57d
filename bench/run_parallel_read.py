"""Parallel playback (issue 9, reader side): every frame of a .agc file read
by 1 and by 2 pvbatch processes, each decoding only its piece.

Run:  build/bin/animgc-pvpython bench/run_parallel_read.py [--sequence dance]
      build/bin/animgc-pvpython bench/run_parallel_read.py --sheet 700   (a generated
      700 x 700 sheet over 30 frames, compressed with PCA; about 2 minutes)
Prints a Markdown table: the reader's own time for all frames (the slowest
process's; ParaView's per-update collectives left out), per-frame time, and
the peak resident memory of the busiest process.
"""
import argparse
import os

import parallel_runs

from animgc import scratch_directory
from animgc_tools import collection
from paraview import simple

HERE = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser()
parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
parser.add_argument("--sequence", default="dance")
parser.add_argument("--launcher", default=os.path.join(HERE, "..", "build", "bin", "animgc-pvbatch"))
parser.add_argument("--agc", help="an existing .agc file instead of compressing the sequence (defaults)")
parser.add_argument("--sheet", type=int, help="instead, a generated waving sheet of SHEET x SHEET points")
args = parser.parse_args()

PLAY = r'''
import json, resource, sys, time
from paraview import simple
from paraview.modules.vtkRemotingCore import vtkProcessModule
rank = vtkProcessModule.GetProcessModule().GetPartitionId()
size = vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
reader = simple.AnimGCReader(FileName=sys.argv[1])
reader.UpdatePipelineInformation()
algorithm = reader.GetClientSideObject()
# The reader itself, each process asking for its piece: no ParaView
# collective (data information) in the timing. The file is parsed first.
algorithm.UpdateTimeStep(reader.TimestepValues[0], rank, size, 0)
start = time.perf_counter()
for t in reader.TimestepValues:
    algorithm.UpdateTimeStep(t, rank, size, 0)
seconds = time.perf_counter() - start
points = algorithm.GetOutputDataObject(0).GetNumberOfPoints()
print("RESULT " + json.dumps({"rank": rank, "seconds": seconds, "frames": len(reader.TimestepValues),
      "points": points, "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0}), flush=True)
'''



work = scratch_directory("animgc-parallel-")
agc = args.agc or os.path.join(work, args.sequence + ".agc")
if args.sheet:
    agc = os.path.join(work, "sheet.agc")
    simple.SaveData(agc, proxy=simple.OpenDataFile(
        collection.write_series(os.path.join(work, "sheet"), "sheet", collection.waving_sheet(args.sheet))), Method="PCA")
elif not args.agc:
    simple.SaveData(agc, proxy=simple.OpenDataFile(os.path.join(args.data, args.sequence, args.sequence + ".pvd")))
script = os.path.join(work, "play.py")
with open(script, "w") as out:
    out.write(PLAY)
print("| processes | points per process | all frames of %s (s) | per frame (ms) | peak memory per process (MB) |" %
      os.path.basename(agc))
print("|---|---|---|---|---|")
for processes in (1, 2):
    results = parallel_runs.run(args.launcher, processes, script, agc)
    slowest = max(r["seconds"] for r in results)
    print("| %d | %s | %.3f | %.2f | %.0f |" % (processes, ", ".join(str(r["points"]) for r in results), slowest, 1000 * slowest / results[0]["frames"],
        max(r["peak_mb"] for r in results)))
