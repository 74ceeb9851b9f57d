"""Block-isomorphic multi-object sequences built from the reference data,
the way the thesis builds its Table 4.2 sequences from single-object ones.

The default recipe (``COW_DANCE``), 14 frames, each object at the frame of
its own sequence with the same index:

====== ==================================== ====================================
frames objects                              what it exercises
====== ==================================== ====================================
0-3    cow, still cow                       two objects of the same shape
4-7    cow, dance, still cow                an object enters
8-10   dance, still cow                     an object leaves
11-13  cow, still cow                       it comes back (same UniqueObjectId)
====== ==================================== ====================================

"still cow" is cow's first frame moved up by twice cow's height, in every
frame (a static object); dance stands to the right of cow.
"""
import os

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

from . import series

def cow_dance_schedule(lengths=(4, 4, 3, 3)):
    """The recipe's blocks with the given numbers of frames."""
    objects = [("cow", "still"), ("cow", "dance", "still"), ("dance", "still"), ("cow", "still")]
    starts = [sum(lengths[:b]) for b in range(len(lengths))]
    return [(range(s, s + n), o) for s, n, o in zip(starts, lengths, objects)]


COW_DANCE = cow_dance_schedule()


def load_frames(data, name, count):
    """Points (list of N x 3 arrays) and triangles (T x 3) of a reference sequence's first frames."""
    from paraview import simple

    source = simple.PVDReader(FileName=os.path.join(data, name, name + ".pvd"))
    times = list(source.TimestepValues)[:count]
    first = series.fetch(source, times[0])
    triangles = numpy_support.vtk_to_numpy(first.GetPolys().GetConnectivityArray()).reshape(-1, 3).copy()
    return [series.points(series.fetch(source, t)) for t in times], triangles


def compose(parts):
    """A polydata of (points, triangles) parts, appended in order."""
    points = np.vstack([p for p, _ in parts])
    offsets = np.cumsum([0] + [len(p) for p, _ in parts[:-1]])
    triangles = np.vstack([t + o for (_, t), o in zip(parts, offsets)]).astype(np.int64)
    poly = vtkPolyData()
    vtk_points = vtkPoints()
    vtk_points.SetData(numpy_support.numpy_to_vtk(np.ascontiguousarray(points), deep=1))
    poly.SetPoints(vtk_points)
    cells = vtkCellArray()
    cells.SetData(numpy_support.numpy_to_vtkIdTypeArray(np.arange(0, 3 * len(triangles) + 1, 3, dtype=np.int64), deep=1),
                  numpy_support.numpy_to_vtkIdTypeArray(triangles.ravel(), deep=1))
    poly.SetPolys(cells)
    return poly


def write_pvd(work, name, datasets, times):
    """Writes datasets as a .pvd series of binary .vtp files; returns the .pvd path."""
    entries = []
    for f, data in enumerate(datasets):
        fname = "%s_%03d.vtp" % (name, f)
        writer = vtkXMLPolyDataWriter()
        writer.SetFileName(os.path.join(work, fname))
        writer.SetInputData(data)
        writer.SetDataModeToBinary()
        writer.Write()
        entries.append('<DataSet timestep="%r" file="%s"/>' % (times[f], fname))
    path = os.path.join(work, name + ".pvd")
    with open(path, "w") as out:
        out.write('<VTKFile type="Collection"><Collection>%s</Collection></VTKFile>' % "".join(entries))
    return path


def cow_dance(data, work, schedule=COW_DANCE):
    """Writes the recipe as cow-dance.pvd in work. Returns the path and, per
    frame, the layout: a list of (object name, first point, point count)."""
    frames = 1 + max(f for block, _ in schedule for f in block)
    cow, cow_triangles = load_frames(data, "cow", frames)
    dance, dance_triangles = load_frames(data, "dance", frames)
    low, high = cow[0].min(axis=0), cow[0].max(axis=0)
    dance_shift = np.array([high[0] - dance[0][:, 0].min() + 0.5 * (high[0] - low[0]), 0.0, 0.0])
    still = cow[0] + np.array([0.0, 2.0 * (high[1] - low[1]), 0.0])
    datasets, layouts = [], []
    for block, names in schedule:
        for f in block:
            parts = {"cow": (cow[f], cow_triangles), "dance": (dance[f] + dance_shift, dance_triangles),
                     "still": (still, cow_triangles)}
            chosen = [parts[n] for n in names]
            datasets.append(compose(chosen))
            starts = np.cumsum([0] + [len(p) for p, _ in chosen[:-1]])
            layouts.append([(n, int(s), len(p)) for n, s, (p, _) in zip(names, starts, chosen)])
    path = write_pvd(work, "cow-dance", datasets, [0.1 * f for f in range(frames)])
    return path, layouts
