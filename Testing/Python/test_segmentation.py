"""Animation Segmentation on a block-isomorphic sequence built from cow and
dance (animgc_tools.blocks), and on chicken's 41 connected components. The
expected components come from VTK's own connectivity filter."""
import unittest

import numpy as np
import animgc_test
from animgc_tools import blocks, series
from paraview import servermanager, simple
from vtkmodules.util import numpy_support
from vtkmodules.vtkFiltersCore import vtkPolyDataConnectivityFilter

WORK = animgc_test.workdir()
DATA = animgc_test.shared_data()


def component_sizes(poly):
    """Point counts of the connected components, by VTK's filter."""
    f = vtkPolyDataConnectivityFilter()
    f.SetInputData(poly)
    f.SetExtractionModeToAllRegions()
    f.ColorRegionsOn()
    f.Update()
    regions = numpy_support.vtk_to_numpy(f.GetOutput().GetPointData().GetArray("RegionId"))
    return list(np.bincount(regions))


def point_array(data, name):
    return numpy_support.vtk_to_numpy(data.GetPointData().GetArray(name))


class Segmentation(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.path, cls.layouts = blocks.cow_dance(DATA, WORK)

    def test_block_isomorphic_round_trip(self):
        """Every frame comes back with its block's points, exact connectivity
        and its geometry close; the file is a fraction of the series."""
        import os
        reader = simple.PVDReader(FileName=self.path)
        times = list(reader.TimestepValues)
        for method in ("PCA", "OPCA", "M-OPCA", "G-PCA"):
            agc = os.path.join(WORK, "cow-dance-%s.agc" % method)
            simple.SaveData(agc, proxy=reader, Method=method, EnergyThreshold=99.99)
            decoded = simple.OpenDataFile(agc)
            self.assertEqual(list(decoded.TimestepValues), times)
            squared = spread = 0.0
            for f, t in enumerate(times):
                original, back = series.fetch(reader, t), series.fetch(decoded, t)
                self.assertEqual(back.GetNumberOfPoints(), sum(n for _, _, n in self.layouts[f]), "frame %d" % f)
                for name in ("GetOffsetsArray", "GetConnectivityArray"):
                    np.testing.assert_array_equal(numpy_support.vtk_to_numpy(getattr(back.GetPolys(), name)()),
                                                  numpy_support.vtk_to_numpy(getattr(original.GetPolys(), name)()))
                a, r = series.points(original), series.points(back)
                squared += ((a - r) ** 2).sum()
                spread += ((a - a.mean(axis=0)) ** 2).sum()
            kg = 100.0 * np.sqrt(squared / spread)
            # G-PCA, the thesis's baseline, pads blocks and is the worst.
            self.assertLess(kg, 3.0 if method == "G-PCA" else 1.0)
            series_bytes = sum(os.path.getsize(os.path.join(WORK, n)) for n in os.listdir(WORK) if n.endswith(".vtp"))
            self.assertLess(os.path.getsize(agc) * 5, series_bytes)
            print("cow-dance %s: %d frames, %d bytes (series %d), KG %.4f %%" % (
                method, len(times), os.path.getsize(agc), series_bytes, kg))

    def test_blocks_objects_tracking_static(self):
        path, layouts = self.path, self.layouts
        reader = simple.PVDReader(FileName=path)
        times = list(reader.TimestepValues)
        segmentation = simple.AnimationSegmentation(Input=reader)
        first = series.fetch(reader, times[0])
        cow_parts = len(component_sizes(blocks.compose([(series.points(first)[:2904],
                                                         numpy_support.vtk_to_numpy(first.GetPolys().GetConnectivityArray()).reshape(-1, 3)[:5804])])))
        dance = series.fetch(reader, times[9])
        dance_parts = len(component_sizes(dance)) - cow_parts  # dance + still cow
        parts = {"cow": cow_parts, "still": cow_parts, "dance": dance_parts}

        segmentation.UpdatePipeline(times[0])
        table = servermanager.Fetch(segmentation, idx=1)
        column = lambda name: list(numpy_support.vtk_to_numpy(table.GetColumnByName(name)))
        self.assertEqual(column("FirstTimeIndex"), [0, 4, 8, 11])
        self.assertEqual(column("LastTimeIndex"), [3, 7, 10, 13])
        expected_points = [sum(n for _, _, n in layouts[f]) for f in (0, 4, 8, 11)]
        self.assertEqual(column("NumberOfPoints"), expected_points)
        self.assertEqual(column("NumberOfObjects"), [sum(parts[o] for o, _, _ in layouts[f]) for f in (0, 4, 8, 11)])

        seen = {}
        for f, t in enumerate(times):
            out = series.fetch(segmentation, t)
            block = out.GetFieldData().GetArray("BlockId").GetValue(0)
            self.assertEqual(block, [0, 4, 8, 11].index(max(b for b in (0, 4, 8, 11) if b <= f)))
            unique = point_array(out, "UniqueObjectId")
            still = point_array(out, "StaticObject")
            for name, start, count in layouts[f]:
                ids = frozenset(unique[start:start + count].tolist())
                self.assertEqual(len(ids), parts[name], "%s at frame %d" % (name, f))
                # Tracked: the same ids wherever the object is, none shared.
                self.assertEqual(seen.setdefault(name, ids), ids, "%s at frame %d" % (name, f))
                self.assertTrue(np.all(still[start:start + count] == (1 if name == "still" else 0)), name)
        self.assertEqual(len(seen["cow"] | seen["dance"] | seen["still"]),
                         len(seen["cow"]) + len(seen["dance"]) + len(seen["still"]))

    def test_chicken_components_and_merging(self):
        chicken = simple.PVDReader(FileName=animgc_test.shared_data("chicken", "chicken.pvd"))
        times = list(chicken.TimestepValues)[:3]
        few = simple.ExtractTimeSteps(Input=chicken, TimeStepIndices=[0, 1, 2])
        sizes = component_sizes(series.fetch(chicken, times[0]))
        self.assertEqual(len(sizes), 41)
        threshold = 50
        for minimum, expected in ((0, 41), (threshold, sum(1 for s in sizes if s >= threshold))):
            segmentation = simple.AnimationSegmentation(Input=few, MinimumObjectPoints=minimum)
            out = series.fetch(segmentation, times[1])
            objects = point_array(out, "ObjectId")
            self.assertEqual(len(set(objects.tolist())), expected, "MinimumObjectPoints %d" % minimum)
            counts = np.bincount(objects)
            if minimum:
                self.assertLess(expected, 41)
                self.assertTrue(np.all(counts >= threshold))


if __name__ == "__main__":
    animgc_test.main()
