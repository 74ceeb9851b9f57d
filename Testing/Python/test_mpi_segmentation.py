"""The segmentation filter in a 2-process pvbatch on three spheres (one
still) whose series is split into two pieces that cut through the middle
sphere: each process's ObjectId and StaticObject are the serial filter's at
its points, the table is on the first process only."""
import json
import os
import re
import unittest

import numpy as np
import animgc_test
from animgc_tools import collection, series
from paraview import simple
from vtkmodules.util import numpy_support
from vtkmodules.vtkFiltersCore import vtkAppendPolyData, vtkTriangleFilter
from vtkmodules.vtkFiltersSources import vtkSphereSource

WORK = animgc_test.workdir()

SEGMENT = r'''
import json, sys
import numpy as np
from paraview import simple
from paraview.modules.vtkRemotingCore import vtkProcessModule
from vtkmodules.util import numpy_support
rank = vtkProcessModule.GetProcessModule().GetPartitionId()
reader = simple.OpenDataFile(sys.argv[1])
segmented = simple.AnimationSegmentation(Input=reader)
segmented.UpdatePipeline(reader.TimestepValues[2])
algorithm = segmented.GetClientSideObject()
data = algorithm.GetOutputDataObject(0)
print("RESULT " + json.dumps({"rank": rank, "rows": algorithm.GetOutputDataObject(1).GetNumberOfRows()}), flush=True)
np.savez("%s/segment-%d.npz" % (sys.argv[2], rank),
         ids=numpy_support.vtk_to_numpy(data.GetPointData().GetArray("vtkOriginalPointIds")),
         objects=numpy_support.vtk_to_numpy(data.GetPointData().GetArray("ObjectId")),
         still=numpy_support.vtk_to_numpy(data.GetPointData().GetArray("StaticObject")))
'''


def spheres(frames=5):
    """(time, polydata) of three spheres along x; the middle one still."""
    for f in range(frames):
        append = vtkAppendPolyData()
        for k in range(3):
            sphere = vtkSphereSource()
            sphere.SetThetaResolution(12)
            sphere.SetPhiResolution(8)
            sphere.SetCenter(3.0 * k, 0.0 if k == 1 else 0.2 * f * (k - 1), 0.0)
            append.AddInputConnection(sphere.GetOutputPort())
        triangles = vtkTriangleFilter()
        triangles.SetInputConnection(append.GetOutputPort())
        triangles.Update()
        frame = triangles.GetOutput()
        frame.GetPointData().Initialize()
        yield 0.5 * f, frame


class Segmentation(unittest.TestCase):
    def test_two_processes_find_the_serial_objects(self):
        whole = collection.write_series(os.path.join(WORK, "whole"), "spheres", spheres())
        pieces = collection.write_pieces(os.path.join(WORK, "pieces"), "spheres", spheres())
        reader = simple.OpenDataFile(whole)
        serial = series.fetch(simple.AnimationSegmentation(Input=reader), reader.TimestepValues[2])
        objects = numpy_support.vtk_to_numpy(serial.GetPointData().GetArray("ObjectId"))
        still = numpy_support.vtk_to_numpy(serial.GetPointData().GetArray("StaticObject"))
        self.assertEqual(sorted(set(objects)), [0, 1, 2])
        self.assertEqual(sorted(set(objects[still == 1])), [1])

        log = animgc_test.run_mpi(self, SEGMENT, pieces, WORK)
        rows = {r["rank"]: r["rows"] for r in (json.loads(m) for m in re.findall(r"RESULT (\{[^}]*\})", log))}
        self.assertEqual(rows, {0: 1, 1: 0}, log)
        seen = set()
        for rank in (0, 1):
            piece = np.load(os.path.join(WORK, "segment-%d.npz" % rank))
            self.assertLess(len(piece["ids"]), 0.7 * len(objects), "a piece, not the whole mesh")
            np.testing.assert_array_equal(piece["objects"], objects[piece["ids"]])
            np.testing.assert_array_equal(piece["still"], still[piece["ids"]])
            seen.update((rank, o) for o in piece["objects"])
        # The middle sphere is cut: both processes hold part of object 1.
        self.assertIn((0, 1), seen)
        self.assertIn((1, 1), seen)


if __name__ == "__main__":
    animgc_test.main()
