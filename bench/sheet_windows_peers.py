"""SZ3 on the waving sheet of `animgc_bench large POINTS FRAMES 3
--frames-per-window W`, window by window as a user would feed a sequence
too large for memory (each window's frames x points x 3 float32 array at
an absolute bound: AnimGC's largest error on the same points), the points
made here with the formula of bench/make_sheet_pvd.py. Sums the bytes and
the times over the windows; prints one JSON line.
Run with the venv's python (bench/setup_peers.sh):
    python bench/sheet_windows_peers.py POINTS FRAMES W BOUND [--layout frames,tuples,components]
With --layout, every window in that layout only (three times faster than
SZ3's best of the three layouts per window).
"""
import json
import sys

import numpy as np

import array_peers
from array_peers import sz3


def window(side, first, count):
    v = np.arange(side * side)
    x = (v % side).astype(np.float64) / side
    y = (v // side).astype(np.float64) / side
    out = np.empty((count, side * side, 3), dtype=np.float32)
    for k in range(count):
        t = 0.05 * (first + k)
        out[k, :, 0] = x + 0.02 * np.sin(6 * y + t)
        out[k, :, 1] = y
        out[k, :, 2] = 0.1 * np.sin(8 * x - 3 * t) * np.cos(5 * y + t) + 0.05 * x * y * np.sin(2 * t)
    return out


def main():
    points, frames, per_window, bound = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
    if "--layout" in sys.argv:
        layout = sys.argv[sys.argv.index("--layout") + 1]
        array_peers.LAYOUTS = {layout: array_peers.LAYOUTS[layout]}
    side = int(np.sqrt(float(points)))
    total = dict(bytes=0, seconds=0.0, decode_seconds=0.0, max_error=0.0, layouts=[])
    for first in range(0, frames, per_window):
        s = sz3(window(side, first, min(per_window, frames - first)), bound)
        total["bytes"] += s["bytes"]
        total["seconds"] += s["seconds"]
        total["decode_seconds"] += s["decode_seconds"]
        total["max_error"] = max(total["max_error"], s["max_error"])
        total["layouts"].append(s["layout"])
        print(json.dumps(dict(first=first, **{k: s[k] for k in ("bytes", "seconds", "layout")})), file=sys.stderr, flush=True)
    print(json.dumps(dict(points=side * side, frames=frames, frames_per_window=per_window, bound=bound,
                          raw_float32_mb=12.0 * side * side * frames / 2 ** 20, sz3_bytes=total["bytes"],
                          sz3_seconds=total["seconds"], sz3_decode_seconds=total["decode_seconds"],
                          sz3_max_error=total["max_error"], sz3_layouts=sorted(set(total["layouts"])))))


main()
