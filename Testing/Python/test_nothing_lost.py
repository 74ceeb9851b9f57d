"""Nothing lost: an unstructured grid carrying point, cell and field arrays
of every VTK numeric type (with components and component names), string
arrays and changing and constant values, through SaveData and
OpenDataFile with ArrayErrorBound 0. Every array comes back with its type,
components, names and exact bits; the connectivity and the time values too.
(Float arrays under the default bound: test_array_bounds.)"""
import os
import unittest

import numpy as np
import animgc_test
from paraview import servermanager, simple
from vtkmodules import vtkCommonCore
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkDataArray, vtkPoints, vtkStringArray
from vtkmodules.vtkCommonDataModel import VTK_HEXAHEDRON, VTK_TETRA, VTK_TRIANGLE, vtkUnstructuredGrid

WORK = animgc_test.workdir()
TYPES = ["char", "signed_char", "unsigned_char", "short", "unsigned_short", "int", "unsigned_int", "long",
         "unsigned_long", "long_long", "unsigned_long_long", "float", "double", "id_type"]
CELLS = [(VTK_TETRA, [0, 1, 2, 4]), (VTK_HEXAHEDRON, [0, 1, 3, 2, 4, 5, 7, 6]), (VTK_TRIANGLE, [4, 5, 8])]
TIMES = [0.0, 0.25, 1.5, 1.75, 4.0]
POINTS = 9


def typed_array(kind, tuples, components, frame, seed):
    array = vtkDataArray.CreateDataArray(getattr(vtkCommonCore, "VTK_" + kind.upper()))
    array.SetNumberOfComponents(components)
    array.SetNumberOfTuples(tuples)
    values = numpy_support.vtk_to_numpy(array)
    rng = np.random.default_rng(seed + 100 * frame)
    if values.dtype.kind == "f":
        values[...] = rng.normal(size=values.shape) * 1e3  # arbitrary bits, not round numbers
    else:
        info = np.iinfo(values.dtype)
        values[...] = rng.integers(info.min, info.max, size=values.shape, dtype=values.dtype, endpoint=True)
    return array


def frame(f):
    grid = vtkUnstructuredGrid()
    points = vtkPoints()
    points.SetDataTypeToFloat()
    for i in range(POINTS):
        points.InsertNextPoint(i % 3 + 0.1 * np.sin(f + i), (i // 3) % 3, 0.2 * f * (i % 2))
    grid.SetPoints(points)
    for cell_type, ids in CELLS:
        grid.InsertNextCell(cell_type, len(ids), ids)
    for n, kind in enumerate(TYPES):
        components = 1 + n % 3
        changing = n % 2  # odd arrays change per frame, even ones are constant
        p = typed_array(kind, POINTS, components, f * changing, n)
        p.SetName("point_" + kind)
        if components > 1:
            for c in range(components):
                p.SetComponentName(c, "%s_%d" % (kind, c))
        grid.GetPointData().AddArray(p)
        c = typed_array(kind, len(CELLS), components, f * changing, 50 + n)
        c.SetName("cell_" + kind)
        grid.GetCellData().AddArray(c)
        d = typed_array(kind, 2, 1, f, 90 + n)
        d.SetName("field_" + kind)
        grid.GetFieldData().AddArray(d)
    label = vtkStringArray()
    label.SetName("label")
    for s in ("frame", str(f), "é ü ∆"):
        label.InsertNextValue(s)
    grid.GetFieldData().AddArray(label)
    names = vtkStringArray()
    names.SetName("cell_names")
    for s in ("tet", "hex", "tri"):
        names.InsertNextValue(s)
    grid.GetCellData().AddArray(names)
    return grid


class NothingLost(unittest.TestCase):
    def test_every_array_type_and_cell_comes_back_exactly(self):
        pvd = animgc_test.write_collection(WORK, "rich", [frame(f) for f in range(len(TIMES))], TIMES)
        source = simple.OpenDataFile(pvd)
        agc = os.path.join(WORK, "rich.agc")
        simple.SaveData(agc, proxy=source, Method="PCA", ArrayErrorBound=0)  # exact; bounds: test_array_bounds
        decoded = simple.OpenDataFile(agc)
        self.assertEqual(list(decoded.TimestepValues), TIMES)
        for t in TIMES:
            source.UpdatePipeline(t)
            decoded.UpdatePipeline(t)
            a, b = servermanager.Fetch(source), servermanager.Fetch(decoded)
            animgc_test.assert_same_grid(self, a, b, CELLS)
            want, got = animgc_test.dataset_arrays(a), animgc_test.dataset_arrays(b)
            # The reader may add arrays (none here); every input array must be back, exactly.
            self.assertGreaterEqual(len(want), 3 * len(TYPES) + 2)
            for key, value in want.items():
                self.assertIn(key, got, "%s at t=%g" % (key, t))
                self.assertEqual(got[key], value, "%s at t=%g" % (key, t))


if __name__ == "__main__":
    animgc_test.main()
