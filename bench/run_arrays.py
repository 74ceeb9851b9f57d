"""Arrays under an error bound against SZ3, ZFP, SPERR and zstd on simulations.

Run:  build/bin/animgc-pvpython bench/run_arrays.py [--bounds 1e-2,1e-3,1e-4] [FILE ...]
(default: ../shared/data/plate/plate.pvd and, when present, the larger plate
that bench/make_large_plate.py writes; any file ParaView opens), or
      build/bin/animgc-pvpython bench/run_arrays.py --solver all
for the solver outputs of animgc_tools.solver_outputs at their bench size
(Exodus, a legacy series, a P1-DG XDMF checkpoint, a remeshed AVS UCD
series, an image-data series). For each relative bound b, AnimGC
writes the whole file with ArrayErrorBound = b and MaxVertexError = b x the
points' coordinate range (the points under the same bound as SZ3 gets); the
decoded file's largest error of every array and of the points is measured
here, value by value. The peers (bench/array_peers.py, in the venvs of
scripts/venv.sh: SZ3, ZFP and zstd in one, SPERR in its own) get the points and every array with the same
absolute bounds. Writes bench/results/arrays-<name>.json and prints the
tables of docs/BENCHMARKS.md.
"""
import argparse
import glob
import json
import os
import re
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


def leaves(data):
    """The datasets of a composite dataset, depth first, or the dataset itself."""
    if not data.IsA("vtkCompositeDataSet"):
        return [data]
    found, iterator = [], data.NewIterator()
    iterator.InitTraversal()
    while not iterator.IsDoneWithTraversal():
        found.append(iterator.GetCurrentDataObject())
        iterator.GoToNextItem()
    return found


def snapshot(proxy, t):
    """{name: [tuples, components] in its own precision (float32 or float64)} of one step: the points (of the
    datasets that hold them) and every floating-point point and cell array,
    the leaves of a tree one after another; and the connectivity a user
    stores beside them (unstructured grids and polygons)."""
    proxy.UpdatePipeline(t)
    arrays, cells = {}, {}
    for leaf in leaves(proxy.GetClientSideObject().GetOutputDataObject(0)):  # Fetch cannot move a partitioned collection
        entries = []
        if leaf.IsA("vtkPointSet") and leaf.GetPoints() is not None:
            entries.append(("points", numpy_support.vtk_to_numpy(leaf.GetPoints().GetData())))
        for attributes in (leaf.GetPointData(), leaf.GetCellData()):
            for a in range(attributes.GetNumberOfArrays()):
                array = attributes.GetArray(a)
                if array is not None and array.GetDataType() in (10, 11):  # VTK_FLOAT, VTK_DOUBLE
                    entries.append((array.GetName(), numpy_support.vtk_to_numpy(array)))
        for name, values in entries:
            # In the array's own precision: a float64 array cast to float32 would add its rounding to the errors.
            arrays.setdefault(name, []).append(np.array(values).reshape(values.shape[0], -1))
        lists = []
        if leaf.IsA("vtkUnstructuredGrid"):
            lists = [("cells", leaf.GetCells()), ("types", None)]
        elif leaf.IsA("vtkPolyData"):
            lists = [("polys", leaf.GetPolys()), ("lines", leaf.GetLines()), ("verts", leaf.GetVerts())]
        for kind, cell_array in lists:
            parts = [numpy_support.vtk_to_numpy(leaf.GetCellTypesArray())] if cell_array is None else \
                [numpy_support.vtk_to_numpy(cell_array.GetOffsetsArray()),
                 numpy_support.vtk_to_numpy(cell_array.GetConnectivityArray())]
            cells.setdefault(kind, []).extend(parts)
    return {k: np.concatenate(v) for k, v in arrays.items()}, {k: np.concatenate(v) for k, v in cells.items() if v}


def frames_of(proxy, times):
    """Per name, [frames, tuples, components] when every step has the same
    tuples, else the list of each step's [tuples, components]; and the
    connectivity entries of the npz the peers read (the first step's when
    the mesh never changes, else every step's)."""
    steps = [snapshot(proxy, t) for t in times]
    out = {}
    for name in steps[0][0]:
        frames = [s[0][name] for s in steps if name in s[0]]
        out[name] = np.array(frames) if len({f.shape for f in frames}) == 1 and len(frames) == len(steps) else frames
    same_mesh = all(s[1].keys() == steps[0][1].keys() and all(np.array_equal(s[1][k], steps[0][1][k]) for k in s[1])
                    for s in steps)
    cells = {}
    for f, (_, connectivity) in enumerate(steps[:1] if same_mesh else steps):
        cells.update({"cells:%s#%d" % (k, f): v for k, v in connectivity.items()})
    return out, cells


def npz_entries(originals):
    """An array of a changing mesh goes to the peers one step at a time
    (NAME#STEP, [1, tuples, components]): each step is a file of its own."""
    entries = {}
    for name, values in originals.items():
        if isinstance(values, list):
            entries.update({"%s#%d" % (name, f): v[None] for f, v in enumerate(values)})
        else:
            entries[name] = values
    return entries


