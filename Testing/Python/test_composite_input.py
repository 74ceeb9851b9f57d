"""A vtkMultiBlockDataSet (what the legacy Exodus and EnSight readers give):
its blocks are compressed as one mesh, and the file reads back as the same
multiblock, each block with its own points and cells; the compression
filter shows the one mesh, each block numbered by BlockIndex."""
import os
import unittest

import numpy as np
import animgc_test
from animgc_tools import series, trees
from paraview import simple
from vtkmodules.util import numpy_support

WORK = animgc_test.workdir()
COW = animgc_test.shared_data("cow", "cow.pvd")


class CompositeInput(unittest.TestCase):
    def test_blocks_come_back_as_the_multiblock(self):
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
            decoded.UpdatePipeline(t)
            tree = decoded.GetClientSideObject().GetOutputDataObject(0)
            self.assertEqual(tree.GetClassName(), "vtkMultiBlockDataSet")
            blocks = [leaf for _, leaf in trees.leaves(tree)]
            self.assertEqual([b.GetClassName() for b in blocks], ["vtkPolyData", "vtkPolyData"])
            original = series.points(series.fetch(cow, t))
            cow_triangles = numpy_support.vtk_to_numpy(series.fetch(cow, t).GetPolys().GetConnectivityArray())
            scale = np.linalg.norm(original.max(axis=0) - original.min(axis=0))
            for block, expected in zip(blocks, (original, original + [3.0, 0.0, 0.0])):
                self.assertEqual(block.GetNumberOfPoints(), 2904)
                self.assertEqual(block.GetNumberOfCells(), 5804)
                self.assertIsNone(block.GetPointData().GetArray("BlockIndex"))
                # Each block's triangles are the cow's, numbered from its own first point.
                np.testing.assert_array_equal(
                    numpy_support.vtk_to_numpy(block.GetPolys().GetConnectivityArray()), cow_triangles)
                # Each block decoded in its place: errors far below the 3.0 shift.
                points = trees.points(block)
                self.assertLess(np.abs(points - expected).max(), 0.05 * scale)
                self.assertLess(series.kg_error(expected, points), 2.0)
        # The filter takes the same input and gives the appended mesh.
        filtered = series.fetch(simple.AnimationCompression(Input=group, Method="PCA"), times[4])
        self.assertEqual(filtered.GetClassName(), "vtkPolyData")
        self.assertEqual(filtered.GetNumberOfPoints(), 2 * 2904)
        self.assertIsNotNone(filtered.GetPointData().GetArray("ReconstructionError"))
        block = numpy_support.vtk_to_numpy(filtered.GetPointData().GetArray("BlockIndex"))
        np.testing.assert_array_equal(block, np.repeat([0, 1], 2904))
        cell_block = numpy_support.vtk_to_numpy(filtered.GetCellData().GetArray("BlockIndex"))
        np.testing.assert_array_equal(cell_block, np.repeat([0, 1], 5804))


if __name__ == "__main__":
    animgc_test.main()
