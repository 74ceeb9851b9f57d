"""SZ3 on a sequence's points for the rate-distortion benchmark: the
trajectories that bench/run_rd.py dumps (BenchInput.h's layout) as a
[frames, points, 3] array, at absolute bounds of a fraction of the
bounding box's largest side, each in its best of the three layouts of
bench/array_peers.py. Writes each decoded sequence beside the input and
prints one JSON line per bound: {"decoded", "setting", "bytes"}; run_rd.py
measures them with rd_bench --decoded.
Run with the venv's python (bench/setup_peers.sh):
    python bench/rd_peers.py TRAJECTORIES.f64
"""
import json
import sys

import numpy as np

from array_peers import sz3

BOUNDS = [1e-1, 5e-2, 3e-2, 2e-2, 1e-2, 5e-3, 3e-3, 2e-3, 1e-3, 5e-4, 3e-4, 1e-4, 3e-5, 1e-5]


def main():
    path = sys.argv[1]
    with open(path, "rb") as f:
        points, frames = (int(v) for v in np.fromfile(f, dtype=np.uint64, count=2))
        b = np.fromfile(f, dtype=np.float64).reshape(points, frames, 3)
    values = np.ascontiguousarray(b.transpose(1, 0, 2).astype(np.float32))  # what a solver writes: float32
    side = float((values.max(axis=(0, 1)) - values.min(axis=(0, 1))).max())
    for bound in BOUNDS:
        best = sz3(values, bound * side, keep_decoded=True)
        decoded = "%s.sz3-%g.f64" % (path, bound)
        with open(decoded, "wb") as out:
            np.array([points, frames], dtype=np.uint64).tofile(out)
            np.ascontiguousarray(best["decoded"].transpose(1, 0, 2), dtype=np.float64).tofile(out)
        print(json.dumps(dict(decoded=decoded, setting="bound=%g %s" % (bound, best["layout"]), bytes=best["bytes"])))


main()
