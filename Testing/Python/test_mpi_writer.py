"""The writer and the compression filter in a 2-process pvbatch on cow
partitioned into two pieces (each time step a .pvtp of two .vtp files with
vtkOriginalPointIds): one file, of the serial file's size, decoding to the
serial frames up to float rounding, with the same KG error; the filter's
figures are the serial filter's and each process shows its points'
reconstruction; with PCA, S-CPCA, CPCA, SVD and OPCA; a rate or error target
chooses the serial rate, a vertex error bound the serial corrections;
unusable settings fail on every process without a file; with
FramesPerWindow each process holds a window of its piece and the file is
the serial windowed file's blocks."""
import os
import re
import unittest

import json

import numpy as np
import animgc
import animgc_test
from animgc_tools import collection, series
from paraview import simple
from vtkmodules.util import numpy_support

WORK = animgc_test.workdir()

WRITE = r'''
import sys
from paraview import simple
from paraview.modules.vtkRemotingCore import vtkProcessModule
rank = vtkProcessModule.GetProcessModule().GetPartitionId()
source, out, method, extra = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
reader = simple.OpenDataFile(source)
reader.UpdatePipeline(reader.TimestepValues[0])
print("RANK %d POINTS %d" % (rank, reader.GetClientSideObject().GetOutputDataObject(0).GetNumberOfPoints()))
if "without-ids" in extra:
    reader = simple.PassArrays(Input=reader, PointDataArrays=[], CellDataArrays=[])
writer = simple.CreateWriter(out, reader)
writer.Method = method
for setting in extra:
    if "=" in setting:
        name, value = setting.split("=")
        setattr(writer, name, int(value) if value.isdigit() else float(value))
writer.UpdatePipeline()
writer.UpdatePropertyInformation()
print("RANK %d BPVF %.17g" % (rank, writer.GetProperty("AchievedBitsPerVertexFrame").GetElement(0)))
print("RANK %d RATE %.17g %d %d" % (rank, writer.GetProperty("SelectedEnergyThreshold").GetElement(0),
      writer.GetProperty("SelectedQuantizationBits").GetElement(0), writer.GetProperty("TargetMet").GetElement(0)))
print("RANK %d CORRECTED %d" % (rank, writer.GetProperty("CorrectedVertices").GetElement(0)))
'''


FILTER = r'''
import json, sys
import numpy as np
from paraview import simple
from paraview.modules.vtkRemotingCore import vtkProcessModule
from vtkmodules.util import numpy_support
rank = vtkProcessModule.GetProcessModule().GetPartitionId()
reader = simple.OpenDataFile(sys.argv[1])
compressed = simple.AnimationCompression(Input=reader, Method=sys.argv[4])
compressed.UpdatePipeline(reader.TimestepValues[int(sys.argv[3])])
data = compressed.GetClientSideObject().GetOutputDataObject(0)
fields = data.GetFieldData()
print("RESULT " + json.dumps({"rank": rank, "figures": {fields.GetArrayName(k): fields.GetArray(k).GetValue(0)
      for k in range(fields.GetNumberOfArrays()) if fields.GetArray(k).GetNumberOfTuples() == 1}}), flush=True)
np.savez("%s/filter-%d.npz" % (sys.argv[2], rank),
         ids=numpy_support.vtk_to_numpy(data.GetPointData().GetArray("vtkOriginalPointIds")),
         points=numpy_support.vtk_to_numpy(data.GetPoints().GetData()),
         error=numpy_support.vtk_to_numpy(data.GetPointData().GetArray("ReconstructionError")))
'''
FIGURES = ("BitsPerVertexFrame", "GeometryBitsPerVertexFrame", "CompressedBytes", "CompressionRatio", "KGError",
           "KGErrorTemporalMean", "MaxError", "RMSError", "NumberOfComponents")


def frames(agc):
    reader = simple.OpenDataFile(agc)
    out = []
    for time in reader.TimestepValues:
        data = series.fetch(reader, time)
        out.append(numpy_support.vtk_to_numpy(data.GetPoints().GetData()).astype(np.float64))
    cells = numpy_support.vtk_to_numpy(series.fetch(reader, reader.TimestepValues[0]).GetPolys().GetConnectivityArray())
    return np.array(out), cells, list(reader.TimestepValues)


