"""How much of a remeshed series' step a prediction from the previous step
could match (issue 31, item 3): the share of each step's points at the
coordinates of one of the previous step's points, and of its cells with
the centre of one of the previous step's cells.

Run:  $(bash scripts/venv.sh writers) bench/shared_between_blocks.py [GLOB]
(default: the UCD series bench/run_arrays.py --solver ucd writes)
"""
import glob
import os
import sys

import meshio
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def keys(xyz):
    return {tuple(p) for p in np.round(xyz, 12).tolist()}


def main():
    pattern = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "bench-data", "solver", "ucd", "UCD_*.inp")
    files = sorted(glob.glob(pattern))
    if len(files) < 2:
        sys.exit("fewer than two steps match %s" % pattern)
    previous = None
    points, cells = [], []
    for path in files:
        mesh = meshio.read(path, file_format="avsucd" if path.endswith(".inp") else None)
        centres = mesh.points[mesh.cells[0].data].mean(axis=1)
        if previous is not None:
            old_points, old_centres = previous
            points.append(np.mean([p in old_points for p in keys(mesh.points)]))
            cells.append(np.mean([c in old_centres for c in keys(centres)]))
        previous = (keys(mesh.points), keys(centres))
    print("%d steps; points shared with the previous step: %.3f-%.3f; cells: %.3f-%.3f"
          % (len(files), min(points), max(points), min(cells), max(cells)))


main()
