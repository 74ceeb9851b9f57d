"""The in-situ example (examples/insitu/): a running simulation hands its
steps to Catalyst, whose pipeline appends them to an .agc window by window.
The file is checked against the frames the solver gave (saved by the
example beside it): after a full run, after a run that stops between
windows as a crash does, and cut inside its last window."""
import ast
import os
import subprocess
import sys
import unittest

import numpy as np

import animgc_test

WORK = animgc_test.workdir()
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXAMPLE = os.path.join(ROOT, "examples", "insitu", "plate_simulation.py")
WINDOW, STEPS, VERTEX_BOUND, ARRAY_BOUND = 4, 14, 1e-4, 1e-3


def simulate(name, *extra):
    """Runs the example under pvbatch; returns (exit code, output, file, reference)."""
    pvbatch = os.path.join(os.path.dirname(os.environ["ANIMGC_LAUNCHER"]), "animgc-pvbatch")
    out, ref = os.path.join(WORK, name + ".agc"), os.path.join(WORK, name + ".npz")
    env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}
    done = subprocess.run([pvbatch, EXAMPLE, out, "--steps", str(STEPS), "--frames-per-window", str(WINDOW),
                           "--max-vertex-error", repr(VERTEX_BOUND), "--array-error-bound", repr(ARRAY_BOUND),
                           "--reference", ref] + list(extra), capture_output=True, text=True, timeout=600, env=env)
    return done.returncode, done.stdout + done.stderr, out, ref


def read(path):
    with open(path, "rb") as f:
        return f.read()


def read_back(path):
    """The file through ParaView's reader in a fresh pvpython: times, points
    and arrays of every frame, and what the reader said."""
    dump = path + ".dump.npz"
    code = (
        "import numpy as np\n"
        "from paraview import servermanager, simple\n"
        "from vtkmodules.util.numpy_support import vtk_to_numpy\n"
        "r = simple.AnimGCReader(FileName=%r)\n"
        "times = list(r.TimestepValues) if hasattr(r.TimestepValues, '__len__') else [r.TimestepValues]\n"
        "out = dict(times=times, points=[], Temperature=[], Slope=[])\n"
        "for t in times:\n"
        "    r.UpdatePipeline(t)\n"
        "    d = servermanager.Fetch(r)\n"
        "    out['points'].append(vtk_to_numpy(d.GetPoints().GetData()))\n"
        "    out['Temperature'].append(vtk_to_numpy(d.GetPointData().GetArray('Temperature')))\n"
        "    out['Slope'].append(vtk_to_numpy(d.GetCellData().GetArray('Slope')))\n"
        "    cells = d.GetNumberOfCells()\n"
        "np.savez(%r, cells=cells, **{k: np.asarray(v) for k, v in out.items()})\n"
    ) % (path, dump)
    rc, output = animgc_test.run_pvpython(code)
    return rc, output, (np.load(dump) if rc == 0 and os.path.exists(dump) else None)


