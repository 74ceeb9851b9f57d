"""The distortion filter in a 2-process pvbatch, comparing two compressions of
cow read in pieces (with ghost cells) by the AnimGC reader: every global
metric equals the serial filter's to 1e-9, each process's per-vertex fields
are the serial fields at its points, and pieces that share points without
ghost marks are refused on every process."""
import json
import os
import re
import unittest

import numpy as np
import animgc_test
from animgc_tools import collection, series
from paraview import simple
from vtkmodules.util import numpy_support

WORK = animgc_test.workdir()
FIELDS = ("VertexError", "STEDSpatial", "STEDTemporal", "AISTEDSpatial", "AISTEDTemporal", "DMPDRoughness",
          "DMPDSpeed", "DMPDAngle")
STEP = 37

MEASURE = r'''
import json, sys
import numpy as np
from paraview import simple
from paraview.modules.vtkRemotingCore import vtkProcessModule
from vtkmodules.util import numpy_support
rank = vtkProcessModule.GetProcessModule().GetPartitionId()
original = simple.AnimGCReader(FileName=sys.argv[1])
reconstructed = simple.AnimGCReader(FileName=sys.argv[2])
distortion = simple.AnimationDistortion(Original=original, Reconstructed=reconstructed)
time = original.TimestepValues[int(sys.argv[4])]
distortion.UpdatePipeline(time)
data = distortion.GetClientSideObject().GetOutputDataObject(0)
fields = data.GetFieldData()
metrics = {fields.GetArrayName(k): fields.GetArray(k).GetValue(0) for k in range(fields.GetNumberOfArrays())
           if fields.GetArray(k).GetNumberOfTuples() == 1 and fields.GetArray(k).GetNumberOfComponents() == 1}
rows = distortion.GetClientSideObject().GetOutputDataObject(2).GetNumberOfRows()
print("RESULT " + json.dumps({"rank": rank, "metrics": metrics, "frame_rows": rows}), flush=True)
# The points of the piece's own (not ghost) cells: their neighbourhoods are whole.
ghost = numpy_support.vtk_to_numpy(data.GetCellData().GetArray("vtkGhostType"))
triangles = numpy_support.vtk_to_numpy(data.GetPolys().GetConnectivityArray()).reshape(-1, 3)
own = np.zeros(data.GetNumberOfPoints(), bool)
own[triangles[ghost == 0].ravel()] = True
np.savez("%s/piece-%d.npz" % (sys.argv[3], rank),
         ids=numpy_support.vtk_to_numpy(data.GetPointData().GetArray("OriginalPointId")), owned=own,
         **{name: numpy_support.vtk_to_numpy(data.GetPointData().GetArray(name)) for name in FIELDS_HERE})
'''.replace("FIELDS_HERE", repr(FIELDS))


class Distortion(unittest.TestCase):
    def test_two_processes_measure_what_one_does(self):
        cow = simple.OpenDataFile(animgc_test.shared_data("cow", "cow.pvd"))
        fine = os.path.join(WORK, "fine.agc")
        coarse = os.path.join(WORK, "coarse.agc")
        simple.SaveData(fine, proxy=cow, Method="PCA", QuantizationBits=16)
        simple.SaveData(coarse, proxy=cow, Method="S-CPCA", QuantizationBits=8)

        serial = simple.AnimationDistortion(Original=simple.AnimGCReader(FileName=fine),
                                            Reconstructed=simple.AnimGCReader(FileName=coarse))
        time = cow.TimestepValues[STEP]
        whole = series.fetch(serial, time)
        fields = whole.GetFieldData()
        expected = {fields.GetArrayName(k): fields.GetArray(k).GetValue(0) for k in range(fields.GetNumberOfArrays())
                    if fields.GetArray(k).GetNumberOfTuples() == 1 and fields.GetArray(k).GetNumberOfComponents() == 1}
        self.assertIn("STED", expected)
        self.assertGreater(expected["KGError"], 0.0)

        log = animgc_test.run_mpi(self, MEASURE, fine, coarse, WORK, STEP)
        # The processes share one output: a line may hold both RESULTs (the
        # second printed before the first's newline), so each is decoded
        # where it starts, not line by line.
        decoder = json.JSONDecoder()
        results = [decoder.raw_decode(log, found.end())[0] for found in re.finditer("RESULT ", log)]
        self.assertEqual(sorted(r["rank"] for r in results), [0, 1], log)
        for r in results:
            for name, value in expected.items():
                self.assertIn(name, r["metrics"])
                self.assertAlmostEqual(r["metrics"][name], value, delta=1e-9 * max(1.0, abs(value)), msg=name)
            # The per-frame table once, from the first process.
            self.assertEqual(r["frame_rows"], len(cow.TimestepValues) if r["rank"] == 0 else 0)

        reference = {name: numpy_support.vtk_to_numpy(whole.GetPointData().GetArray(name)) for name in FIELDS}
        owned = np.zeros(whole.GetNumberOfPoints(), dtype=int)
        for rank in (0, 1):
            piece = np.load(os.path.join(WORK, "piece-%d.npz" % rank))
            self.assertLess(len(piece["ids"]), 0.8 * whole.GetNumberOfPoints(), "a piece, not the whole mesh")
            owned[piece["ids"][piece["owned"]]] += 1
            for name in FIELDS:
                np.testing.assert_allclose(piece[name][piece["owned"]], reference[name][piece["ids"][piece["owned"]]],
                                           rtol=1e-9, atol=1e-12, err_msg=name)
        # Every point is some piece's own (boundary points both pieces').
        self.assertTrue((owned >= 1).all())

    def test_pieces_sharing_unmarked_points_are_refused(self):
        cow = simple.OpenDataFile(animgc_test.shared_data("cow", "cow.pvd"))
        times = cow.TimestepValues[:12]
        pieces = collection.write_pieces(WORK, "cow-pieces", ((t, series.fetch(cow, t)) for t in times))
        log = animgc_test.run_mpi(self, "import sys\nfrom paraview import simple\n"
                                  "d = simple.AnimationDistortion(Original=simple.OpenDataFile(sys.argv[1]),"
                                  " Reconstructed=simple.OpenDataFile(sys.argv[1]))\n"
                                  "d.UpdatePipeline(%r)\nprint('DONE')\n" % times[0], pieces)
        self.assertIn("points on piece boundaries must be marked as ghosts", log)
        self.assertEqual(log.count("DONE"), 2, log)


if __name__ == "__main__":
    animgc_test.main()
