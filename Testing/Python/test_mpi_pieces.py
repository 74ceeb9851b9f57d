"""The reader in a 2-process pvbatch: each process decodes only its piece
of cow, and the pieces are the serial reconstruction, point for point
(the writer there: test_mpi_writer)."""
import os
import unittest

import numpy as np
import animgc_test
from animgc_tools import series
from paraview import simple
from vtkmodules.util import numpy_support

WORK = animgc_test.workdir()

PIECE = r'''
import sys
import numpy as np
from paraview import simple
from paraview.modules.vtkRemotingCore import vtkProcessModule
from vtkmodules.util import numpy_support
rank = vtkProcessModule.GetProcessModule().GetPartitionId()
reader = simple.AnimGCReader(FileName=sys.argv[1])
for step in (0, 100):
    reader.UpdatePipeline(reader.TimestepValues[step])
    data = reader.GetClientSideObject().GetOutputDataObject(0)
    ghost = data.GetCellData().GetArray("vtkGhostType")
    np.savez("%s/piece-%d-%d.npz" % (sys.argv[2], rank, step),
             points=numpy_support.vtk_to_numpy(data.GetPoints().GetData()),
             ids=numpy_support.vtk_to_numpy(data.GetPointData().GetArray("OriginalPointId")),
             owned_cells=int((numpy_support.vtk_to_numpy(ghost) == 0).sum()) if ghost else data.GetNumberOfCells())
'''


class Pieces(unittest.TestCase):
    def test_two_processes_decode_the_serial_frames_piecewise(self):
        cow = simple.OpenDataFile(animgc_test.shared_data("cow", "cow.pvd"))
        agc = os.path.join(WORK, "cow.agc")
        simple.SaveData(agc, proxy=cow)
        serial = simple.OpenDataFile(agc)
        animgc_test.run_mpi(self, PIECE, agc, WORK)
        for step in (0, 100):
            time = serial.TimestepValues[step]
            whole = series.fetch(serial, time)
            reference = numpy_support.vtk_to_numpy(whole.GetPoints().GetData())
            covered = np.zeros(len(reference), dtype=bool)
            owned_cells = 0
            for rank in (0, 1):
                piece = np.load(os.path.join(WORK, "piece-%d-%d.npz" % (rank, step)))
                # Each process holds part of the points (its cells' and a ghost ring), not all.
                self.assertLess(len(piece["ids"]), 0.7 * len(reference))
                np.testing.assert_array_equal(piece["points"], reference[piece["ids"]])
                covered[piece["ids"]] = True
                owned_cells += int(piece["owned_cells"])
            self.assertTrue(covered.all(), "a point is in no piece")
            self.assertEqual(owned_cells, whole.GetNumberOfCells())


if __name__ == "__main__":
    animgc_test.main()
