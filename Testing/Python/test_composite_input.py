"""A vtkMultiBlockDataSet (what Exodus readers give): its blocks are
compressed as one mesh, each block an object numbered by BlockIndex."""
import os
import unittest

import numpy as np
import animgc_test
from animgc_tools import series
from paraview import simple
from vtkmodules.util import numpy_support

WORK = animgc_test.workdir()
COW = animgc_test.shared_data("cow", "cow.pvd")


class CompositeInput(unittest.TestCase):
    def test_blocks_become_objects_of_one_mesh(self):
        cow = simple.ExtractTimeSteps(Input=simple.PVDReader(FileName=COW), TimeStepIndices=list(range(0, 60, 3)))
        moved = simple.Transform(Input=cow)
        moved.Transform.Translate = [3.0, 0.0, 0.0]
        group = simple.GroupDatasets(Input=[cow, moved])
        times = list(cow.TimestepValues)
        agc = os.path.join(WORK, "group.agc")
        simple.SaveData(agc, proxy=group, Method="OPCA", EnergyThreshold=99.99)
        decoded = simple.OpenDataFile(agc)
        self.assertEqual(list(decoded.TimestepValues), times)
        for t in (times[0], times[-1]):
            flat = series.fetch(decoded, t)
            self.assertEqual(flat.GetNumberOfPoints(), 2 * 2904)
            self.assertEqual(flat.GetNumberOfCells(), 2 * 5804)
            block = numpy_support.vtk_to_numpy(flat.GetPointData().GetArray("BlockIndex"))
            np.testing.assert_array_equal(block, np.repeat([0, 1], 2904))
            cell_block = numpy_support.vtk_to_numpy(flat.GetCellData().GetArray("BlockIndex"))
            np.testing.assert_array_equal(cell_block, np.repeat([0, 1], 5804))
            # The second block's triangles are the first's, 2904 points on.
            tris = numpy_support.vtk_to_numpy(flat.GetPolys().GetConnectivityArray()).reshape(-1, 3)
            np.testing.assert_array_equal(tris[5804:], tris[:5804] + 2904)
            original = series.points(series.fetch(cow, t))
            points = series.points(flat)
            scale = np.linalg.norm(original.max(axis=0) - original.min(axis=0))
            # Each block decoded in its place: errors far below the 3.0 shift.
            for part, expected in ((points[:2904], original), (points[2904:], original + [3.0, 0.0, 0.0])):
                self.assertLess(np.abs(part - expected).max(), 0.05 * scale)
                self.assertLess(series.kg_error(expected, part), 2.0)
        # The filter takes the same input and gives the appended mesh.
        filtered = series.fetch(simple.AnimationCompression(Input=group, Method="PCA"), times[4])
        self.assertEqual(filtered.GetClassName(), "vtkPolyData")
        self.assertEqual(filtered.GetNumberOfPoints(), 2 * 2904)
        self.assertIsNotNone(filtered.GetPointData().GetArray("ReconstructionError"))


if __name__ == "__main__":
    animgc_test.main()
