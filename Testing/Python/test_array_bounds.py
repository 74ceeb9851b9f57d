"""Arrays under an error bound, through SaveData and OpenDataFile: every
value of every time-varying float array within its bound (each bound
recomputed here from the original values: a fraction of the array's range
over the sequence, or the absolute bound given), the arrays that must stay
exact bit-exact (integers, ids, constant arrays, LosslessArrays, NaN and Inf),
and the plate simulation of ../shared/data at the defaults."""
import json
import os
import subprocess
import unittest

import numpy as np
import animgc_test
from paraview import servermanager, simple
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import VTK_HEXAHEDRON, VTK_TETRA, vtkUnstructuredGrid

WORK = animgc_test.workdir()
FRAMES = 12
TIMES = [0.1 * f for f in range(FRAMES)]


def frame(f):
    """A 6 x 5 x 4 grid of hexahedra and one tetrahedron (a mixed-cell grid)
    with arrays of every kind the writer treats differently."""
    nx, ny, nz = 6, 5, 4
    ijk = np.array([(i, j, k) for k in range(nz) for j in range(ny) for i in range(nx)], dtype=np.float64)
    points = ijk + 0.05 * np.sin(0.3 * f + ijk[:, [1, 2, 0]])
    grid = vtkUnstructuredGrid()
    p = vtkPoints()
    p.SetData(numpy_support.numpy_to_vtk(points, deep=1))
    grid.SetPoints(p)
    index = lambda i, j, k: i + nx * (j + ny * k)  # noqa: E731
    for k in range(nz - 1):
        for j in range(ny - 1):
            for i in range(nx - 1):
                grid.InsertNextCell(VTK_HEXAHEDRON, 8, [index(i, j, k), index(i + 1, j, k), index(i + 1, j + 1, k),
                                                        index(i, j + 1, k), index(i, j, k + 1), index(i + 1, j, k + 1),
                                                        index(i + 1, j + 1, k + 1), index(i, j + 1, k + 1)])
    grid.InsertNextCell(VTK_TETRA, 4, [0, 1, nx, nx * ny])
    n, cells = points.shape[0], grid.GetNumberOfCells()
    x = ijk[:, 0]
    arrays = {
        "Temperature": 300 + 20 * np.sin(0.4 * x + 0.25 * f) * np.cos(0.2 * ijk[:, 1]),
        "Stress": np.stack([np.sin(0.1 * (c + 1) * x + 0.2 * f) * 1e6 for c in range(9)], axis=1),  # a tensor
        # Values of few distinct numbers would be kept exactly (smaller so): these vary along every axis.
        "Masked": np.where(np.arange(n) % 7 == f % 7, np.nan,
                           np.cos(0.3 * x - 0.1 * f + 0.2 * ijk[:, 1]) + 0.3 * np.sin(1.3 * np.arange(n) + 0.4 * f)),
        "Unbounded": np.where(np.arange(n) == 3, np.inf, 0.5 * np.sin(x + f + 0.3 * ijk[:, 1] + 0.7 * ijk[:, 2])),
        "Kept": np.sin(0.7 * x + f),
        "Label": (np.arange(n) * (f + 1)) % 11,
        "GlobalIds": np.arange(n, dtype=np.float64),
        "Rest": ijk[:, 0] * 0.5,
    }
    dtypes = {"Temperature": np.float32, "Stress": np.float64, "Masked": np.float32, "Unbounded": np.float64,
              "Kept": np.float32, "Label": np.int32, "GlobalIds": np.float64, "Rest": np.float32}
    for name, values in arrays.items():
        array = numpy_support.numpy_to_vtk(np.ascontiguousarray(values.astype(dtypes[name])), deep=1)
        array.SetName(name)
        grid.GetPointData().AddArray(array)
    pressure = numpy_support.numpy_to_vtk(
        np.ascontiguousarray((1e5 + 1e3 * np.sin(0.5 * np.arange(cells) + 0.3 * f)).astype(np.float64)), deep=1)
    pressure.SetName("Pressure")
    grid.GetCellData().AddArray(pressure)
    return grid


def write_series():
    from animgc_tools import collection

    return collection.write_series(os.path.join(WORK, "grid"), "grid", [(t, frame(f)) for f, t in enumerate(TIMES)])


values = animgc_test.array_over_time


def decoded_again(agc):
    return simple.OpenDataFile(agc)


