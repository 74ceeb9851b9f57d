"""SZ3 and ZFP on the points that `animgc_bench large ... --dump FILE.f32`
wrote, at an absolute bound (AnimGC's largest error on them), timed the
way bench/array_peers.py times them: SZ3's best of its three layouts, ZFP
fixed accuracy. Prints one JSON line.
Run with the venv's python (bench/setup_peers.sh):
    python bench/speed_peers.py FILE.f32 BOUND
"""
import json
import sys

import numpy as np

from array_peers import sz3, zfp


def main():
    path, bound = sys.argv[1], float(sys.argv[2])
    with open(path, "rb") as f:
        points, frames = (int(v) for v in np.fromfile(f, dtype=np.uint64, count=2))
        values = np.fromfile(f, dtype=np.float32).reshape(frames, points, 3)
    s, z = sz3(values, bound), zfp(values, bound)
    print(json.dumps(dict(points=points, frames=frames, bound=bound, raw_float32_mb=values.nbytes / 2**20,
                          sz3_seconds=s["seconds"], sz3_decode_seconds=s["decode_seconds"], sz3_bytes=s["bytes"],
                          sz3_layout=s["layout"], sz3_max_error=s["max_error"], zfp_seconds=z["seconds"],
                          zfp_bytes=z["bytes"], zfp_max_error=z["max_error"])))


main()
