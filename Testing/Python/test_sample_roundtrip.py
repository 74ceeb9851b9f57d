"""The generated sample (appended-mode .vtp, as ParaView's Save Data writes)
through SaveData and OpenDataFile: every array, type, time and cell back."""
import os
import unittest

import numpy as np
import animgc_test
from animgc_tools import sample, series
from paraview import simple
from vtkmodules.util import numpy_support

WORK = animgc_test.workdir()
PVD = sample.write_sample(os.path.join(WORK, "sample"), frames=12, resolution=24)


def connectivity(dataset):
    polys = dataset.GetPolys()
    return (numpy_support.vtk_to_numpy(polys.GetOffsetsArray()).copy(),
            numpy_support.vtk_to_numpy(polys.GetConnectivityArray()).copy())


class SampleRoundTrip(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.original = simple.OpenDataFile(PVD)
        cls.times = list(cls.original.TimestepValues)
        cls.agc = os.path.join(WORK, "sample.agc")
        simple.SaveData(cls.agc, proxy=cls.original, Method="S-CPCA", EnergyThreshold=99.99, QuantizationBits=12)
        cls.decoded = simple.OpenDataFile(cls.agc)

    def test_appended_mode_input_is_read(self):
        # The expat workaround: the appended-mode frames have points.
        self.assertEqual(series.fetch(self.original, self.times[0]).GetNumberOfPoints(), 24 * 22 + 2)

    def test_time_values_are_the_original_ones(self):
        self.assertEqual(len(self.times), 12)
        self.assertEqual(list(self.decoded.TimestepValues), self.times)

    def test_every_array_and_the_connectivity_come_back(self):
        # The per-frame float array Temperature is coded under the default
        # bound, 1e-4 of its range over the sequence; every other array is exact.
        temperature = [numpy_support.vtk_to_numpy(series.fetch(self.original, t).GetPointData().GetArray("Temperature"))
                       for t in self.times]
        bound = 1e-4 * (np.max(temperature) - np.min(temperature))
        for t in (self.times[0], self.times[5], self.times[-1]):
            a = series.fetch(self.original, t)
            b = series.fetch(self.decoded, t)
            self.assertEqual(b.GetClassName(), "vtkPolyData")
            for x, y in zip(connectivity(a), connectivity(b)):
                np.testing.assert_array_equal(x, y)
            expected, got = animgc_test.dataset_arrays(a), animgc_test.dataset_arrays(b)
            self.assertEqual(sorted(expected), sorted(got))
            for key in expected:
                if key == ("point", "Temperature"):
                    self.assertEqual(expected[key][:3], got[key][:3], key)
                    error = np.abs(np.frombuffer(got[key][3], np.float32).astype(np.float64) -
                                   np.frombuffer(expected[key][3], np.float32))
                    self.assertLessEqual(error.max(), bound)
                    self.assertGreater(error.max(), 0.0)
                else:
                    self.assertEqual(expected[key], got[key], key)
            self.assertEqual(b.GetPointData().GetScalars().GetName(), a.GetPointData().GetScalars().GetName())
            self.assertEqual(b.GetPoints().GetDataType(), a.GetPoints().GetDataType())

    def test_geometry_error_is_small_and_matches_the_filter(self):
        original = series.trajectories(self.original, self.times)
        decoded = series.trajectories(self.decoded, self.times)
        kg = series.kg_error(original, decoded)
        self.assertLess(kg, 0.5)
        self.assertGreater(kg, 0.0)
        filtered = simple.AnimationCompression(Input=self.original, Method="S-CPCA", EnergyThreshold=99.99,
                                              QuantizationBits=12)
        out = series.fetch(filtered, self.times[4])
        field = out.GetFieldData()
        self.assertAlmostEqual(field.GetArray("KGError").GetValue(0), kg, delta=1e-9 * kg)
        self.assertAlmostEqual(field.GetArray("KGErrorTemporalMean").GetValue(0),
                               series.kg_error_temporal_mean(original, decoded), delta=1e-9 * kg)
        self.assertEqual(field.GetArray("CompressedBytes").GetValue(0), os.path.getsize(self.agc))
        nv, nf = original.shape[0], len(self.times)
        self.assertAlmostEqual(field.GetArray("BitsPerVertexFrame").GetValue(0),
                               8.0 * os.path.getsize(self.agc) / (nv * nf), delta=1e-12)
        # The filter shows the file's reconstruction, not its own.
        np.testing.assert_array_equal(series.points(out), decoded[:, 12:15].astype(np.float32))
        error = numpy_support.vtk_to_numpy(out.GetPointData().GetArray("ReconstructionError"))
        np.testing.assert_allclose(error, np.linalg.norm(decoded[:, 12:15] - original[:, 12:15], axis=1),
                                   rtol=1e-5, atol=1e-7)

    def test_files_are_identical_across_processes(self):
        # S-CPCA and CPCA (fixed seed) are deterministic: two fresh processes write the same bytes.
        for method in ("S-CPCA", "CPCA"):
            paths = [os.path.join(WORK, "run%d-%s.agc" % (k, method)) for k in (1, 2)]
            for path in paths:
                rc, output = animgc_test.run_pvpython(
                    "from paraview.simple import *\n"
                    "SaveData(%r, proxy=OpenDataFile(%r), Method=%r, RandomSeed=3)\n" % (path, PVD, method))
                self.assertEqual(rc, 0, output)
            with open(paths[0], "rb") as a, open(paths[1], "rb") as b:
                self.assertEqual(a.read(), b.read(), method)

    def test_excluded_arrays_are_left_out_and_the_rest_kept(self):
        path = os.path.join(WORK, "excluded.agc")
        simple.SaveData(path, proxy=self.original, ExcludePointArrays=["Temperature"],
                        ExcludeCellArrays=["Region"])
        reader = simple.OpenDataFile(path)
        names = sorted(animgc_test.dataset_arrays(series.fetch(reader, self.times[2])))
        self.assertEqual(names, [("field", "Label")])
        self.assertLess(os.path.getsize(path), os.path.getsize(self.agc))


if __name__ == "__main__":
    animgc_test.main()