def kg_error(original, decoded):
    """KG error (thesis eq. 5.1), in percent, from the frame stacks."""
    a = original.transpose(0, 2, 1).reshape(len(original), -1)
    b = decoded.transpose(0, 2, 1).reshape(len(decoded), -1)
    centred = a - a.mean(axis=1, keepdims=True)
    return 100.0 * np.linalg.norm(a - b) / np.linalg.norm(centred)


class Writer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.cow = simple.OpenDataFile(animgc_test.shared_data("cow", "cow.pvd"))
        cls.partitioned = collection.write_pieces(
            WORK, "cow-pieces", ((t, series.fetch(cls.cow, t)) for t in cls.cow.TimestepValues))

    def run_pvbatch(self, *args):
        return animgc_test.run_mpi(self, WRITE, *args)

    def test_two_processes_write_the_serial_file(self):
        for method in ("PCA", "S-CPCA", "CPCA", "SVD", "OPCA"):
            with self.subTest(method=method):
                self.check_parallel_file(method)

    def check_parallel_file(self, method):
        cow, partitioned = self.cow, self.partitioned
        serial_agc = os.path.join(WORK, "serial-%s.agc" % method)
        simple.SaveData(serial_agc, proxy=cow, Method=method)
        parallel_agc = os.path.join(WORK, "parallel-%s.agc" % method)
        log = self.run_pvbatch(partitioned, parallel_agc, method)
        # Each process held one piece, not the whole mesh.
        held = [int(n) for n in re.findall(r"POINTS (\d+)", log)]
        self.assertEqual(len(held), 2, log)
        self.assertTrue(all(0 < n < 2904 for n in held), log)
        self.assertGreaterEqual(sum(held), 2904)

        self.assertEqual(os.path.getsize(parallel_agc), os.path.getsize(serial_agc))
        bpvf = [float(v) for v in re.findall(r"BPVF ([0-9.eE+-]+\d)", log)]
        expected = 8.0 * os.path.getsize(serial_agc) / (2904 * len(cow.TimestepValues))
        self.assertEqual(len(bpvf), 2, log)
        for value in bpvf:
            self.assertAlmostEqual(value, expected, places=12)

        original = np.array([numpy_support.vtk_to_numpy(series.fetch(cow, t).GetPoints().GetData())
                             for t in cow.TimestepValues]).astype(np.float64)
        serial, serial_cells, serial_times = frames(serial_agc)
        parallel, parallel_cells, parallel_times = frames(parallel_agc)
        self.assertEqual(parallel_times, serial_times)
        np.testing.assert_array_equal(parallel_cells, serial_cells)
        # Sums taken in another order: float32 rounding of the positions at most.
        extent = np.ptp(original.reshape(-1, 3), axis=0).max()
        self.assertLess(np.abs(parallel - serial).max(), 1e-6 * extent)
        self.assertAlmostEqual(kg_error(original, parallel), kg_error(original, serial), delta=1e-9)
        self.assertGreater(kg_error(original, serial), 0.0)

    def test_two_processes_write_windows_of_their_pieces(self):
        # Windows of 50 of the cow's 204 steps: five blocks, the later four
        # referring to the first's cells, as the serial writer's windows;
        # PCA's windows are the serial ones up to float rounding, S-CPCA's
        # cluster each window afresh (no seed in parallel) under the same target.
        cow, partitioned = self.cow, self.partitioned
        original = np.array([numpy_support.vtk_to_numpy(series.fetch(cow, t).GetPoints().GetData())
                             for t in cow.TimestepValues]).astype(np.float64)
        for method in ("PCA", "S-CPCA"):
            with self.subTest(method=method):
                serial_agc = os.path.join(WORK, "serial-windows-%s.agc" % method)
                simple.SaveData(serial_agc, proxy=cow, Method=method, FramesPerWindow=50, TargetKGError=0.5)
                parallel_agc = os.path.join(WORK, "parallel-windows-%s.agc" % method)
                log = self.run_pvbatch(partitioned, parallel_agc, method, "FramesPerWindow=50", "TargetKGError=0.5")
                layout = animgc.info(parallel_agc)
                self.assertEqual([b["frames"] for b in layout["blocks"]], [50, 50, 50, 50, 4])
                kinds = [c["type"] for c in layout["chunks"]]
                self.assertEqual((kinds.count("TOPO"), kinds.count("TPRV")), (1, 4))
                bpvf = [float(v) for v in re.findall(r"BPVF ([0-9.eE+-]+\d)", log)]
                self.assertEqual(len(bpvf), 2, log)
                for value in bpvf:
                    self.assertAlmostEqual(value, 8.0 * os.path.getsize(parallel_agc) / (2904 * 204), places=12)
                serial, serial_cells, serial_times = frames(serial_agc)
                parallel, parallel_cells, parallel_times = frames(parallel_agc)
                self.assertEqual(parallel_times, serial_times)
                np.testing.assert_array_equal(parallel_cells, serial_cells)
                error = kg_error(original, parallel)
                self.assertGreater(error, 0.0)
                if method == "S-CPCA":
                    # Other clusters, the same target per window: close to the serial file.
                    self.assertLess(abs(error / kg_error(original, serial) - 1.0), 0.05)
                    self.assertLess(abs(os.path.getsize(parallel_agc) / os.path.getsize(serial_agc) - 1.0), 0.05)
                else:
                    self.assertAlmostEqual(error, kg_error(original, serial), delta=1e-9)
                    self.assertEqual(os.path.getsize(parallel_agc), os.path.getsize(serial_agc))
                    extent = np.ptp(original.reshape(-1, 3), axis=0).max()
                    self.assertLess(np.abs(parallel - serial).max(), 1e-6 * extent)

    def test_a_target_chooses_the_serial_rate_in_two_processes(self):
        # The serial writer's search, with its trials measured over the two pieces.
        for method, target in (("PCA", "TargetKGError=0.5"), ("S-CPCA", "TargetBitsPerVertexFrame=3"),
                               ("PCA", "MaxVertexError=0.02")):
            with self.subTest(method=method, target=target):
                name, value = target.split("=")
                serial_agc = os.path.join(WORK, "serial-target-%s.agc" % method)
                writer = simple.CreateWriter(serial_agc, self.cow)
                writer.Method = method
                setattr(writer, name, int(value) if value.isdigit() else float(value))
                writer.UpdatePipeline()
                writer.UpdatePropertyInformation()
                expected = (writer.GetProperty("SelectedEnergyThreshold").GetElement(0),
                            writer.GetProperty("SelectedQuantizationBits").GetElement(0))
                self.assertEqual(writer.GetProperty("TargetMet").GetElement(0), 1)
                parallel_agc = os.path.join(WORK, "parallel-target-%s.agc" % method)
                log = self.run_pvbatch(self.partitioned, parallel_agc, method, target)
                rates = re.findall(r"RATE ([0-9.eE+-]+) (\d+) (\d+)", log)
                self.assertEqual(len(rates), 2, log)
                for energy, bits, met in rates:
                    self.assertAlmostEqual(float(energy), expected[0], places=12)
                    self.assertEqual(int(bits), expected[1])
                    self.assertEqual(int(met), 1)
                if name == "MaxVertexError":
                    # A vertex within float rounding of the bound may be corrected in one run only.
                    self.assertAlmostEqual(os.path.getsize(parallel_agc), os.path.getsize(serial_agc),
                                           delta=1e-4 * os.path.getsize(serial_agc))
                else:
                    self.assertEqual(os.path.getsize(parallel_agc), os.path.getsize(serial_agc))
                bpvf = 8.0 * os.path.getsize(parallel_agc) / (2904 * len(self.cow.TimestepValues))
                if name == "TargetBitsPerVertexFrame":
                    self.assertLessEqual(bpvf, float(value))
                    continue
                original = np.array([numpy_support.vtk_to_numpy(series.fetch(self.cow, t).GetPoints().GetData())
                                     for t in self.cow.TimestepValues]).astype(np.float64)
                decoded = frames(parallel_agc)[0]
                if name == "TargetKGError":
                    self.assertLessEqual(kg_error(original, decoded), float(value))
                else:
                    self.assertLessEqual(np.linalg.norm(decoded - original, axis=2).max(), float(value))
                    corrected = [int(n) for n in re.findall(r"RANK \d CORRECTED (\d+)", log)]
                    self.assertEqual(len(corrected), 2, log)
                    self.assertEqual(corrected[0], corrected[1])
                    serial_corrected = writer.GetProperty("CorrectedVertices").GetElement(0)
                    self.assertGreater(serial_corrected, 1000)
                    self.assertAlmostEqual(corrected[0], serial_corrected, delta=1e-4 * serial_corrected)

    def test_two_processes_run_the_compression_filter_like_one(self):
        for method in ("PCA", "SVD"):
            with self.subTest(method=method):
                self.check_parallel_filter(method)

    def check_parallel_filter(self, method):
        step = 50
        serial = simple.AnimationCompression(Input=self.cow, Method=method)
        whole = series.fetch(serial, self.cow.TimestepValues[step])
        fields = whole.GetFieldData()
        expected = {name: fields.GetArray(name).GetValue(0) for name in FIGURES}
        self.assertGreater(expected["KGError"], 0.0)
        log = animgc_test.run_mpi(self, FILTER, self.partitioned, WORK, step, method)
        results = [json.loads(m) for m in re.findall(r"RESULT (\{[^}]*\}\})", log)]
        self.assertEqual(sorted(r["rank"] for r in results), [0, 1], log)
        for r in results:
            for name, value in expected.items():
                self.assertAlmostEqual(r["figures"][name], value, delta=1e-9 * max(1.0, abs(value)), msg=name)
        reference = numpy_support.vtk_to_numpy(whole.GetPoints().GetData())
        reference_error = numpy_support.vtk_to_numpy(whole.GetPointData().GetArray("ReconstructionError"))
        seen = np.zeros(len(reference), dtype=bool)
        for rank in (0, 1):
            piece = np.load(os.path.join(WORK, "filter-%d.npz" % rank))
            self.assertLess(len(piece["ids"]), 0.7 * len(reference))
            extent = np.ptp(reference, axis=0).max()
            self.assertLess(np.abs(piece["points"] - reference[piece["ids"]]).max(), 1e-6 * extent)
            np.testing.assert_allclose(piece["error"], reference_error[piece["ids"]], atol=1e-6 * extent)
            seen[piece["ids"]] = True
        self.assertTrue(seen.all())

    def test_unusable_runs_fail_on_every_process_without_a_file(self):
        partitioned = self.partitioned
        refused = os.path.join(WORK, "refused.agc")
        log = self.run_pvbatch(partitioned, refused, "M-OPCA")
        self.assertIn("compresses with PCA, CPCA, S-CPCA, OPCA or SVD, not M-OPCA", log)
        self.assertFalse(os.path.exists(refused))
        anonymous = os.path.join(WORK, "anonymous.agc")
        log = self.run_pvbatch(partitioned, anonymous, "PCA", "without-ids")
        self.assertIn("needs each piece's global point ids", log)
        self.assertFalse(os.path.exists(anonymous))
        bounded = os.path.join(WORK, "bounded.agc")
        log = self.run_pvbatch(partitioned, bounded, "PCA", "MaxVertexError=1e-9")
        self.assertIn("is below what float32 coordinates of this size can hold", log)
        self.assertFalse(os.path.exists(bounded))
        # A window's encode that fails stops every process at once; the later windows are not tried.
        for args, message in ((("M-OPCA",), "not M-OPCA"), (("PCA", "without-ids"), "needs each piece's global point ids")):
            windowed = os.path.join(WORK, "refused-windows.agc")
            log = self.run_pvbatch(partitioned, windowed, *args, "FramesPerWindow=50")
            self.assertIn("the window of steps 0 on: ", log)
            self.assertIn(message, log)
            self.assertFalse(os.path.exists(windowed))


if __name__ == "__main__":
    animgc_test.main()