def worst_error(restored, original):
    if isinstance(original, list):
        return max(float(np.abs(r.astype(np.float64) - o).max()) for r, o in zip(restored, original))
    return float(np.abs(restored.astype(np.float64) - original).max())


def input_bytes(path):
    """The bytes of the input as the solver wrote it: every file of its folder."""
    folder = os.path.dirname(path if isinstance(path, str) else path[0])
    return sum(os.path.getsize(os.path.join(folder, f)) for f in os.listdir(folder)
               if os.path.isfile(os.path.join(folder, f)))


def peers_of(npz, bounds):
    """The peers' figures on the arrays of npz: SZ3, ZFP and zstd from the
    peers' venv, SPERR from its own, merged per bound and array."""
    figures = []
    for kind, codecs in (("peers", "sz3,zfp,zstd"), ("sperr", "sperr")):
        python = subprocess.run(["bash", os.path.join(ROOT, "scripts", "venv.sh"), kind], check=True, capture_output=True,
                                text=True).stdout.strip()
        done = subprocess.run([python, os.path.join(HERE, "array_peers.py"), "--codecs", codecs, npz] + [repr(b) for b in bounds],
                              capture_output=True, text=True)
        if done.returncode != 0:
            sys.exit("bench/array_peers.py --codecs %s failed:\n%s" % (codecs, done.stderr))
        figures.append(json.loads(done.stdout))
    peers, sperr = figures
    for bound in bounds:
        for name, codecs in sperr[repr(bound)].items():
            peers[repr(bound)][name].update(codecs)
    return peers


def run(path, bounds, work, reuse_peers=False, name=None):
    name = name or os.path.splitext(os.path.basename(path if isinstance(path, str) else path[0]))[0]
    source = simple.OpenDataFile(path)
    times = list(source.TimestepValues) if source.TimestepValues else [0.0]
    originals, cells = frames_of(source, times)
    npz = os.path.join(work, name + ".npz")
    np.savez(npz, **npz_entries(originals), **cells)
    previous = os.path.join(HERE, "results", "arrays-%s.json" % name)
    peers = None
    if reuse_peers and os.path.exists(previous):
        peers = json.load(open(previous))["peers"]
    peers = peers or peers_of(npz, bounds)
    result = dict(name=name, frames=len(times), series_bytes=input_bytes(path), peers=peers, animgc={})
    for bound in bounds:
        agc = os.path.join(work, "%s-%g.agc" % (name, bound))
        point_bound = bound * peers["arrays"]["points"]["range"] if "points" in peers["arrays"] else 0.0
        started = time.perf_counter()
        simple.SaveData(agc, proxy=source, ArrayErrorBound=bound, MaxVertexError=point_bound)
        seconds = time.perf_counter() - started
        decoded = simple.OpenDataFile(agc)
        started = time.perf_counter()
        restored, _ = frames_of(decoded, times)
        decode_seconds = time.perf_counter() - started
        measured = {key: worst_error(restored[key], values) for key, values in originals.items()}
        simple.Delete(decoded)
        info = animgc.info(agc)
        chunks = {}
        for block in info["blocks"]:
            for a in block["arrays"]:
                chunks[a["name"]] = chunks.get(a["name"], 0) + a["bytes"]
        chunks["points"] = info["geometry_bytes"] + sum(c["bytes"] + 16 for c in info["chunks"] if c["type"] == "VCOR")  # geometry_bytes holds PREF, PBND and PGRD
        result["animgc"][repr(bound)] = dict(bytes=os.path.getsize(agc), seconds=seconds, decode_seconds=decode_seconds,
                                             max_error=measured, chunk_bytes=chunks)
        print("%s %g: %d bytes in %.1f s" % (name, bound, os.path.getsize(agc), seconds), file=sys.stderr)
    simple.Delete(source)
    return result


def over_bound(error, bound, spread):
    """error in units of the bound (an array of one value must be exact)."""
    return error / (bound * spread) if spread > 0 else (0.0 if error == 0 else float("inf"))


