"""cow (204 frames, 2904 vertices) through SaveData and OpenDataFile, with
the KG error recomputed here from the two series."""
import glob
import os
import unittest

import numpy as np
import animgc_test
from animgc_tools import series
from paraview import simple
from vtkmodules.util import numpy_support

WORK = animgc_test.workdir()
COW = animgc_test.shared_data("cow", "cow.pvd")


class CowRoundTrip(unittest.TestCase):
    def test_round_trip(self):
        source = simple.PVDReader(FileName=COW)
        times = list(source.TimestepValues)
        agc = os.path.join(WORK, "cow.agc")
        simple.SaveData(agc, proxy=source, Method="PCA", EnergyThreshold=99.9)
        decoded = simple.OpenDataFile(agc)
        self.assertEqual(decoded.GetXMLName(), "AnimGCReader")
        self.assertEqual(len(times), 204)
        self.assertEqual(list(decoded.TimestepValues), times)

        first = series.fetch(source, times[0])
        offsets = numpy_support.vtk_to_numpy(first.GetPolys().GetOffsetsArray()).copy()
        cells = numpy_support.vtk_to_numpy(first.GetPolys().GetConnectivityArray()).copy()
        for t in (times[0], times[101], times[-1]):
            d = series.fetch(decoded, t)
            self.assertEqual(d.GetNumberOfPoints(), 2904)
            self.assertEqual(d.GetNumberOfCells(), 5804)
            np.testing.assert_array_equal(numpy_support.vtk_to_numpy(d.GetPolys().GetOffsetsArray()), offsets)
            np.testing.assert_array_equal(numpy_support.vtk_to_numpy(d.GetPolys().GetConnectivityArray()), cells)

        original = series.trajectories(source, times)
        reconstructed = series.trajectories(decoded, times)
        kg = series.kg_error(original, reconstructed)
        # PCA at 99.9 % energy and 12 bits: a few percent on cow.
        self.assertGreater(kg, 0.1)
        self.assertLess(kg, 6.0)

        size = os.path.getsize(agc)
        series_size = sum(os.path.getsize(p) for p in glob.glob(os.path.join(os.path.dirname(COW), "*.vtp")))
        self.assertGreater(series_size / size, 10.0, "at least 10x smaller than the .vtp series")

        filtered = simple.AnimationCompression(Input=source, Method="PCA", EnergyThreshold=99.9)
        field = series.fetch(filtered, times[7]).GetFieldData()
        self.assertAlmostEqual(field.GetArray("KGError").GetValue(0), kg, delta=1e-9 * kg)
        self.assertAlmostEqual(field.GetArray("BitsPerVertexFrame").GetValue(0), 8.0 * size / (2904 * 204),
                               delta=1e-12)
        print("cow: %d bytes, %.3f bpvf, KG %.4f %%, %.0fx smaller than the series" %
              (size, 8.0 * size / (2904 * 204), kg, series_size / size))

    def test_coder_order(self):
        """PreservePointOrder off: a smaller file whose points and triangles are
        a consistent renumbering of the input's, told by id arrays stored
        with it; the compression filter still reports in the input's order."""
        source = simple.PVDReader(FileName=COW)
        times = list(source.TimestepValues)
        ids = simple.GenerateIds(Input=source, PointIdsArrayName="PointIds", CellIdsArrayName="CellIds")
        kept, coder = os.path.join(WORK, "kept.agc"), os.path.join(WORK, "coder.agc")
        simple.SaveData(kept, proxy=ids, Method="PCA", EnergyThreshold=99.9)
        simple.SaveData(coder, proxy=ids, Method="PCA", EnergyThreshold=99.9, PreservePointOrder=0)
        # Without the id arrays (a permuted id array costs more than an
        # ordered one), the coder's order saves most of the connectivity.
        sizes = []
        for preserve in (1, 0):
            path = os.path.join(WORK, "plain%d.agc" % preserve)
            simple.SaveData(path, proxy=source, Method="PCA", EnergyThreshold=99.9, PreservePointOrder=preserve)
            sizes.append(os.path.getsize(path))
        self.assertLess(sizes[1], sizes[0] - 3000)

        first = series.fetch(source, times[0])
        original = numpy_support.vtk_to_numpy(first.GetPolys().GetConnectivityArray()).reshape(-1, 3)
        decoded = simple.OpenDataFile(coder)
        d = series.fetch(decoded, times[0])
        point_from = numpy_support.vtk_to_numpy(d.GetPointData().GetArray("PointIds"))
        cell_from = numpy_support.vtk_to_numpy(d.GetCellData().GetArray("CellIds"))
        np.testing.assert_array_equal(np.sort(point_from), np.arange(2904))
        self.assertFalse(np.array_equal(point_from, np.arange(2904)), "the coder's order differs")
        triangles = point_from[numpy_support.vtk_to_numpy(d.GetPolys().GetConnectivityArray()).reshape(-1, 3)]

        def canonical(t):
            r = int(np.argmin(t))
            return tuple(np.roll(t, -r))

        for c in range(len(triangles)):
            self.assertEqual(canonical(triangles[c]), canonical(original[cell_from[c]]), "cell %d" % c)
        # Same geometry coder on the same rows, renumbered: the same error.
        kg_kept = series.kg_error(series.trajectories(source, times), series.trajectories(simple.OpenDataFile(kept), times))
        b = series.trajectories(decoded, times)
        unscrambled = np.empty_like(b)
        unscrambled[point_from] = b
        kg_coder = series.kg_error(series.trajectories(source, times), unscrambled)
        self.assertAlmostEqual(kg_coder, kg_kept, delta=0.02 * kg_kept)

        filtered = simple.AnimationCompression(Input=source, Method="PCA", EnergyThreshold=99.9, PreservePointOrder=0)
        out = series.fetch(filtered, times[50])
        error = numpy_support.vtk_to_numpy(out.GetPointData().GetArray("ReconstructionError"))
        self.assertLessEqual(error.max(), out.GetFieldData().GetArray("MaxError").GetValue(0) * (1 + 1e-9))
        self.assertAlmostEqual(out.GetFieldData().GetArray("KGError").GetValue(0), kg_coder, delta=1e-6 * kg_coder)


if __name__ == "__main__":
    animgc_test.main()