class ArrayBounds(unittest.TestCase):
    def check_bounded(self, original, decoded, bound, name):
        finite = np.isfinite(original)
        np.testing.assert_array_equal(np.isnan(decoded), np.isnan(original), err_msg=name)
        self.assertTrue(np.array_equal(decoded[~finite & ~np.isnan(original)], original[~finite & ~np.isnan(original)]),
                        name)
        error = np.abs(decoded[finite].astype(np.float64) - original[finite].astype(np.float64))
        self.assertLessEqual(error.max(), bound, name)
        return error.max()

    def test_generated_grid(self):
        pvd = write_series()
        source = simple.OpenDataFile(pvd)
        agc = os.path.join(WORK, "grid.agc")
        simple.SaveData(agc, proxy=source, ArrayErrorBound=1e-3, LosslessArrays=["Kept"],
                        ArrayAbsoluteErrors=["Pressure", "0.5"])
        decoded = simple.OpenDataFile(agc)
        self.assertEqual(list(decoded.TimestepValues), TIMES)
        lossy = {}
        for association, name in [("POINTS", "Temperature"), ("POINTS", "Stress"), ("POINTS", "Masked"),
                                  ("POINTS", "Unbounded"), ("CELLS", "Pressure")]:
            original = values(source, TIMES, association, name)
            restored = values(decoded, TIMES, association, name)
            self.assertEqual(restored.dtype, original.dtype, name)
            self.assertEqual(restored.shape, original.shape, name)
            finite = original[np.isfinite(original)].astype(np.float64)
            bound = 0.5 if name == "Pressure" else 1e-3 * (finite.max() - finite.min())
            lossy[name] = self.check_bounded(original, restored, bound, name)
            self.assertGreater(lossy[name], 0.0, name + " is coded under its bound, not exactly")
        for name in ("Kept", "Label", "GlobalIds", "Rest"):
            original = values(source, TIMES, "POINTS", name)
            restored = values(decoded, TIMES, "POINTS", name)
            self.assertEqual(restored.dtype, original.dtype, name)
            np.testing.assert_array_equal(restored, original, err_msg=name)
        # Animation Distortion compares every array both inputs carry.
        distortion = simple.AnimationDistortion(Original=source, Reconstructed=simple.OpenDataFile(agc))
        distortion.UpdatePipeline(TIMES[4])
        table = servermanager.Fetch(distortion, None, None, 1)
        self.assertAlmostEqual(table.GetColumnByName("TemperatureMaxError").GetValue(0), lossy["Temperature"],
                               delta=1e-12 * max(1.0, lossy["Temperature"]))
        self.assertAlmostEqual(table.GetColumnByName("PressureMaxError").GetValue(0), lossy["Pressure"],
                               delta=1e-12 * max(1.0, lossy["Pressure"]))
        self.assertEqual(table.GetColumnByName("KeptMaxError").GetValue(0), 0.0)
        frames = servermanager.Fetch(distortion, None, None, 2)
        self.assertEqual(frames.GetNumberOfRows(), FRAMES)
        per_frame = [frames.GetColumnByName("TemperatureMaxError").GetValue(f) for f in range(FRAMES)]
        self.assertAlmostEqual(max(per_frame), lossy["Temperature"], delta=1e-12 * max(1.0, lossy["Temperature"]))
        field = servermanager.Fetch(distortion)
        original = values(source, [TIMES[4]], "POINTS", "Temperature")[0]
        restored = values(decoded_again(agc), [TIMES[4]], "POINTS", "Temperature")[0]
        np.testing.assert_allclose(numpy_support.vtk_to_numpy(field.GetPointData().GetArray("TemperatureError")),
                                   np.abs(restored.astype(np.float64) - original)[:, 0], rtol=0, atol=1e-12)
        # Animation Compression shows the decoded array and its error.
        compressed = simple.AnimationCompression(Input=source, ArrayErrorBound=1e-3, LosslessArrays=["Kept"],
                                                 ArrayAbsoluteErrors=["Pressure", "0.5"])
        shown = values(compressed, [TIMES[4]], "POINTS", "Temperature")[0]
        np.testing.assert_array_equal(shown, restored)
        error = values(compressed, [TIMES[4]], "CELLS", "PressureError")[0]
        self.assertLessEqual(error.max(), 0.5)
        self.assertGreater(error.max(), 0.0)
        # The file says which arrays are bounded, by how much.
        info = json.loads(subprocess.run([os.path.join(os.path.dirname(os.environ["ANIMGC_LAUNCHER"]), "animgc"),
                                          "info", agc, "--json"], capture_output=True, text=True, check=True).stdout)
        coding = {a["name"]: (a["coding"], a["error_bound"]) for a in info["blocks"][0]["arrays"]}
        self.assertEqual(coding["Kept"][0], "exact")
        self.assertEqual(coding["Label"][0], "exact")
        self.assertEqual(coding["Pressure"], ("bounded", 0.5))
        # ArrayErrorBound 0: every array exact.
        exact = os.path.join(WORK, "grid-exact.agc")
        simple.SaveData(exact, proxy=source, ArrayErrorBound=0)
        decoded = simple.OpenDataFile(exact)
        for name in ("Temperature", "Stress", "Masked"):
            np.testing.assert_array_equal(values(decoded, TIMES, "POINTS", name), values(source, TIMES, "POINTS", name))

    def test_bad_bound_is_an_error(self):
        pvd = write_series()
        source = simple.OpenDataFile(pvd)
        code = ("from paraview import simple; s = simple.OpenDataFile(%r); "
                "simple.SaveData(%r, proxy=s, ArrayAbsoluteErrors=['Temperature', '-1'])" % (
                    pvd, os.path.join(WORK, "bad.agc")))
        status, output = animgc_test.run_pvpython(code)
        self.assertIn("error bound of array 'Temperature' must be a positive number", output)
        self.assertFalse(os.path.exists(os.path.join(WORK, "bad.agc")) and os.path.getsize(os.path.join(WORK, "bad.agc")))
        del source

    def test_plate_at_the_defaults(self):
        pvd = os.path.join(os.environ.get("ANIMGC_SHARED_DATA", ""), "plate", "plate.pvd")
        if not os.path.exists(pvd):
            self.skipTest("reference data not found at %r" % pvd)
        source = simple.OpenDataFile(pvd)
        times = list(source.TimestepValues)
        agc = os.path.join(WORK, "plate.agc")
        simple.SaveData(agc, proxy=source)
        decoded = simple.OpenDataFile(agc)
        for association, name in [("POINTS", "Displacement"), ("POINTS", "Velocity"), ("POINTS", "Temperature"),
                                  ("CELLS", "VonMises")]:
            original = values(source, times, association, name)
            restored = values(decoded, times, association, name)
            bound = 1e-4 * (original.max() - original.min())
            largest = self.check_bounded(original, restored, bound, name)
            print("plate %s: largest error %.3g of bound %.3g" % (name, largest, bound))


if __name__ == "__main__":
    unittest.main()
