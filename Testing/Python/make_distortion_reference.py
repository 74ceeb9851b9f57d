"""The chapter-5 metrics of a small deterministic case, computed by the plain
reference implementation (reference_metrics.py), for the Core's own test of
ComputeDistortion (Testing/Core/TestDistortion.cxx reads the file).

    python3 Testing/Python/make_distortion_reference.py   # rewrites data/distortion_reference.tsv

The case (the Core test builds the same one): a 7 x 6 grid of two triangles
per square waving over 9 frames, its corner 0 still, and a reconstruction
perturbed by fixed sines. Values are written with repr (exact doubles).
"""
import math
import os

import numpy as np

import reference_metrics

HERE = os.path.dirname(os.path.abspath(__file__))
PATH = os.path.join(HERE, "data", "distortion_reference.tsv")
NX, NY, NF = 7, 6, 9
FIELD_FRAME = 4  # the frame whose per-vertex fields are recorded
FIELDS = ("STEDSpatial", "STEDTemporal", "AISTEDSpatial", "DMPDRoughness", "DMPDSpeed", "DMPDAngle")


def triangles(nx=NX, ny=NY):
    """A grid of nx x ny vertices, two triangles per square."""
    tris = []
    for j in range(ny - 1):
        for i in range(nx - 1):
            a = j * nx + i
            tris += [(a, a + 1, a + nx + 1), (a, a + nx + 1, a + nx)]
    return tris


def frames():
    """(original, reconstructed): lists of N_v x 3 arrays."""
    original, reconstructed = [], []
    for f in range(NF):
        t = 0.4 * f
        p = np.zeros((NX * NY, 3))
        for v in range(NX * NY):
            x, y = (v % NX) / (NX - 1), (v // NX) / (NY - 1)
            p[v] = (x + 0.05 * math.sin(2 * y + t), y, 0.3 * math.sin(3 * x - t) * math.cos(2 * y + 0.5 * t))
        if f > 0:
            p[0] = original[0][0]
        q = p.copy()
        for v in range(NX * NY):
            smooth = 0.01 * math.sin(5 * p[v, 0] + 0.7 * f)
            for k, weight in enumerate((0.3, 1.0, 0.6)):
                q[v, k] += 0.004 * math.sin(1.7 * v + 2.3 * k + 0.9 * f) + smooth * weight
        original.append(p)
        reconstructed.append(q)
    return original, reconstructed


def rows():
    """(name, value) pairs: every global metric, then the fields at FIELD_FRAME."""
    original, reconstructed = frames()
    values, fields, _ = reference_metrics.all_metrics(original, reconstructed, triangles())
    out = sorted(values.items())
    for name in FIELDS:
        out += [("%s[%d]" % (name, v), float(fields[name][v, FIELD_FRAME])) for v in range(NX * NY)]
    return out


def text():
    return "# metric\tvalue (make_distortion_reference.py)\n" + "".join("%s\t%r\n" % r for r in rows())


if __name__ == "__main__":
    with open(PATH, "w") as out:
        out.write(text())
