"""The embedded sample: a small, generated, deforming mesh sequence.

A UV sphere that breathes and bends over time, with the kinds of data a
simulation carries: a per-frame point scalar, a constant cell label and a
field string. Frames are written as a .pvd series of .vtp files
in VTK's default appended mode (the mode Debian's expat breaks; see
docs/PLATFORM.md).
"""
import math

import numpy as np
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkStringArray
from vtkmodules.vtkFiltersSources import vtkSphereSource

from animgc_tools import collection


def sphere_frames(frames=48, resolution=40):
    """Yields (time, vtkPolyData) pairs of the deforming sphere."""
    source = vtkSphereSource()
    source.SetThetaResolution(resolution)
    source.SetPhiResolution(resolution)
    source.SetRadius(1.0)
    source.Update()
    base = source.GetOutput()
    rest = numpy_support.vtk_to_numpy(base.GetPoints().GetData()).astype(np.float64)
    cells = base.GetNumberOfCells()
    region = np.arange(cells, dtype=np.int32) % 7
    for f in range(frames):
        t = f / (frames - 1)
        phase = 2.0 * math.pi * t
        x, y, z = rest[:, 0], rest[:, 1], rest[:, 2]
        breathe = 1.0 + 0.15 * math.sin(phase) * np.cos(3.0 * z)
        bend = 0.3 * math.sin(phase) * z * z
        points = np.column_stack((x * breathe + bend, y * breathe, z * (1.0 + 0.1 * math.cos(phase))))
        out = type(base)()
        out.DeepCopy(base)
        out.GetPointData().Initialize()
        out.GetPoints().SetData(numpy_support.numpy_to_vtk(points.astype(np.float32), deep=1))
        wrapped = dsa.WrapDataObject(out)
        temperature = (20.0 + 5.0 * np.sin(3.0 * x + phase) * np.cos(2.0 * y)).astype(np.float32)
        wrapped.PointData.append(temperature, "Temperature")
        out.GetPointData().SetActiveScalars("Temperature")
        wrapped.CellData.append(region, "Region")
        label = vtkStringArray()
        label.SetName("Label")
        label.InsertNextValue("AnimGC sample")
        out.GetFieldData().AddArray(label)
        yield 0.1 * f, out


def write_sample(directory, frames=48, resolution=40):
    """Writes sample.pvd and its frames into directory; returns the .pvd path."""
    return collection.write_series(directory, "sample", sphere_frames(frames, resolution), mode="appended")


if __name__ == "__main__":
    import sys

    print(write_sample(sys.argv[1] if len(sys.argv) > 1 else "sample"))
