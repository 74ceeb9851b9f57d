"""The writer in a 2-process pvbatch on cow partitioned into two pieces
(each time step a .pvtp of two .vtp files with vtkOriginalPointIds): one
file, of the serial file's size, decoding to the serial frames up to float
rounding, with the same KG error; unusable settings fail on every process
without a file."""
import os
import re
import shutil
import subprocess
import unittest

import numpy as np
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
source, out, method = sys.argv[1], sys.argv[2], sys.argv[3]
reader = simple.OpenDataFile(source)
reader.UpdatePipeline(reader.TimestepValues[0])
print("RANK %d POINTS %d" % (rank, reader.GetClientSideObject().GetOutputDataObject(0).GetNumberOfPoints()))
if len(sys.argv) > 4:
    reader = simple.PassArrays(Input=reader, PointDataArrays=[], CellDataArrays=[])
writer = simple.CreateWriter(out, reader)
writer.Method = method
writer.UpdatePipeline()
writer.UpdatePropertyInformation()
print("RANK %d BPVF %.17g" % (rank, writer.GetProperty("AchievedBitsPerVertexFrame").GetElement(0)))
'''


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
        mpirun = shutil.which("mpirun")
        if not mpirun:
            print("SKIPPED: no mpirun")
            raise SystemExit(animgc_test.SKIP)
        script = os.path.join(WORK, "write.py")
        with open(script, "w") as out:
            out.write(WRITE)
        pvbatch = os.path.join(os.path.dirname(os.environ["ANIMGC_LAUNCHER"]), "animgc-pvbatch")
        # This pvpython is an MPI singleton: its Open MPI variables would make
        # the nested mpirun think it runs inside a job.
        env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}
        done = subprocess.run([mpirun, "--allow-run-as-root", "--oversubscribe", "-np", "2", pvbatch, "--sym", script]
                              + list(args), capture_output=True, text=True, timeout=600, env=env)
        self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
        return done.stdout + done.stderr

    def test_two_processes_write_the_serial_file(self):
        cow, partitioned = self.cow, self.partitioned
        serial_agc = os.path.join(WORK, "serial.agc")
        simple.SaveData(serial_agc, proxy=cow, Method="PCA")

        parallel_agc = os.path.join(WORK, "parallel.agc")
        log = self.run_pvbatch(partitioned, parallel_agc, "PCA")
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

    def test_unusable_runs_fail_on_every_process_without_a_file(self):
        partitioned = self.partitioned
        refused = os.path.join(WORK, "refused.agc")
        log = self.run_pvbatch(partitioned, refused, "S-CPCA")
        self.assertIn("compresses with PCA only, not S-CPCA", log)
        self.assertFalse(os.path.exists(refused))
        anonymous = os.path.join(WORK, "anonymous.agc")
        log = self.run_pvbatch(partitioned, anonymous, "PCA", "without-ids")
        self.assertIn("needs each piece's global point ids", log)
        self.assertFalse(os.path.exists(anonymous))


if __name__ == "__main__":
    animgc_test.main()
