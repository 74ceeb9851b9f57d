"""Bad input gets a clear error in ParaView's output, never a crash or a
partial file; single steps and non-triangle meshes work."""
import os
import unittest

import animgc_test

WORK = animgc_test.workdir()

WRITE_SERIES = r'''
import os, sys
import numpy as np
from vtkmodules.vtkFiltersSources import vtkPlaneSource
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
from vtkmodules.util import numpy_support
work, kind = sys.argv[1], sys.argv[2]
entries = []
for f in range(4):
    plane = vtkPlaneSource()
    plane.SetResolution(6 if (kind == "size" and f >= 2) else 5, 5)
    plane.Update()
    poly = plane.GetOutput()
    if kind == "nan" and f == 2:
        pts = numpy_support.vtk_to_numpy(poly.GetPoints().GetData())
        pts[3, 1] = np.nan
    name = "%s_%d.vtp" % (kind, f)
    w = vtkXMLPolyDataWriter(); w.SetFileName(os.path.join(work, name)); w.SetInputData(poly); w.Write()
    entries.append('<DataSet timestep="%d" file="%s"/>' % (f, name))
open(os.path.join(work, kind + ".pvd"), "w").write(
    '<VTKFile type="Collection"><Collection>%s</Collection></VTKFile>' % "".join(entries))
'''


def save(kind):
    code = ("import sys; sys.argv = ['x', %r, %r]\n" % (WORK, kind)) + WRITE_SERIES + (
        "\nfrom paraview.simple import *\n"
        "s = OpenDataFile(os.path.join(work, kind + '.pvd'))\n"
        "SaveData(os.path.join(work, kind + '.agc'), proxy=s)\n"
        "print('SAVED')\n")
    return animgc_test.run_pvpython(code)


class BadInput(unittest.TestCase):
    def test_changing_point_count_makes_a_block_isomorphic_file(self):
        rc, output = save("size")
        self.assertEqual(rc, 0, output)
        self.assertIn("SAVED", output)
        rc, output = animgc_test.run_pvpython(
            "from paraview.simple import *\n"
            "from paraview import servermanager\n"
            "r = OpenDataFile(%r)\n"
            "for t in r.TimestepValues:\n"
            "    r.UpdatePipeline(t)\n"
            "    print('POINTS', int(t), servermanager.Fetch(r).GetNumberOfPoints())\n" % os.path.join(WORK, "size.agc"))
        self.assertEqual(rc, 0, output)
        # vtkPlaneSource: 6 x 6 points, then 7 x 6 from step 2 on.
        for step, points in ((0, 36), (1, 36), (2, 42), (3, 42)):
            self.assertIn("POINTS %d %d" % (step, points), output)

    def test_nan_names_the_step_and_point(self):
        rc, output = save("nan")
        self.assertEqual(rc, 0, output)
        self.assertIn("non-finite coordinate at time step 2", output)
        self.assertIn("point 3", output)
        self.assertFalse(os.path.exists(os.path.join(WORK, "nan.agc")))

    def test_quads_and_a_single_step_work(self):
        rc, output = save("plain")
        self.assertEqual(rc, 0, output)
        self.assertNotIn("ERR", output)
        code = (
            "from paraview.simple import *\n"
            "from paraview import servermanager\n"
            "import os\n"
            "s = OpenDataFile(%r)\n"
            "SaveData(%r, proxy=s)\n"
            "r = OpenDataFile(%r)\n"
            "d = servermanager.Fetch(r)\n"
            "print('CELLS', d.GetNumberOfCells(), d.GetCell(0).GetNumberOfPoints(), len(r.TimestepValues))\n"
        ) % (os.path.join(WORK, "plain_0.vtp"), os.path.join(WORK, "single.agc"), os.path.join(WORK, "single.agc"))
        rc, output = animgc_test.run_pvpython(code)
        self.assertEqual(rc, 0, output)
        self.assertIn("CELLS 25 4 1", output)

    def test_corrupt_and_truncated_files_are_errors(self):
        rc, output = save("plain")
        good = open(os.path.join(WORK, "plain.agc"), "rb").read()
        cases = {"truncated.agc": good[: len(good) // 2], "flipped.agc": good[:40] + bytes([good[40] ^ 1]) + good[41:],
                 "empty.agc": b"", "text.agc": b"not an AnimGC file at all"}
        for name, data in cases.items():
            with open(os.path.join(WORK, name), "wb") as out:
                out.write(data)
        code = (
            "from paraview.simple import *\n"
            "from paraview import servermanager\n"
            "for name in %r:\n"
            "    r = AnimGCReader(FileName=%r + '/' + name)\n"
            "    r.UpdatePipeline()\n"
            "    print('POINTS', name, r.GetDataInformation().GetNumberOfPoints())\n"
        ) % (sorted(cases), WORK)
        rc, output = animgc_test.run_pvpython(code)
        self.assertEqual(rc, 0, output)
        for name in cases:
            self.assertIn("POINTS %s 0" % name, output)
            self.assertIn("Cannot read AnimGC file '%s/%s'" % (WORK, name), output)
        self.assertIn("CRC mismatch", output)
        self.assertIn("bad magic at offset 0", output)


if __name__ == "__main__":
    animgc_test.main()
