"""The animgc Python package returns the figures the filters report, and
errors that an independent NumPy computation confirms."""
import os
import unittest

import animgc
from animgc_tools import sample, series
from paraview import simple

WORK = os.environ.get("ANIMGC_TEST_WORKDIR") or os.path.abspath("animgc-test")
os.makedirs(WORK, exist_ok=True)
SETTINGS = dict(NumberOfClusters=4, EnergyThreshold=99.9, QuantizationBits=11)


class PythonApi(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.pvd = sample.write_sample(os.path.join(WORK, "sample"), frames=24)
        cls.source = simple.OpenDataFile(cls.pvd)
        cls.times = list(cls.source.TimestepValues)

    def test_compress_matches_the_compression_filter(self):
        agc = os.path.join(WORK, "api.agc")
        figures = animgc.compress(self.pvd, agc, method="S-CPCA", **SETTINGS)
        check = simple.AnimationCompression(Input=self.source, Method="S-CPCA", **SETTINGS)
        field = series.fetch(check, self.times[0]).GetFieldData()
        for name in ("CompressedBytes", "BitsPerVertexFrame", "GeometryBitsPerVertexFrame", "NumberOfComponents",
                     "KGError", "MaxError", "CompressionRatio"):
            self.assertAlmostEqual(figures[name], field.GetArray(name).GetValue(0),
                                   delta=1e-9 * max(1.0, abs(figures[name])), msg=name)
        self.assertEqual(figures["CompressedBytes"], os.path.getsize(agc))
        # KG from NumPy over the decoded file, independently of the Core.
        original = series.trajectories(self.source, self.times)
        decoded = series.trajectories(simple.OpenDataFile(agc), self.times)
        self.assertAlmostEqual(figures["KGError"], series.kg_error(original, decoded), delta=1e-6)

    def test_rate_targets_and_arguments(self):
        figures = animgc.compress(self.source, os.path.join(WORK, "bpvf.agc"), method="PCA", target_bpvf=4.5)
        self.assertTrue(figures["TargetMet"])
        self.assertLessEqual(figures["BitsPerVertexFrame"], 4.5)
        # The writer decides which targets combine: not a size with an error...
        with self.assertRaisesRegex(animgc.UserError, "TargetBitsPerVertexFrame or TargetKGError, not both"):
            animgc.compress(self.source, os.path.join(WORK, "x.agc"), target_bpvf=1, target_kg=1)
        # ...but a KG target with a bound on every vertex.
        bounded = animgc.compress(self.source, os.path.join(WORK, "kg-max.agc"), method="PCA", target_kg=1.0,
                                  max_error=0.01)
        self.assertTrue(bounded["TargetMet"])
        self.assertLessEqual(bounded["KGError"], 1.0)
        self.assertLessEqual(bounded["MaxError"], 0.01)
        with self.assertRaisesRegex(animgc.UserError, "no such file"):
            animgc.compare(os.path.join(WORK, "missing.pvd"), self.source)

    def test_rd_curve_table_and_plot(self):
        png = os.path.join(WORK, "rd.png")
        rows = animgc.rd_curve(self.source, methods=["PCA"], rates=[3, 4.5], png=png,
                               workdir=os.path.join(WORK, "rd"))
        self.assertEqual(len(rows), 2)
        self.assertLess(rows[1]["KGError"], rows[0]["KGError"])
        from vtkmodules.vtkIOImage import vtkPNGReader

        reader = vtkPNGReader()
        reader.SetFileName(png)
        reader.Update()
        self.assertEqual(reader.GetOutput().GetDimensions()[:2], (600, 420))


if __name__ == "__main__":
    result = unittest.main(exit=False, verbosity=2).result
    os._exit(0 if result.wasSuccessful() and result.testsRun > 0 else 1)
