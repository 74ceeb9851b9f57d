"""Memory of the .agc writer in ParaView: the peak resident size while it
writes a sequence, above what the process holds once the .pvd is open.

    build/bin/animgc-pvpython --no-mpi bench/run_writer_memory.py [dance ...] [--target-kg 0.5]
    build/bin/animgc-pvpython --no-mpi bench/run_writer_memory.py --sheet-frames 100,400,1600 \
        --sheet-points 10000 --methods S-CPCA --frames-per-window 0,100

--sheet-frames writes the waving sheet of bench/make_sheet_pvd.py at each
length instead of reading ../shared/data; --frames-per-window runs each
input at each FramesPerWindow (0: the default, one block when it fits).

Each sequence and method runs in a process of its own (VmHWM is reset after
the reader's first frame through /proc/self/clear_refs). Prints a markdown
table: the raw float32 size of the sequence's points and the writer's peak
above the opened pipeline.
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ONE_RUN = r"""
import json, sys
from paraview import simple

def status(key):
    for line in open("/proc/self/status"):
        if line.startswith(key):
            return int(line.split()[1]) / 1024.0

pvd, agc, method, target, window = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]), int(sys.argv[5])
source = simple.PVDReader(FileName=pvd)
source.UpdatePipeline(source.TimestepValues[0])
opened = status("VmRSS")
with open("/proc/self/clear_refs", "w") as clear:
    clear.write("5")
settings = dict(Method=method, FramesPerWindow=window)
if target > 0:
    settings["TargetKGError"] = target
simple.CreateWriter(agc, source, **settings).UpdatePipeline()
print(json.dumps({"opened_mb": opened, "peak_mb": status("VmHWM"), "frames": len(source.TimestepValues)}))
"""

parser = argparse.ArgumentParser()
parser.add_argument("sequences", nargs="*", default=["cow", "chicken", "dance", "horse-gallop"])
parser.add_argument("--methods", default="PCA,S-CPCA")
parser.add_argument("--target-kg", type=float, default=0.0, help="TargetKGError of every run (0: none)")
parser.add_argument("--frames-per-window", default="0", help="FramesPerWindow of the runs, comma-separated")
parser.add_argument("--sheet-frames", help="generated sheets of these lengths, comma-separated, as the inputs")
parser.add_argument("--sheet-points", type=int, default=10000, help="points of the generated sheets")
parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
parser.add_argument("--launcher", default=os.path.join(HERE, "..", "build", "bin", "animgc-pvpython"))
args = parser.parse_args()

from animgc import scratch_directory  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader  # noqa: E402

work = scratch_directory("animgc-writer-memory-")
script = os.path.join(work, "one_run.py")
with open(script, "w") as f:
    f.write(ONE_RUN)
inputs = []  # (label, .pvd)
if args.sheet_frames:
    for frames in args.sheet_frames.split(","):
        out = os.path.join(work, "sheet-%s" % frames)
        subprocess.run([args.launcher, "--no-mpi", os.path.join(HERE, "make_sheet_pvd.py"), str(args.sheet_points),
                        frames, out], check=True, capture_output=True)
        inputs.append(("sheet %d x %s" % (args.sheet_points, frames), os.path.join(out, "sheet.pvd")))
else:
    for name in args.sequences:
        pvd = os.path.join(args.data, name, name + ".pvd")
        if not os.path.exists(pvd):
            print("skipping %s: %s not found" % (name, pvd), file=sys.stderr)
            continue
        inputs.append((name, pvd))
print("| sequence | method | FramesPerWindow | raw float32 MiB | writer peak above the opened pipeline MiB | x raw | file bytes |")
print("|---|---|---|---|---|---|---|")
for label, pvd in inputs:
    folder = os.path.dirname(pvd)
    first = sorted(n for n in os.listdir(folder) if n.endswith(".vtp"))[0]
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(os.path.join(folder, first))
    reader.Update()
    for method in args.methods.split(","):
        for window in args.frames_per_window.split(","):
            agc = os.path.join(work, "out.agc")
            out = subprocess.run([args.launcher, "--no-mpi", script, pvd, agc, method, str(args.target_kg), window],
                                 check=True, capture_output=True, text=True).stdout
            run = json.loads(out.strip().splitlines()[-1])
            raw = 12.0 * reader.GetOutput().GetNumberOfPoints() * run["frames"] / 2 ** 20
            above = run["peak_mb"] - run["opened_mb"]
            print("| %s | %s | %s | %.1f | %.0f | %.1fx | %d |" % (label, method, window, raw, above, above / raw,
                                                                  os.path.getsize(agc)), flush=True)
