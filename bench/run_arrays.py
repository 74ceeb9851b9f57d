"""Arrays under an error bound against SZ3, ZFP and zstd on simulations.

Run:  build/bin/animgc-pvpython bench/run_arrays.py [--bounds 1e-2,1e-3,1e-4] [PVD ...]
(default: ../shared/data/plate/plate.pvd and, when present, the larger plate
that bench/make_large_plate.py writes). For each relative bound b, AnimGC
writes the whole file with ArrayErrorBound = b and MaxVertexError = b x the
points' coordinate range (the points under the same bound as SZ3 gets); the
decoded file's largest error of every array and of the points is measured
here, value by value. The peers (bench/array_peers.py, in the venv of
bench/setup_peers.sh) get the points and every array with the same
absolute bounds. Writes bench/results/arrays-<name>.json and prints the
tables of docs/BENCHMARKS.md.
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import time

import numpy as np
import animgc
from animgc import scratch_directory
from paraview import servermanager, simple
from vtkmodules.util import numpy_support

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def frames_of(proxy, times):
    """{name: [frames, tuples, components] float32} for the points and every
    floating-point point and cell array."""
    out = {}
    for t in times:
        proxy.UpdatePipeline(t)
        data = servermanager.Fetch(proxy)
        entries = [("points", numpy_support.vtk_to_numpy(data.GetPoints().GetData()))]
        for attributes in (data.GetPointData(), data.GetCellData()):
            for a in range(attributes.GetNumberOfArrays()):
                array = attributes.GetArray(a)
                if array is not None and array.GetDataType() in (10, 11):  # VTK_FLOAT, VTK_DOUBLE
                    entries.append((array.GetName(), numpy_support.vtk_to_numpy(array)))
        for name, values in entries:
            out.setdefault(name, []).append(np.array(values, dtype=np.float32).reshape(values.shape[0], -1))
    return {name: np.array(v) for name, v in out.items()}


def run(pvd, bounds, peers_python, work, reuse_peers=False):
    name = os.path.splitext(os.path.basename(pvd))[0]
    source = simple.OpenDataFile(pvd)
    times = list(source.TimestepValues)
    originals = frames_of(source, times)
    npz = os.path.join(work, name + ".npz")
    source.UpdatePipeline(times[0])
    first = servermanager.Fetch(source)
    cells = {}
    if first.IsA("vtkUnstructuredGrid"):
        cells = {"cells:offsets": numpy_support.vtk_to_numpy(first.GetCells().GetOffsetsArray()),
                 "cells:connectivity": numpy_support.vtk_to_numpy(first.GetCells().GetConnectivityArray()),
                 "cells:types": numpy_support.vtk_to_numpy(first.GetCellTypesArray())}
    np.savez(npz, **originals, **cells)
    previous = os.path.join(HERE, "results", "arrays-%s.json" % name)
    peers = None
    if reuse_peers and os.path.exists(previous):
        peers = json.load(open(previous))["peers"]
        if "connectivity_zstd" not in peers:
            peers["connectivity_zstd"] = json.loads(subprocess.run(
                [peers_python, os.path.join(HERE, "array_peers.py"), npz, "--connectivity-only"], check=True,
                capture_output=True, text=True).stdout)["connectivity_zstd"]
    done = None if peers else subprocess.run([peers_python, os.path.join(HERE, "array_peers.py"), npz] + [repr(b) for b in bounds],
                          capture_output=True, text=True)
    if done is not None and done.returncode != 0:
        sys.exit("bench/array_peers.py failed:\n" + done.stderr)
    peers = peers or json.loads(done.stdout)
    series = sum(os.path.getsize(p) for p in glob.glob(os.path.join(os.path.dirname(pvd), "*.vtu")))
    result = dict(name=name, frames=len(times), series_bytes=series, peers=peers, animgc={})
    for bound in bounds:
        agc = os.path.join(work, "%s-%g.agc" % (name, bound))
        point_bound = bound * peers["arrays"]["points"]["range"]
        started = time.perf_counter()
        simple.SaveData(agc, proxy=source, ArrayErrorBound=bound, MaxVertexError=point_bound)
        seconds = time.perf_counter() - started
        decoded = simple.OpenDataFile(agc)
        measured = {k: 0.0 for k in originals}
        started = time.perf_counter()
        restored = frames_of(decoded, times)
        decode_seconds = time.perf_counter() - started
        for key, values in originals.items():
            measured[key] = float(np.abs(restored[key].astype(np.float64) - values).max())
        simple.Delete(decoded)
        info = animgc.info(agc)
        chunks = {a["name"]: a["bytes"] for a in info["blocks"][0]["arrays"]}
        chunks["points"] = info["geometry_bytes"] + sum(c["bytes"] + 16 for c in info["chunks"] if c["type"] == "VCOR")
        result["animgc"][repr(bound)] = dict(bytes=os.path.getsize(agc), seconds=seconds, decode_seconds=decode_seconds,
                                             max_error=measured, chunk_bytes=chunks)
        print("%s %g: %d bytes in %.1f s" % (name, bound, os.path.getsize(agc), seconds), file=sys.stderr)
    simple.Delete(source)
    return result


def report(r):
    arrays = r["peers"]["arrays"]
    raw = sum(a["raw_bytes"] for a in arrays.values())
    print("\n%s: %d frames, raw float32 %d bytes, .vtu series %d bytes" % (r["name"], r["frames"], raw, r["series_bytes"]))
    connectivity = r["peers"].get("connectivity_zstd", 0)
    print("\nThe peers' files: the points and arrays as they code them, plus the connectivity with zstd -19 (%d bytes); "
          "AnimGC's: the whole .agc. Arrays alone: AnimGC's BARY chunks and point reference against the peers' arrays "
          "and points.\n" % connectivity)
    print("| bound | AnimGC .agc | SZ3 + connectivity | ZFP + connectivity | zstd -19 | SZ3 / AnimGC | arrays alone: SZ3 / AnimGC "
          "| series / AnimGC | worst error / bound: AnimGC, SZ3 | encode s: AnimGC (read + write), SZ3 |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    zstd = sum(v["bytes"] for v in r["peers"]["zstd"].values())
    for bound, ours in r["animgc"].items():
        peer = r["peers"][bound]
        sz3 = sum(p["sz3"]["bytes"] for p in peer.values())
        zfp = sum(p["zfp"]["bytes"] for p in peer.values())
        worst = max(ours["max_error"][k] / (float(bound) * arrays[k]["range"]) for k in arrays)
        worst_sz3 = max(peer[k]["sz3"]["max_error"] / (float(bound) * arrays[k]["range"]) for k in arrays)
        arrays_alone = sum(ours["chunk_bytes"].get(k, 0) for k in arrays)
        print("| %s | %d | %d | %d | %d | **%.2fx** | %.2fx | %.1fx | %.3f, %.3f | %.1f, %.1f |" % (
            bound, ours["bytes"], sz3 + connectivity, zfp + connectivity, zstd + connectivity,
            (sz3 + connectivity) / ours["bytes"], sz3 / arrays_alone, r["series_bytes"] / ours["bytes"], worst, worst_sz3,
            ours["seconds"], sum(p["sz3"]["seconds"] for p in peer.values())))
    print("\nPer array (bytes; AnimGC's chunk, the points' being the geometry and its corrections):\n")
    print("| bound | array | AnimGC | SZ3 (layout) | ZFP | AnimGC error / bound |")
    print("|---|---|---|---|---|---|")
    for bound, ours in r["animgc"].items():
        for k in arrays:
            p = r["peers"][bound][k]
            print("| %s | %s | %d | %d (%s) | %d | %.3f |" % (bound, k, ours["chunk_bytes"].get(k, 0), p["sz3"]["bytes"],
                                                             p["sz3"]["layout"], p["zfp"]["bytes"],
                                                             ours["max_error"][k] / (float(bound) * arrays[k]["range"])))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("inputs", nargs="*")
    parser.add_argument("--bounds", default="1e-2,1e-3,1e-4")
    parser.add_argument("--reuse-peers", action="store_true",
                        help="take the peers' figures from the last bench/results/arrays-<name>.json (they depend only on the data)")
    args = parser.parse_args()
    inputs = args.inputs or [p for p in (os.path.join(ROOT, "..", "shared", "data", "plate", "plate.pvd"),
                                         os.path.join(ROOT, "build", "bench-data", "plate-large", "plate-large.pvd"))
                             if os.path.exists(p)]
    peers_python = subprocess.run(["bash", os.path.join(HERE, "setup_peers.sh")], check=True, capture_output=True,
                                  text=True).stdout.strip()
    work = scratch_directory("animgc-arrays-")
    for pvd in inputs:
        r = run(os.path.abspath(pvd), [float(b) for b in args.bounds.split(",")], peers_python, work, args.reuse_peers)
        with open(os.path.join(HERE, "results", "arrays-%s.json" % r["name"]), "w") as out:
            json.dump(r, out, indent=1)
        report(r)


main()
