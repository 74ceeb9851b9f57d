"""`animgc compress` end to end against reading the same series with VTK's
XML readers plus SZ3's compression of its points (issue 30, item 6), in one
run per series: the CLI reads a .pvd of XML files ahead on every core
(AnimGCSeriesReader); ParaView's PVD reader (SaveData in a pvpython, the
path before) is timed beside it and must give the same bytes.

    /usr/bin/python3 bench/run_read_ahead.py [--series cow,dance,chicken,sheet-lzma] [--build build]

cow, dance and chicken are ../shared/data's LZMA .vtp series; sheet-lzma is
the 15,830-point, 222-frame waving sheet (bench/make_sheet_pvd.py) written
with LZMA, the size and compressor of the issue's series. SZ3 runs at the
largest error of the CLI's file (bench/speed_peers.py, best of its three
layouts). Prints a Markdown table; one JSON line per series on stderr.
"""
import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SHARED = os.path.join(ROOT, "..", "shared", "data")

# Reads every file of the .pvd with VTK's XML reader, one after the other,
# and dumps the points for speed_peers.py; prints the reading seconds.
READ = r"""
import json, sys, time
import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkIOXML import vtkXMLGenericDataObjectReader
from animgc.inputs import xml_series
times, files = xml_series(sys.argv[1])
start = time.time()
frames = []
for name in files:
    reader = vtkXMLGenericDataObjectReader()
    reader.SetFileName(name)
    reader.Update()
    frames.append(numpy_support.vtk_to_numpy(reader.GetOutput().GetPoints().GetData()))
seconds = time.time() - start
with open(sys.argv[2], "wb") as dump:
    np.array([frames[0].shape[0], len(frames)], dtype=np.uint64).tofile(dump)
    for points in frames:
        points.astype(np.float32).tofile(dump)
print(json.dumps({"read_seconds": seconds}))
"""

PVD_READER = r"""
import sys
from paraview import simple
simple.SaveData(sys.argv[2], proxy=simple.PVDReader(FileName=sys.argv[1]))
"""


def wall(command, env=None):
    started = time.time()
    done = subprocess.run(command, capture_output=True, text=True, env=env)
    if done.returncode != 0:
        sys.exit("%s failed:\n%s" % (" ".join(command), done.stderr[-2000:]))
    return time.time() - started, done.stdout


def series(name, build, work):
    if name == "sheet-lzma":
        out = os.path.join(ROOT, "build", "bench-data", "sheet-15830-222-lzma")
        if not os.path.exists(os.path.join(out, "sheet.pvd")):
            subprocess.run([os.path.join(build, "bin", "animgc-pvpython"), "--no-mpi", os.path.join(HERE, "make_sheet_pvd.py"),
                            "15830", "222", out, "lzma"], check=True, stdout=subprocess.DEVNULL)
        return os.path.join(out, "sheet.pvd")
    return os.path.join(SHARED, name, name + ".pvd")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--series", default="cow,dance,chicken,sheet-lzma")
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    args = parser.parse_args()
    peers_python = subprocess.run(["bash", os.path.join(HERE, "setup_peers.sh")], check=True, capture_output=True,
                                  text=True).stdout.strip().splitlines()[-1]
    pvpython = os.path.join(args.build, "bin", "animgc-pvpython")
    work = os.path.join(ROOT, "build", "bench-read-ahead")
    os.makedirs(work, exist_ok=True)
    scripts = {}
    for key, text in (("read", READ), ("pvd", PVD_READER)):
        scripts[key] = os.path.join(work, key + ".py")
        with open(scripts[key], "w") as f:
            f.write(text)
    rows = []
    for name in args.series.split(","):
        pvd = series(name, args.build, work)
        cli_agc, pvd_agc, dump = (os.path.join(work, name + suffix) for suffix in (".agc", "-pvd.agc", ".f32"))
        cli_seconds, out = wall([os.path.join(args.build, "bin", "animgc"), "compress", pvd, cli_agc, "--json"])
        figures = json.loads(out[out.index("{"):])
        pvd_seconds, _ = wall([pvpython, "--no-mpi", scripts["pvd"], pvd, pvd_agc])
        if open(cli_agc, "rb").read() != open(pvd_agc, "rb").read():
            sys.exit("%s: the read-ahead file differs from the PVD reader's" % name)
        _, out = wall([pvpython, "--no-mpi", scripts["read"], pvd, dump])
        read_seconds = json.loads(out.strip().splitlines()[-1])["read_seconds"]
        peers = subprocess.run([peers_python, os.path.join(HERE, "speed_peers.py"), dump, repr(figures["MaxError"])],
                               check=True, capture_output=True, text=True, cwd=HERE)
        p = json.loads(peers.stdout.strip().splitlines()[-1])
        row = dict(series=name, points=p["points"], frames=p["frames"], cli_seconds=cli_seconds,
                   pvd_reader_seconds=pvd_seconds, read_seconds=read_seconds, sz3_seconds=p["sz3_seconds"],
                   agc_bytes=figures["CompressedBytes"], sz3_bytes=p["sz3_bytes"], max_error=figures["MaxError"])
        print(json.dumps(row), file=sys.stderr)
        rows.append(row)
        os.remove(dump)
    print("| series | points x frames | `animgc compress` s (read ahead) | the same through ParaView's PVD reader s | "
          "VTK XML read s | SZ3 s | read + SZ3 s | CLI / (read + SZ3) | AnimGC bytes | SZ3 bytes |")
    print("|" + "---|" * 10)
    for r in rows:
        both = r["read_seconds"] + r["sz3_seconds"]
        print("| %s | %d x %d | %.1f | %.1f | %.1f | %.1f | %.1f | %.2fx | %d | %d |" % (
            r["series"], r["points"], r["frames"], r["cli_seconds"], r["pvd_reader_seconds"], r["read_seconds"],
            r["sz3_seconds"], both, r["cli_seconds"] / both, r["agc_bytes"], r["sz3_bytes"]))


if __name__ == "__main__":
    main()
