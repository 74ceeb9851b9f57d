"""The peers of the array benchmark on a simulation's arrays (an .npz of
[frames, tuples, components] float32 or float64 arrays, as bench/run_arrays.py writes
it): SZ3 (hdf5plugin, absolute bound = relative bound x the array's range,
the layouts [tuples, components, frames], [frames, tuples, components] and
[components, tuples, frames], the best one kept), ZFP fixed accuracy
(zfpy, tolerance = the same bound, [tuples, components, frames], or
[tuples x components, frames] when a dimension exceeds zfpy's 2^16),
SPERR point-wise error mode (numcodecs-wasm-sperr, the same bound, the
best of SZ3's layouts with unit axes dropped) and zstd -19 of the raw
values.
An entry NAME#STEP is one step of an array of a changing mesh: the peers
code each step on its own and the figures are summed; entries cells:* are
the connectivity. SPERR lives in a venv of its own (numcodecs fails to
import next to zfpy), so each venv runs the codecs it has:
    $(bash scripts/venv.sh peers) bench/array_peers.py IN.npz BOUND [BOUND ...]  > peers.json
    $(bash scripts/venv.sh sperr) bench/array_peers.py --codecs sperr IN.npz BOUND [BOUND ...]  > sperr.json
"""
import argparse
import io
import json
import sys
import time

import numpy as np

CELLS = "cells:"  # npz entries of the connectivity, not arrays to compress lossy
LAYOUTS = {"tuples,components,frames": (1, 2, 0), "frames,tuples,components": (0, 1, 2),
           "components,tuples,frames": (2, 1, 0)}


def best_layout(values, code, keep_decoded=False):
    """The smallest stream of code(x) -> (bytes, decoded x, encode s, decode s)
    over the layouts; with keep_decoded, also its decoded values in the
    input's [frames, tuples, components] order."""
    best = None
    for layout, axes in LAYOUTS.items():
        x = np.ascontiguousarray(values.transpose(axes))
        size, y, seconds, decode = code(x)
        error = float(np.abs(y.astype(np.float64) - x).max())
        if best is None or size < best["bytes"]:
            best = dict(bytes=int(size), max_error=error, layout=layout, seconds=seconds, decode_seconds=decode)
            if keep_decoded:
                best["decoded"] = y.transpose(np.argsort(axes))
    return best


def sz3_stream(x, bound):
    import h5py
    import hdf5plugin
    started = time.perf_counter()
    buffer = io.BytesIO()
    with h5py.File(buffer, "w") as f:
        f.create_dataset("a", data=x, chunks=x.shape, **hdf5plugin.SZ3(absolute=bound))
    seconds = time.perf_counter() - started
    with h5py.File(buffer, "r") as f:
        size = f["a"].id.get_storage_size()
        started = time.perf_counter()
        y = f["a"][()]
        return size, y, seconds, time.perf_counter() - started


def sperr_stream(x, bound):
    """SPERR codes 1- to 3-D arrays; unit axes are dropped first (a scalar's
    component axis), as a user would."""
    from numcodecs_wasm_sperr import Sperr
    squeezed = np.ascontiguousarray(x.reshape([n for n in x.shape if n > 1] or [1]))
    # Its error must be positive: a constant array's (bound 0) codes exactly under the tiniest one.
    codec = Sperr(mode="pwe", pwe=max(bound, np.finfo(np.float64).tiny))
    started = time.perf_counter()
    packed = codec.encode(squeezed)
    seconds = time.perf_counter() - started
    started = time.perf_counter()
    y = np.asarray(codec.decode(packed)).reshape(x.shape)
    return np.asarray(packed).nbytes, y, seconds, time.perf_counter() - started


def sz3(values, bound, keep_decoded=False):
    return best_layout(values, lambda x: sz3_stream(x, bound), keep_decoded)


def sperr(values, bound):
    return best_layout(values, lambda x: sperr_stream(x, bound))


def zfp(values, bound):
    import zfpy
    x = np.ascontiguousarray(values.transpose(1, 2, 0))
    if max(x.shape) >= 1 << 16:  # zfpy's header holds 16 bits per dimension of a 3-D array
        x = x.reshape(-1, x.shape[2])
    started = time.perf_counter()
    packed = zfpy.compress_numpy(x, tolerance=bound)
    seconds = time.perf_counter() - started
    y = zfpy.decompress_numpy(packed)
    return dict(bytes=len(packed), max_error=float(np.abs(y.astype(np.float64) - x).max()), seconds=seconds)


def zstd(values):
    import zstandard
    started = time.perf_counter()
    packed = zstandard.ZstdCompressor(level=19).compress(np.ascontiguousarray(values).tobytes())
    return dict(bytes=len(packed), max_error=0.0, seconds=time.perf_counter() - started)


def combined(results):
    """One figure for an array coded one step at a time: the bytes and
    seconds summed, the worst error and the first step's layout."""
    out = dict(results[0])
    for key in ("bytes", "seconds", "decode_seconds"):
        if key in out:
            out[key] = sum(r[key] for r in results)
    out["max_error"] = max(r["max_error"] for r in results)
    return out


CODECS = {"sz3": sz3, "zfp": zfp, "sperr": sperr}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--codecs", default="sz3,zfp,zstd",
                        help="comma-separated, of %s and zstd (lossless, of the arrays and the connectivity)" % ",".join(CODECS))
    parser.add_argument("npz")
    parser.add_argument("bounds", nargs="+", type=float)
    args = parser.parse_args()
    codecs = args.codecs.split(",")
    lossless = "zstd" in codecs
    codecs = [c for c in codecs if c != "zstd"]
    data = np.load(args.npz)
    result = {"arrays": {}, "zstd": {}}
    # The connectivity a user stores beside the compressed fields (zstd -19
    # of the offsets and indices as int32, and the cell types), of every
    # step when the mesh changes.
    cells = [data[k] for k in data.files if k.startswith(CELLS)]
    if lossless:
        result["connectivity_zstd"] = zstd(np.concatenate([c.astype(np.int32).ravel() for c in cells]))["bytes"] if cells else 0
    # NAME#STEP: an array of a changing mesh, one step per entry.
    names = {}
    for key in (k for k in data.files if not k.startswith(CELLS)):
        names.setdefault(key.split("#")[0], []).append(data[key])
    for name, parts in names.items():
        finite = np.concatenate([p[np.isfinite(p)] for p in parts])
        spread = float(finite.max() - finite.min())
        result["arrays"][name] = dict(range=spread, raw_bytes=int(sum(p.nbytes for p in parts)),
                                      shape=list(parts[0].shape) if len(parts) == 1 else [len(parts)] + list(parts[0].shape[1:]))
        if lossless:
            result["zstd"][name] = combined([zstd(p) for p in parts])
        for bound in args.bounds:
            entry = result.setdefault(repr(bound), {})
            entry[name] = {codec: combined([CODECS[codec](p, bound * spread) for p in parts]) for codec in codecs}
    json.dump(result, sys.stdout, indent=1)


if __name__ == "__main__":
    main()
