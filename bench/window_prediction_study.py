"""A study for issue 32, not the codec: what predicting a window from the
previous one could save. A proxy cost counts the values a trajectory PCA
codes (N_v coefficients and 3W basis values per component, 3W for the
mean) for the fewest components that meet a KG target, on unquantized
values:

- independent: every window its own PCA, each at the target over its own
  frames (what FramesPerWindow writes today);
- inherited: the previous window's coefficient columns are reused (the
  decoder has them); only their eigen-trajectories (least squares, 3W
  values per column) and the components of what is left are coded; at
  most --cap columns are carried (those of the most energy);
- inherited, running split: the same, each window's squared-error budget
  its share of the target over the frames seen so far, not its own;
- two passes, sketch L: a first pass over the windows keeps a Frequent
  Directions sketch (Liberty 2013) of the whole sequence's coefficient
  columns, N_v x 2L values at most; the second codes the fewest of the
  sketch's directions that meet the target over the whole sequence once,
  and each window only their eigen-trajectories (3W values per column).

Run:  build/bin/animgc-pvpython --no-mpi bench/window_prediction_study.py [cow horse-gallop ...]
Prints each variant's cost as a ratio to one block's.
"""
import argparse
import glob
import os

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

HERE = os.path.dirname(os.path.abspath(__file__))


def trajectories(folder):
    frames = []
    for name in sorted(glob.glob(os.path.join(folder, "*.vtp"))):
        reader = vtkXMLPolyDataReader()
        reader.SetFileName(name)
        reader.Update()
        frames.append(vtk_to_numpy(reader.GetOutput().GetPoints().GetData()).astype(np.float64))
    return np.concatenate(frames, axis=1)  # N_v x 3N_f


def spread(x):
    """KG's denominator: squared distances from each frame's centroid."""
    f = x.reshape(x.shape[0], -1, 3)
    return ((f - f.mean(axis=0)) ** 2).sum()


def fewest_components(residual, budget):
    u, s, _ = np.linalg.svd(residual, full_matrices=False)
    left = np.append((s ** 2)[::-1].cumsum()[::-1], 0.0)  # left[c]: the energy after c components
    c = int(np.argmax(left <= budget))
    return u[:, :c] * s[:c], left[c]


def windows(x, window):
    """Each window's first frame and its columns of x, in time order."""
    frames = x.shape[1] // 3
    for first in range(0, frames, window):
        yield first, x[:, 3 * first:3 * min(frames, first + window)]


def proxy_cost(x, window, kg, inherit=False, running=False, cap=64):
    points, frames = x.shape[0], x.shape[1] // 3
    cost, carried = 0, np.zeros((points, 0))
    for first, w in windows(x, window):
        centred = w - w.mean(axis=0)
        seen = x[:, :3 * min(frames, first + window)]
        budget = (kg / 100.0) ** 2 * (spread(seen) * w.shape[1] / seen.shape[1] if running else spread(w))
        k = carried.shape[1] if inherit else 0
        if k:
            fitted, *_ = np.linalg.lstsq(carried, centred, rcond=None)  # k x 3W
            centred = centred - carried @ fitted
        new, _ = fewest_components(centred, budget)
        cost += points * new.shape[1] + w.shape[1] * (k + new.shape[1] + 1)
        if inherit:
            energy = np.concatenate([(np.linalg.norm(carried, axis=0) * np.linalg.norm(fitted, axis=1)) ** 2 if k
                                     else np.zeros(0), np.linalg.norm(new, axis=0) ** 2])
            merged = np.hstack([carried, new])
            carried = merged[:, np.sort(np.argsort(-energy)[:cap])]
    return cost


def frequent_directions(x, window, ell):
    """The sketch's left singular vectors, N_v x at most ell, by descending
    sketch energy, from the centred windows seen one after the other."""
    sketch = np.zeros((x.shape[0], 0))
    for _, w in windows(x, window):
        sketch = np.hstack([sketch, w - w.mean(axis=0)])
        if sketch.shape[1] >= 2 * ell:
            u, s, _ = np.linalg.svd(sketch, full_matrices=False)
            shrunk = np.sqrt(np.maximum(s[:ell] ** 2 - s[ell] ** 2, 0.0))
            sketch = u[:, :ell] * shrunk
    u, s, _ = np.linalg.svd(sketch, full_matrices=False)
    return u[:, :min(ell, u.shape[1])]


def two_pass_cost(x, window, kg, ell):
    """The windowed file of one shared set of directions: N_v per column
    once, 3W per column and 3W for the mean per window; the fewest columns
    that meet the target over the whole sequence (the running split at
    the last window)."""
    basis = frequent_directions(x, window, ell)
    captured, total = np.zeros(basis.shape[1]), 0.0
    for _, w in windows(x, window):
        centred = w - w.mean(axis=0)
        captured += ((basis.T @ centred) ** 2).sum(axis=1)
        total += (centred ** 2).sum()
    left = total - np.append(0.0, np.cumsum(captured))  # left[c]: the energy after c columns
    budget = (kg / 100.0) ** 2 * spread(x)
    if not (left <= budget).any():
        return float("nan")  # the sketch holds too few directions for the target
    c = int(np.argmax(left <= budget))
    return x.shape[0] * c + x.shape[1] * (c + 1)


parser = argparse.ArgumentParser()
parser.add_argument("sequences", nargs="*", default=["cow", "chicken", "dance", "horse-gallop"])
parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
parser.add_argument("--windows", default="25,50,100")
parser.add_argument("--target-kg", type=float, default=0.5)
parser.add_argument("--cap", type=int, default=64)
parser.add_argument("--sketches", default="32,64,128", help="the two-pass variant's sketch sizes L")
args = parser.parse_args()
sketches = [int(ell) for ell in args.sketches.split(",")]
print("| sequence (one block's components) | W | independent | inherited | inherited, running split |" +
      "".join(" two passes, L = %d |" % ell for ell in sketches))
print("|---|---|---|---|---|" + "---|" * len(sketches))
for name in args.sequences:
    x = trajectories(os.path.join(args.data, name))
    one = proxy_cost(x, x.shape[1] // 3, args.target_kg)
    components = (one - x.shape[1]) // (x.shape[0] + x.shape[1])  # one = N_v c + 3N_f (c + 1)
    for window in (int(w) for w in args.windows.split(",")):
        if window >= x.shape[1] // 3:
            continue
        ratios = [proxy_cost(x, window, args.target_kg, inherit, running, args.cap) / one
                  for inherit, running in ((False, False), (True, False), (True, True))]
        ratios += [two_pass_cost(x, window, args.target_kg, ell) / one for ell in sketches]
        print(("| %s | %d |" + " %.3fx |" * len(ratios)) % (("%s (%d)" % (name, components), window) + tuple(ratios)), flush=True)
