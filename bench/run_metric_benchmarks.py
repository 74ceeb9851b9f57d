"""Time and memory of the full distortion-metric set (docs/BENCHMARKS.md).

Run: build/bin/animgc-pvpython bench/run_metric_benchmarks.py
For dance and chicken (and the other reference sequences when present):
the Core alone (bench/animgc_bench metrics, one process, one core: STED +
AISTED, DMPD, everything) against the sequence's PCA reconstruction, and the
Animation Distortion filter end to end in ParaView (original .pvd against its
.agc, including reading every frame of both).
"""
import json
import os
import subprocess
import sys
import time

from animgc import scratch_directory
from animgc_tools import series
from paraview import simple

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "..", "shared", "data")
TOOL = os.path.join(HERE, "..", "build", "bin", "animgc_bench")
work = scratch_directory("animgc-metrics-")
rows = []
for name in sys.argv[1:] or ["dance", "chicken", "cow", "horse-gallop"]:
    pvd = os.path.join(DATA, name, name + ".pvd")
    if not os.path.exists(pvd):
        print("skipping %s" % name, file=sys.stderr)
        continue
    source = simple.PVDReader(FileName=pvd)
    times = list(source.TimestepValues)
    original = series.trajectories(source, times)
    raw, tris = os.path.join(work, name + ".f64"), os.path.join(work, name + ".i64")
    series.dump_trajectories(raw, original)
    series.dump_triangles(tris, series.fetch(source, times[0]))
    core = json.loads(subprocess.run([TOOL, "metrics", raw, tris], check=True, capture_output=True,
                                     text=True, env=dict(os.environ, OMP_NUM_THREADS="1")).stdout)
    agc = os.path.join(work, name + ".agc")
    simple.SaveData(agc, proxy=source)
    distortion = simple.AnimationDistortion(Original=source, Reconstructed=simple.OpenDataFile(agc))
    start = time.perf_counter()
    distortion.UpdatePipeline(times[0])
    filter_seconds = time.perf_counter() - start
    rows.append([name, original.shape[0], len(times), core["edges"], "%.3f" % core["sted_aisted_seconds"],
                 "%.3f" % core["dmpd_seconds"], "%.3f" % core["all_seconds"], "%.0f" % core["peak_mb"],
                 "%.1f" % filter_seconds, "%.4g" % core["STED"], "%.4g" % core["AISTED"], "%.4g" % core["DMPD"]])
    print("done", name, file=sys.stderr)

header = ["sequence", "N_v", "N_f", "edges", "STED + AISTED s", "DMPD s", "all metrics s", "Core peak MiB",
          "ParaView filter s", "STED", "AISTED", "DMPD"]
print("| " + " | ".join(header) + " |")
print("|" + "---|" * len(header))
for row in rows:
    print("| " + " | ".join(str(v) for v in row) + " |")
