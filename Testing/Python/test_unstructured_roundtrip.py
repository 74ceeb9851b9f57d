"""A vtkUnstructuredGrid series of mixed cells (tetrahedra, hexahedra,
wedges, pyramids, quads, lines, vertices) written in appended mode, through
SaveData and OpenDataFile."""
import os
import unittest

import numpy as np
import animgc_test
from animgc_tools import series
from paraview import simple
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkPoints, vtkDoubleArray, vtkIdTypeArray, vtkUnsignedShortArray
from vtkmodules.vtkCommonDataModel import (VTK_HEXAHEDRON, VTK_LINE, VTK_PYRAMID, VTK_QUAD, VTK_TETRA,
                                           VTK_VERTEX, VTK_WEDGE, vtkUnstructuredGrid)

WORK = animgc_test.workdir()
CELLS = [(VTK_TETRA, [0, 1, 2, 4]), (VTK_HEXAHEDRON, [0, 1, 3, 2, 4, 5, 7, 6]), (VTK_WEDGE, [4, 5, 6, 8, 9, 10]),
         (VTK_PYRAMID, [4, 5, 7, 6, 11]), (VTK_QUAD, [8, 9, 11, 10]), (VTK_LINE, [0, 11]), (VTK_VERTEX, [3])]


def frame(f):
    grid = vtkUnstructuredGrid()
    points = vtkPoints()
    points.SetDataTypeToDouble()
    rng = np.random.default_rng(3)
    base = rng.uniform(-1, 1, size=(12, 3))
    for p in base:
        points.InsertNextPoint(p[0] * (1 + 0.1 * np.sin(0.3 * f)), p[1] + 0.05 * f, p[2])
    grid.SetPoints(points)
    for cell_type, ids in CELLS:
        grid.InsertNextCell(cell_type, len(ids), ids)
    pressure = vtkDoubleArray()
    pressure.SetName("Pressure")
    for i in range(12):
        pressure.InsertNextValue(np.sin(i + 0.5 * f))
    grid.GetPointData().AddArray(pressure)
    material = vtkUnsignedShortArray()
    material.SetName("Material")
    for c in range(len(CELLS)):
        material.InsertNextValue(c * 3)
    grid.GetCellData().AddArray(material)
    ids = vtkIdTypeArray()
    ids.SetName("GlobalIds")
    for i in range(12):
        ids.InsertNextValue(1000 + i)
    grid.GetPointData().SetGlobalIds(ids)
    return grid


class UnstructuredRoundTrip(unittest.TestCase):
    def test_cells_types_and_arrays_survive(self):
        pvd = animgc_test.write_collection(WORK, "grid", [frame(f) for f in range(6)], [2 * f for f in range(6)],
                                           mode="appended")
        source = simple.OpenDataFile(pvd)
        agc = os.path.join(WORK, "grid.agc")
        simple.SaveData(agc, proxy=source, QuantizationBits=16, ArrayErrorBound=0)  # arrays exact
        decoded = simple.OpenDataFile(agc)
        self.assertEqual(list(decoded.TimestepValues), [0, 2, 4, 6, 8, 10])
        for t in (0, 6, 10):
            a = series.fetch(source, t)
            b = series.fetch(decoded, t)
            animgc_test.assert_same_grid(self, a, b, CELLS)
            for name in ("Pressure", "GlobalIds"):
                x = a.GetPointData().GetArray(name)
                y = b.GetPointData().GetArray(name)
                self.assertEqual(x.GetDataType(), y.GetDataType(), name)
                np.testing.assert_array_equal(numpy_support.vtk_to_numpy(x), numpy_support.vtk_to_numpy(y))
            self.assertEqual(b.GetPointData().GetGlobalIds().GetName(), "GlobalIds")
            m = b.GetCellData().GetArray("Material")
            self.assertEqual(m.GetDataType(), a.GetCellData().GetArray("Material").GetDataType())
            np.testing.assert_array_equal(numpy_support.vtk_to_numpy(m), np.arange(7) * 3)
            np.testing.assert_allclose(series.points(b), series.points(a), atol=1e-3)


if __name__ == "__main__":
    animgc_test.main()
