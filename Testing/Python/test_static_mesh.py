"""A static mesh with time-varying fields (a solver's fixed mesh: MOOSE's
Exodus, FEniCS's XDMF, a diffusion run's series), through SaveData and
OpenDataFile with every method that codes PCA coefficients: the points come
back bit for bit in every frame, the geometry costs at most one frame's raw
coordinates, the field stays within its bound, and the writer's KG errors
are 0, not inf (issue 30's regression: the points moved by up to 5.6e-4)."""
import math
import os
import unittest

import numpy as np
import animgc_test
from paraview import servermanager, simple
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkFloatArray, vtkPoints
from vtkmodules.vtkCommonDataModel import VTK_QUAD, vtkUnstructuredGrid

WORK = animgc_test.workdir()
NX, NY, FRAMES = 12, 9, 8
BOUND = 1e-4  # ArrayErrorBound: a fraction of the field's range


def frame(f):
    grid = vtkUnstructuredGrid()
    points = vtkPoints()
    points.SetDataTypeToFloat()
    for j in range(NY):
        for i in range(NX):
            points.InsertNextPoint(0.37 * i, 0.41 * j + 0.01 * math.sin(i), 0.05 * math.cos(0.7 * i + j))
    grid.SetPoints(points)
    for j in range(NY - 1):
        for i in range(NX - 1):
            a = j * NX + i
            grid.InsertNextCell(VTK_QUAD, 4, [a, a + 1, a + NX + 1, a + NX])
    temperature = vtkFloatArray()
    temperature.SetName("Temperature")
    temperature.SetNumberOfTuples(NX * NY)
    for p in range(NX * NY):
        temperature.SetValue(p, 300.0 + 20.0 * math.exp(-0.1 * f) * math.sin(0.3 * p))
    grid.GetPointData().AddArray(temperature)
    return grid


class StaticMesh(unittest.TestCase):
    def test_points_come_back_bit_for_bit(self):
        times = [0.5 * f for f in range(FRAMES)]
        pvd = animgc_test.write_collection(WORK, "static", [frame(f) for f in range(FRAMES)], times)
        source = simple.OpenDataFile(pvd)
        for method in ("PCA", "S-CPCA", "OPCA"):
            agc = os.path.join(WORK, "static-%s.agc" % method)
            writer = simple.CreateWriter(agc, source, Method=method, ArrayErrorBound=BOUND)
            writer.UpdatePipeline()
            writer.UpdatePropertyInformation()
            self.assertEqual(writer.GetPropertyValue("AchievedKGError"), 0.0, method)
            self.assertEqual(writer.GetPropertyValue("AchievedKGErrorTemporalMean"), 0.0, method)
            geometry_bits = writer.GetPropertyValue("AchievedGeometryBitsPerVertexFrame")
            self.assertLessEqual(geometry_bits, (3 * 32 + 1.0) / FRAMES, method)  # one frame's float32, and framing
            simple.Delete(writer)
            decoded = simple.OpenDataFile(agc)
            for t in times:
                source.UpdatePipeline(t)
                decoded.UpdatePipeline(t)
                a, b = servermanager.Fetch(source), servermanager.Fetch(decoded)
                pa = numpy_support.vtk_to_numpy(a.GetPoints().GetData())
                pb = numpy_support.vtk_to_numpy(b.GetPoints().GetData())
                self.assertEqual(pb.dtype, pa.dtype)
                self.assertTrue(np.array_equal(pa, pb), "%s at t=%g" % (method, t))
                ta = numpy_support.vtk_to_numpy(a.GetPointData().GetArray("Temperature"))
                tb = numpy_support.vtk_to_numpy(b.GetPointData().GetArray("Temperature"))
                self.assertLessEqual(float(np.max(np.abs(ta.astype(float) - tb))), BOUND * 40.0 * 1.0001)
            simple.Delete(decoded)


if __name__ == "__main__":
    animgc_test.main()
