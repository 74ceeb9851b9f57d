"""Memory of the .agc writer in ParaView: the peak resident size while it
writes a sequence, above what the process holds once the .pvd is open.

    build/bin/animgc-pvpython --no-mpi bench/run_writer_memory.py [dance ...] [--target-kg 0.5]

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

pvd, agc, method, target = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
source = simple.PVDReader(FileName=pvd)
source.UpdatePipeline(source.TimestepValues[0])
opened = status("VmRSS")
with open("/proc/self/clear_refs", "w") as clear:
    clear.write("5")
settings = dict(Method=method)
if target > 0:
    settings["TargetKGError"] = target
simple.CreateWriter(agc, source, **settings).UpdatePipeline()
print(json.dumps({"opened_mb": opened, "peak_mb": status("VmHWM"), "frames": len(source.TimestepValues)}))
"""

parser = argparse.ArgumentParser()
parser.add_argument("sequences", nargs="*", default=["cow", "chicken", "dance", "horse-gallop"])
parser.add_argument("--methods", default="PCA,S-CPCA")
parser.add_argument("--target-kg", type=float, default=0.0, help="TargetKGError of every run (0: none)")
parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
parser.add_argument("--launcher", default=os.path.join(HERE, "..", "build", "bin", "animgc-pvpython"))
args = parser.parse_args()

from animgc import scratch_directory  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader  # noqa: E402

work = scratch_directory("animgc-writer-memory-")
script = os.path.join(work, "one_run.py")
with open(script, "w") as f:
    f.write(ONE_RUN)
print("| sequence | method | raw float32 MiB | writer peak above the opened pipeline MiB | x raw |")
print("|---|---|---|---|---|")
for name in args.sequences:
    pvd = os.path.join(args.data, name, name + ".pvd")
    if not os.path.exists(pvd):
        print("skipping %s: %s not found" % (name, pvd), file=sys.stderr)
        continue
    for method in args.methods.split(","):
        out = subprocess.run([args.launcher, "--no-mpi", script, pvd, os.path.join(work, name + ".agc"), method,
                              str(args.target_kg)], check=True, capture_output=True, text=True).stdout
        run = json.loads(out.strip().splitlines()[-1])
        first = sorted(n for n in os.listdir(os.path.join(args.data, name)) if n.endswith(".vtp"))[0]
        reader = vtkXMLPolyDataReader()
        reader.SetFileName(os.path.join(args.data, name, first))
        reader.Update()
        raw = 12.0 * reader.GetOutput().GetNumberOfPoints() * run["frames"] / 2 ** 20
        above = run["peak_mb"] - run["opened_mb"]
        print("| %s | %s | %.1f | %.0f | %.1fx |" % (name, method, raw, above, above / raw))