class InSitu(unittest.TestCase):
    def check_frames(self, decoded, reference, frames):
        """The first `frames` steps of the solver, within the bounds asked for."""
        self.assertEqual(len(decoded["times"]), frames)
        np.testing.assert_allclose(decoded["times"], reference["times"][:frames], rtol=0, atol=1e-12)
        self.assertEqual(int(decoded["cells"]), reference["Slope"].shape[1])
        moved = np.linalg.norm(decoded["points"] - reference["points"][:frames], axis=2).max()
        self.assertLessEqual(moved, VERTEX_BOUND * (1 + 1e-6))
        for name in ("Temperature", "Slope"):
            # A relative bound: of the range of the frames written (windows see no later frame).
            values = reference[name][:frames]
            bound = ARRAY_BOUND * (values.max() - values.min())
            self.assertLessEqual(np.abs(decoded[name] - values).max(), bound * (1 + 1e-6), name)

    def test_a_full_run_writes_every_step_window_by_window(self):
        rc, output, path, ref = simulate("full")
        self.assertEqual(rc, 0, output)
        windows = -(-STEPS // WINDOW)
        self.assertIn("holds %d windows" % windows, output)
        rc, said, decoded = read_back(path)
        self.assertEqual(rc, 0, said)
        self.assertNotIn("incomplete", said)
        self.check_frames(decoded, np.load(ref), STEPS)
        raw = np.load(ref)["points"].nbytes
        self.assertLess(os.path.getsize(path), raw / 2)  # smaller than the float32 points alone

    def test_a_run_that_stops_keeps_the_windows_it_completed(self):
        # Stopped at the step that fills window 1, and inside window 3: the
        # file holds the complete windows, the last one's step included.
        for stop, kept in ((WINDOW, WINDOW), (2 * WINDOW + 1, 2 * WINDOW)):
            rc, output, path, ref = simulate("stopped%d" % stop, "--stop-after", str(stop))
            self.assertEqual(rc, 3, output)
            rc, said, decoded = read_back(path)
            self.assertEqual(rc, 0, said)
            self.assertNotIn("incomplete", said)
            self.check_frames(decoded, np.load(ref), kept)

    def test_a_file_cut_inside_its_last_window_reads_the_windows_before(self):
        rc, output, path, ref = simulate("cut")
        self.assertEqual(rc, 0, output)
        data = read(path)
        # Where the last window starts: the file of the first three windows
        # is that of a run stopped after 12 steps, less its end chunk.
        rc, output, before, _ = simulate("cut12", "--stop-after", str(3 * WINDOW))
        self.assertEqual(rc, 3, output)
        start = os.path.getsize(before) - 16
        self.assertEqual(read(before)[:start], data[:start])
        cut = os.path.join(WORK, "cut_inside.agc")
        with open(cut, "wb") as out:
            out.write(data[: (start + len(data)) // 2])
        rc, said, decoded = read_back(cut)
        self.assertEqual(rc, 0, said)
        self.assertIn("is incomplete", said)
        self.assertIn("inside block 4", said)
        self.check_frames(decoded, np.load(ref), 3 * WINDOW)


# A pvpython loop appending steps of a waving 5 x 5 grid by hand (no
# Catalyst): step `bad` has a non-finite point.
APPEND_LOOP = """
import math, sys
from paraview import simple
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkPolyData, vtkCellArray
path, window, steps, bad, method = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
grid = vtkPolyData()
cells = vtkCellArray()
for i in range(4):
    for j in range(4):
        a = 5 * i + j
        cells.InsertNextCell(3, [a, a + 5, a + 6])
        cells.InsertNextCell(3, [a, a + 6, a + 1])
grid.SetPolys(cells)
producer = simple.TrivialProducer()
producer.GetClientSideObject().SetOutput(grid)
writer = simple.CreateWriter(path, producer, AppendSteps=1, FramesPerWindow=window, Method=method)
for step in range(steps):
    points = vtkPoints()
    for i in range(5):
        for j in range(5):
            z = float("nan") if step == bad and i == 2 else 0.1 * math.sin(0.7 * step + i + 0.5 * j)
            points.InsertNextPoint(i, j, z)
    grid.SetPoints(points)
    grid.Modified()
    producer.MarkModified(producer)
    writer.UpdatePipeline(0.5 * step)
    writer.UpdatePropertyInformation()
    print("STEP", step, "WINDOWS", writer.GetPropertyValue("NumberOfWindowsAppended"), flush=True)
writer.InvokeCommand("FinishAppending")
writer.UpdatePropertyInformation()
print("FINISHED", writer.GetPropertyValue("NumberOfWindowsAppended"), int(writer.GetPropertyValue("CompressedBytes")))
"""


def append_by_hand(name, window, steps, bad=-1, method="PCA"):
    script = os.path.join(WORK, "append_loop.py")
    with open(script, "w") as out:
        out.write(APPEND_LOOP)
    path = os.path.join(WORK, name + ".agc")
    done = subprocess.run([os.environ["ANIMGC_LAUNCHER"], script, path, str(window), str(steps), str(bad), method],
                          capture_output=True, text=True, timeout=300)
    return done.returncode, done.stdout + done.stderr, path


class AppendingByHand(unittest.TestCase):
    def test_windows_appear_as_they_fill_and_the_times_are_the_asked_ones(self):
        rc, output, path = append_by_hand("hand", 3, 7)
        self.assertEqual(rc, 0, output)
        # A window is written with its last step: after steps 2 and 5.
        for step, windows in ((0, 0), (1, 0), (2, 1), (4, 1), (5, 2), (6, 2)):
            self.assertIn("STEP %d WINDOWS %d" % (step, windows), output)
        self.assertIn("FINISHED 3 %d" % os.path.getsize(path), output)
        rc, said, decoded = read_back_points(path)
        self.assertEqual(rc, 0, said)
        np.testing.assert_allclose(decoded["times"], 0.5 * np.arange(7), rtol=0, atol=0)

    def test_a_bad_step_stops_appending_and_keeps_the_windows_before(self):
        rc, output, path = append_by_hand("bad", 3, 7, bad=4)
        self.assertIn("stopped at step 4 (t = 2.000000): non-finite coordinate", output)
        self.assertIn("the file keeps the 1 windows written before", output)
        self.assertIn("FINISHED 1", output)
        rc, said, decoded = read_back_points(path)
        self.assertEqual(rc, 0, said)
        np.testing.assert_allclose(decoded["times"], [0.0, 0.5, 1.0], rtol=0, atol=0)

    def test_settings_that_cannot_append_are_named(self):
        rc, output, path = append_by_hand("nowindow", 0, 2)
        self.assertIn("appending steps needs FramesPerWindow", output)
        self.assertFalse(os.path.exists(path))
        rc, output, path = append_by_hand("mopca", 2, 2, method="M-OPCA")
        self.assertIn("M-OPCA and G-PCA code every block of the file together", output)
        self.assertFalse(os.path.exists(path))


def read_back_points(path):
    """The file's times through ParaView's reader in a fresh pvpython."""
    code = (
        "from paraview import simple\n"
        "r = simple.AnimGCReader(FileName=%r)\n"
        "print('TIMES', list(r.TimestepValues) if hasattr(r.TimestepValues, '__len__') else [r.TimestepValues])\n"
    ) % path
    rc, output = animgc_test.run_pvpython(code)
    times = None
    for line in output.splitlines():
        if line.startswith("TIMES "):
            times = ast.literal_eval(line[6:])
    return rc, output, {"times": np.asarray(times)}


if __name__ == "__main__":
    animgc_test.main()