def report(r):
    arrays = r["peers"]["arrays"]
    raw = sum(a["raw_bytes"] for a in arrays.values())
    print("\n%s: %d frames, raw %d bytes, input files %d bytes" % (r["name"], r["frames"], raw, r["series_bytes"]))
    connectivity = r["peers"].get("connectivity_zstd", 0)
    print("\nThe peers' files: the points and arrays as they code them, plus the connectivity with zstd -19 (%d bytes); "
          "AnimGC's: the whole .agc. Arrays alone: AnimGC's BARY chunks and point reference against the peers' arrays "
          "and points.\n" % connectivity)
    print("| bound | AnimGC .agc | SZ3 + connectivity | ZFP + connectivity | SPERR + connectivity | zstd -19 | SZ3 / AnimGC "
          "| arrays alone: SZ3 / AnimGC | input files / AnimGC | worst error / bound: AnimGC, SZ3, SPERR "
          "| encode s: AnimGC (read + write), SZ3, SPERR |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    zstd = sum(v["bytes"] for v in r["peers"]["zstd"].values())
    for bound, ours in r["animgc"].items():
        peer = r["peers"][bound]
        sz3 = sum(p["sz3"]["bytes"] for p in peer.values())
        zfp = sum(p["zfp"]["bytes"] for p in peer.values())
        sperr = sum(p["sperr"]["bytes"] for p in peer.values())
        worst = max(over_bound(ours["max_error"][k], float(bound), arrays[k]["range"]) for k in arrays)
        worst_peer = {codec: max(over_bound(peer[k][codec]["max_error"], float(bound), arrays[k]["range"]) for k in arrays)
                      for codec in ("sz3", "sperr")}
        arrays_alone = sum(ours["chunk_bytes"].get(k, 0) for k in arrays)
        print("| %s | %d | %d | %d | %d | %d | **%.2fx** | %.2fx | %.1fx | %.3f, %.3f, %.3f | %.1f, %.1f, %.1f |" % (
            bound, ours["bytes"], sz3 + connectivity, zfp + connectivity, sperr + connectivity, zstd + connectivity,
            (sz3 + connectivity) / ours["bytes"], sz3 / arrays_alone, r["series_bytes"] / ours["bytes"], worst,
            worst_peer["sz3"], worst_peer["sperr"], ours["seconds"], sum(p["sz3"]["seconds"] for p in peer.values()),
            sum(p["sperr"]["seconds"] for p in peer.values())))
    print("\nPer array (bytes; AnimGC's chunk, the points' being the geometry and its corrections):\n")
    print("| bound | array | AnimGC | SZ3 (layout) | ZFP | SPERR (layout) | AnimGC error / bound |")
    print("|---|---|---|---|---|---|---|")
    for bound, ours in r["animgc"].items():
        for k in arrays:
            p = r["peers"][bound][k]
            print("| %s | %s | %d | %d (%s) | %d | %d (%s) | %.3f |" % (
                bound, k, ours["chunk_bytes"].get(k, 0), p["sz3"]["bytes"], p["sz3"]["layout"], p["zfp"]["bytes"],
                p["sperr"]["bytes"], p["sperr"]["layout"], over_bound(ours["max_error"][k], float(bound), arrays[k]["range"])))


# The solver outputs of issue 31 (animgc_tools.solver_outputs at its bench
# size): name, the writer (meshio in its venv, or VTK's), its case.
SOLVER_CASES = [("exodus", "vtk", "exodus"), ("legacy", "vtk", "legacy"), ("xdmf-dg", "meshio", "xdmf-dg"),
                ("ucd", "meshio", "ucd"), ("image", "vtk", "vti")]


def solver_inputs(names):
    """Writes the chosen solver cases under build/bench-data/solver; returns (name, file) pairs."""
    sys.path.insert(0, os.path.join(ROOT, "Python"))
    from animgc_tools import solver_outputs
    made = []
    for name, writer, kind in SOLVER_CASES:
        if names and name not in names:
            continue
        folder = os.path.join(ROOT, "build", "bench-data", "solver", name)
        if os.path.isdir(folder):
            for f in os.listdir(folder):
                os.remove(os.path.join(folder, f))
        written = solver_outputs.write_vtk_case(kind, folder, "bench") if writer == "vtk" else \
            solver_outputs.write_meshio_case_in_venv(kind, folder, "bench")
        if kind == "legacy":  # the first file's name; a series is opened as the list of its files
            written = sorted(glob.glob(os.path.join(folder, "*.vtk")), key=lambda p: int(re.findall(r"\d+", p)[-1]))
        made.append((name, written if isinstance(written, str) or len(written) > 1 else written[0]))
    return made


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("inputs", nargs="*")
    parser.add_argument("--bounds", default="1e-2,1e-3,1e-4")
    parser.add_argument("--solver", default=None, metavar="NAMES",
                        help="the solver outputs (all, or some of %s, comma-separated) instead of the inputs"
                        % ",".join(c[0] for c in SOLVER_CASES))
    parser.add_argument("--reuse-peers", action="store_true",
                        help="take the peers' figures from the last bench/results/arrays-<name>.json (they depend only on the data)")
    args = parser.parse_args()
    if args.solver:
        inputs = solver_inputs([] if args.solver == "all" else args.solver.split(","))
    else:
        inputs = [(None, os.path.abspath(p)) for p in args.inputs or [
            p for p in (os.path.join(ROOT, "..", "shared", "data", "plate", "plate.pvd"),
                        os.path.join(ROOT, "build", "bench-data", "plate-large", "plate-large.pvd")) if os.path.exists(p)]]
    work = scratch_directory("animgc-arrays-")
    for name, path in inputs:
        r = run(path, [float(b) for b in args.bounds.split(",")], work, args.reuse_peers,
                name and "solver-" + name)
        with open(os.path.join(HERE, "results", "arrays-%s.json" % r["name"]), "w") as out:
            json.dump(r, out, indent=1)
        report(r)


main()
