"""Rate-distortion benchmark: AnimGC's methods against SZ3, ZFP, Draco,
meshoptimizer, quantize + temporal delta + zstd and lossless zstd on the
reference sequences (SZ3 from the venv of bench/setup_peers.sh).

Run:  build/bin/animgc-pvpython bench/run_rd.py [--seeds 5] [sequence ...]
Writes bench/results/rd-<sequence>.jsonl (one line per rate point, from
bench/rd_bench), then run bench/report_rd.py for the plots and tables.
"""
import argparse
import json
import os
import subprocess
import sys

from animgc import scratch_directory
from animgc_tools import series
from paraview import simple

HERE = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser()
parser.add_argument("sequences", nargs="*", default=["cow", "chicken", "dance", "horse-gallop"])
parser.add_argument("--seeds", type=int, default=5, help="CPCA random seeds")
parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
parser.add_argument("--tool", default=os.path.join(HERE, "..", "build", "bin", "rd_bench"))
parser.add_argument("--codecs", default="all", help="pca, scpca, svd, cpca, peers, sz3 (comma-separated) or all; "
                    "lines of the codecs run replace theirs in an existing result file")
args = parser.parse_args()
wanted = set(args.codecs.split(","))
work = scratch_directory("animgc-rd-")
peers_python = None
if args.codecs == "all" or "sz3" in wanted:
    peers_python = subprocess.run(["bash", os.path.join(HERE, "setup_peers.sh")], check=True, capture_output=True,
                                  text=True).stdout.strip()
for name in args.sequences:
    pvd = os.path.join(args.data, name, name + ".pvd")
    source = simple.PVDReader(FileName=pvd)
    times = list(source.TimestepValues)
    raw, tri = os.path.join(work, name + ".f64"), os.path.join(work, name + ".i64")
    series.dump_trajectories(raw, series.trajectories(source, times))
    series.dump_triangles(tri, series.fetch(source, times[0]))
    result = os.path.join(HERE, "results", "rd-%s.jsonl" % name)
    fresh = subprocess.run([args.tool, raw, tri, str(args.seeds), args.codecs], check=True, capture_output=True,
                           text=True).stdout.splitlines()
    if peers_python:
        for line in subprocess.run([peers_python, os.path.join(HERE, "rd_peers.py"), raw], check=True,
                                   capture_output=True, text=True).stdout.splitlines():
            point = json.loads(line)
            fresh += subprocess.run([args.tool, raw, tri, "--decoded", point["decoded"], "SZ3," + point["setting"],
                                     str(point["bytes"])], check=True, capture_output=True,
                                    text=True).stdout.splitlines()
            os.remove(point["decoded"])
    kept = []
    if args.codecs != "all" and os.path.exists(result):
        replaced = {json.loads(line)["codec"] for line in fresh}
        kept = [line for line in open(result).read().splitlines() if json.loads(line)["codec"] not in replaced]
    with open(result, "w") as out:
        out.write("\n".join(kept + fresh) + "\n")
    print("wrote", result, file=sys.stderr)
