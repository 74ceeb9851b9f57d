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

    def test_empty_points_only_and_duplicate_points(self):
        # Three steps moving along x by 0.1: no points at all, points without
        # cells, and two points at the same place (points 2 and 3).
        code = ("import sys; sys.argv = ['x', %r]\n" % WORK) + r'''
import os
from paraview.simple import *
from paraview import servermanager
from vtkmodules.vtkCommonDataModel import vtkPolyData, vtkCellArray
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
work = sys.argv[1]
cases = {"nopoints": ([], []), "nocells": ([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)], []),
         "duplicates": ([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 1, 0), (1, 1, 0)], [(0, 1, 2), (1, 4, 3)])}
for name, (points, triangles) in cases.items():
    entries = []
    for f in range(3):
        poly, xyz, polys = vtkPolyData(), vtkPoints(), vtkCellArray()
        for p in points:
            xyz.InsertNextPoint(p[0] + 0.1 * f, p[1], p[2])
        for t in triangles:
            polys.InsertNextCell(3, t)
        poly.SetPoints(xyz)
        poly.SetPolys(polys)
        step = os.path.join(work, "%s_%d.vtp" % (name, f))
        w = vtkXMLPolyDataWriter(); w.SetFileName(step); w.SetInputData(poly); w.Write()
        entries.append('<DataSet timestep="%d" file="%s"/>' % (f, step))
    open(os.path.join(work, name + ".pvd"), "w").write(
        '<VTKFile type="Collection"><Collection>%s</Collection></VTKFile>' % "".join(entries))
    agc = os.path.join(work, name + ".agc")
    SaveData(agc, proxy=OpenDataFile(os.path.join(work, name + ".pvd")))
    print("FILE", name, os.path.exists(agc))
    if os.path.exists(agc):
        r = OpenDataFile(agc)
        for t in r.TimestepValues:
            r.UpdatePipeline(t)
            d = servermanager.Fetch(r)
            cells = [[d.GetCell(c).GetPointId(k) for k in range(3)] for c in range(d.GetNumberOfCells())]
            print("STEP", name, int(t), d.GetNumberOfPoints(), cells,
                  " ".join("%.6f" % v for i in range(d.GetNumberOfPoints()) for v in d.GetPoint(i)))
'''
        rc, output = animgc_test.run_pvpython(code)
        self.assertEqual(rc, 0, output)
        self.assertIn("no time step has points", output)
        self.assertIn("FILE nopoints False", output)
        steps = {}
        for line in output.splitlines():
            if line.startswith("STEP "):
                _, name, step, count, rest = line.split(" ", 4)
                cells, coordinates = rest.rsplit("]", 1)
                steps[(name, int(step))] = (int(count), cells + "]", [float(v) for v in coordinates.split()])
        for name, points, cells in (("nocells", [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)], "[]"),
                                    ("duplicates", [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 1, 0), (1, 1, 0)],
                                     "[[0, 1, 2], [1, 4, 3]]")):
            for f in range(3):
                count, got_cells, xyz = steps[(name, f)]
                self.assertEqual(count, len(points))
                self.assertEqual(got_cells, cells)
                expected = [c + (0.1 * f if k == 0 else 0.0) for p in points for k, c in enumerate(p)]
                # Lossy geometry: within 0.1 % of the 1.2-wide bounding box.
                self.assertLess(max(abs(a - b) for a, b in zip(xyz, expected)), 1.2e-3, (name, f))


if __name__ == "__main__":
    animgc_test.main()
