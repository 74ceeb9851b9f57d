"""The waving sheet of `animgc_bench large` written by the AnimGC writer in
a pvbatch run of several processes (issue 32, item 4): each process makes
its band of the sheet for each time step (a ProgrammableSource answering
piece requests, with global point ids) and holds only a window of it
(FramesPerWindow); S-CPCA at 99.99 % energy, as the serial bench. Prints
each process's write time and peak resident memory, and the file.

    python3 bench/run_parallel_sheet.py POINTS FRAMES FRAMES_PER_WINDOW OUT.agc [--processes 2] [--threads 1]

Run from the repository with build/ built and mpirun on the PATH.
"""
import argparse
import json
import os

import parallel_runs

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# The sheet is bench/make_sheet_pvd.py's (animgc_bench's Large).
SHEET = r'''
import sys
import numpy as np
sys.path.insert(0, BENCH)
from make_sheet_pvd import sheet_points, sheet_triangles
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp
info = self.GetOutputInformation(0)
piece, pieces = info.Get(sddp.UPDATE_PIECE_NUMBER()), info.Get(sddp.UPDATE_NUMBER_OF_PIECES())
t = 0.05 * (info.Get(sddp.UPDATE_TIME_STEP()) if info.Has(sddp.UPDATE_TIME_STEP()) else 0.0)
side = SIDE
first, last = piece * (side - 1) // pieces, (piece + 1) * (side - 1) // pieces  # rows of squares
v = np.arange(first * side, (last + 1) * side)
points = sheet_points(v, side, t)
triangles = sheet_triangles(side, last - first)
polys = vtkCellArray()
polys.SetData(numpy_to_vtkIdTypeArray(np.arange(0, 3 * len(triangles) + 1, 3, dtype=np.int64), deep=1),
              numpy_to_vtkIdTypeArray(triangles.ravel().astype(np.int64), deep=1))
out = self.GetOutput()
p = vtkPoints()
p.SetData(numpy_to_vtk(points, deep=1))
out.SetPoints(p)
out.SetPolys(polys)
ids = numpy_to_vtkIdTypeArray(v.astype(np.int64), deep=1)
ids.SetName("GlobalIds")
out.GetPointData().SetGlobalIds(ids)
'''

INFORMATION = r'''
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp, vtkAlgorithm
info = self.GetOutputInformation(0)
info.Set(sddp.TIME_STEPS(), [float(f) for f in range(FRAMES)], FRAMES)
info.Set(sddp.TIME_RANGE(), [0.0, float(FRAMES - 1)], 2)
info.Set(vtkAlgorithm.CAN_HANDLE_PIECE_REQUEST(), 1)
'''


def worker(points, frames, window, out, threads):
    import resource
    import time

    from paraview import simple
    from paraview.modules.vtkRemotingCore import vtkProcessModule

    rank = vtkProcessModule.GetProcessModule().GetPartitionId()
    side = int(points ** 0.5)
    source = simple.ProgrammableSource(OutputDataSetType="vtkPolyData")
    source.Script = SHEET.replace("SIDE", str(side)).replace("BENCH", repr(os.path.join(ROOT, "bench")))
    source.ScriptRequestInformation = INFORMATION.replace("FRAMES", str(frames))
    writer = simple.CreateWriter(out, source)
    writer.Method = "S-CPCA"
    writer.EnergyThreshold = 99.99
    writer.FramesPerWindow = window
    writer.Threads = threads
    start = time.monotonic()
    writer.UpdatePipeline()
    seconds = time.monotonic() - start
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print("RESULT " + json.dumps({"rank": rank, "points": side * side, "write_seconds": round(seconds, 2),
                                  "peak_mb": round(peak, 1)}), flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("points", type=int)
    parser.add_argument("frames", type=int)
    parser.add_argument("frames_per_window", type=int)
    parser.add_argument("out")
    parser.add_argument("--processes", type=int, default=2)
    parser.add_argument("--threads", type=int, default=1, help="encoder threads per process")
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        worker(args.points, args.frames, args.frames_per_window, args.out, args.threads)
        return
    results = parallel_runs.run(os.path.join(ROOT, "build", "bin", "animgc-pvbatch"), args.processes,
                                os.path.abspath(__file__), args.points, args.frames, args.frames_per_window,
                                os.path.abspath(args.out), "--threads", args.threads, "--worker")
    if not os.path.exists(args.out):
        raise SystemExit("the run wrote no " + args.out)
    raw = 12.0 * results[0]["points"] * args.frames / 2 ** 20
    window_raw = raw * args.frames_per_window / args.frames
    print(json.dumps({"processes": args.processes, "points": results[0]["points"], "frames": args.frames,
                      "frames_per_window": args.frames_per_window, "raw_float32_mb": round(raw, 1),
                      "window_raw_mb": round(window_raw, 1), "file_bytes": os.path.getsize(args.out),
                      "ranks": sorted(results, key=lambda r: r["rank"])}))


if __name__ == "__main__":
    main()
