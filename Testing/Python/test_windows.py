"""Windows of frames (issue 32): SaveData with FramesPerWindow or a
MemoryBudget writes a file of one block per window, encoded while the time
steps are read. The plate simulation of ../shared/data comes back with
every time value, every array value within its bound (a relative bound is
resolved over the frames up to each window's end, so it is recomputed here
from that range), the same bytes from the command line, and as many windows as the
budget allows; an animation's vertices stay within MaxVertexError in every
window, and the progress bar only moves forward."""
import builtins
import os
import subprocess
import unittest
import zlib

import numpy as np
import animgc
import animgc_test
from paraview import servermanager, simple
from vtkmodules.util import numpy_support

WORK = animgc_test.workdir()


def values(proxy, times, association, name):
    """animgc_test.array_over_time in float64 (the errors are taken in it)."""
    return animgc_test.array_over_time(proxy, times, association, name).astype(np.float64)


def window_lengths(agc):
    return [block["frames"] for block in animgc.info(agc)["blocks"]]


class Windows(unittest.TestCase):
    def test_plate_in_windows(self):
        pvd = animgc_test.shared_data("plate", "plate.pvd")
        source = simple.OpenDataFile(pvd)
        times = list(source.TimestepValues)
        frames = len(times)
        agc = os.path.join(WORK, "plate-windows.agc")
        simple.SaveData(agc, proxy=source, FramesPerWindow=40)
        expected = [40] * (frames // 40) + ([frames % 40] if frames % 40 else [])
        self.assertEqual(window_lengths(agc), expected)
        decoded = simple.OpenDataFile(agc)
        self.assertEqual(list(decoded.TimestepValues), times)
        for association, name in [("POINTS", "Displacement"), ("POINTS", "Velocity"), ("POINTS", "Temperature"),
                                  ("CELLS", "VonMises")]:
            original = values(source, times, association, name)
            restored = values(decoded, times, association, name)
            first = 0
            for length in expected:
                window, seen = slice(first, first + length), original[:first + length]
                bound = 1e-4 * (seen.max() - seen.min())
                error = np.abs(restored[window] - original[window]).max()
                self.assertLessEqual(error, bound, "%s, frames %d-%d" % (name, first, first + length - 1))
                first += length
        # The command line passes the same setting: the same bytes.
        cli = os.path.join(WORK, "plate-cli.agc")
        subprocess.run([os.path.join(os.path.dirname(os.environ["ANIMGC_LAUNCHER"]), "animgc"), "compress", pvd, cli,
                        "--frames-per-window", "40"], check=True, capture_output=True)
        with open(agc, "rb") as a, open(cli, "rb") as b:
            self.assertEqual(a.read(), b.read())
        one = os.path.join(WORK, "plate-one.agc")
        simple.SaveData(one, proxy=source)
        self.assertEqual(window_lengths(one), [frames])
        print("plate: %d bytes in windows of 40 frames, %d in one block" % (os.path.getsize(agc), os.path.getsize(one)))

    def test_sharing_a_sequence_one_window_holds_reads_it_once(self):
        # ShareCoefficients where the budget holds the whole cow: no window
        # to share with, so the writer sweeps the steps once (counted by a
        # filter between the reader and the writer) and writes the file it
        # writes without ShareCoefficients; with windows it sweeps twice.
        source = simple.OpenDataFile(animgc_test.shared_data("cow", "cow.pvd"))
        steps = len(source.TimestepValues)
        counted = simple.ProgrammableFilter(Input=source)
        counted.CopyArrays = 0
        counted.Script = ("import builtins\nbuiltins.animgc_test_executions += 1\n"
                          "self.GetOutputDataObject(0).ShallowCopy(self.GetInputDataObject(0, 0))")

        def executions(output, **properties):
            builtins.animgc_test_executions = 0
            animgc.compress(counted, os.path.join(WORK, output), method="PCA", target_kg=0.5, **properties)
            return builtins.animgc_test_executions

        # One sweep, and at most the pipeline's update before it.
        self.assertLessEqual(executions("cow-fits-sharing.agc", ShareCoefficients=1), steps + 1)
        self.assertLessEqual(executions("cow-fits.agc"), steps + 1)
        with open(os.path.join(WORK, "cow-fits-sharing.agc"), "rb") as a, \
                open(os.path.join(WORK, "cow-fits.agc"), "rb") as b:
            self.assertEqual(a.read(), b.read())
        self.assertGreaterEqual(executions("cow-fits-windows.agc", ShareCoefficients=1, FramesPerWindow=50), 2 * steps)
        simple.Delete(counted)

    def test_windows_sharing_the_first_ones_coefficients(self):
        # ShareCoefficients: the writer sweeps the steps twice, the windows
        # after the first code no coefficients (GPCS), and the KG target
        # holds over the file, measured here on what the reader outputs.
        pvd = animgc_test.shared_data("cow", "cow.pvd")
        source = simple.OpenDataFile(pvd)
        times = list(source.TimestepValues)
        alone, shared = os.path.join(WORK, "cow-windows.agc"), os.path.join(WORK, "cow-shared.agc")
        animgc.compress(pvd, alone, method="PCA", target_kg=0.5, FramesPerWindow=50)
        seen = []
        figures = animgc.compress(pvd, shared, method="PCA", target_kg=0.5, FramesPerWindow=50, ShareCoefficients=1,
                                  progress=seen.append)
        self.assertTrue(figures["TargetMet"])
        self.assertEqual(seen, sorted(seen))
        types = [c["type"] for c in animgc.info(shared)["chunks"]]
        windows = -(-len(times) // 50)
        self.assertEqual((types.count("GPCA"), types.count("GPCS")), (1, windows - 1))
        self.assertNotIn("GPCS", [c["type"] for c in animgc.info(alone)["chunks"]])
        self.assertLess(os.path.getsize(shared), 0.75 * os.path.getsize(alone))
        # Issue 32's bound: windows within 5 % of one block at the same KG target.
        one = os.path.join(WORK, "cow-one.agc")
        animgc.compress(pvd, one, method="PCA", target_kg=0.5)
        self.assertEqual(window_lengths(one), [len(times)])
        self.assertLess(os.path.getsize(shared), 1.05 * os.path.getsize(one))
        original = values(source, times, "POINTS", None)
        restored = values(simple.OpenDataFile(shared), times, "POINTS", None)
        centred = original - original.mean(axis=1, keepdims=True)
        kg = 100.0 * np.sqrt(((restored - original) ** 2).sum() / (centred ** 2).sum())
        self.assertLessEqual(kg, 0.5)
        self.assertAlmostEqual(figures["KGError"], kg, delta=1e-4)
        # The command line's flag: the same bytes.
        cli = os.path.join(WORK, "cow-shared-cli.agc")
        subprocess.run([os.path.join(os.path.dirname(os.environ["ANIMGC_LAUNCHER"]), "animgc"), "compress", pvd, cli,
                        "--method", "PCA", "--target-kg", "0.5", "--frames-per-window", "50", "--share-coefficients"],
                       check=True, capture_output=True)
        with open(shared, "rb") as a, open(cli, "rb") as b:
            self.assertEqual(a.read(), b.read())
        print("cow, PCA at KG 0.5 %%, windows of 50: %d bytes sharing, %d on their own, %d in one block" %
              (os.path.getsize(shared), os.path.getsize(alone), os.path.getsize(one)))

    def test_memory_budget_sets_the_window(self):
        pvd = animgc_test.shared_data("plate", "plate.pvd")
        source = simple.OpenDataFile(pvd)
        source.UpdatePipeline(source.TimestepValues[0])
        data = servermanager.Fetch(source)
        data = data.GetBlock(0) if data.IsA("vtkMultiBlockDataSet") else data
        # A frame's raw bytes: its points and every point, cell and field array.
        frame_bytes = numpy_support.vtk_to_numpy(data.GetPoints().GetData()).nbytes
        for attributes in (data.GetPointData(), data.GetCellData(), data.GetFieldData()):
            for a in range(attributes.GetNumberOfArrays()):
                array = attributes.GetArray(a)
                if array is not None:
                    frame_bytes += numpy_support.vtk_to_numpy(array).nbytes
        # Room for 50.5 frames at 7 bytes per raw byte: windows of 50.
        budget = 7.0 * frame_bytes * 50.5 / 2 ** 20
        agc = os.path.join(WORK, "plate-budget.agc")
        simple.SaveData(agc, proxy=source, MemoryBudget=budget)
        frames = len(source.TimestepValues)
        self.assertEqual(window_lengths(agc), [50] * (frames // 50) + ([frames % 50] if frames % 50 else []))

    def test_animation_within_max_vertex_error(self):
        pvd = animgc_test.shared_data("horse-gallop", "horse-gallop.pvd")
        source = simple.OpenDataFile(pvd)
        times = list(source.TimestepValues)
        agc = os.path.join(WORK, "horse.agc")
        bound = 1e-3
        seen = []
        figures = animgc.compress(pvd, agc, max_error=bound, FramesPerWindow=16, progress=seen.append)
        self.assertTrue(figures["TargetMet"])
        # Windows are encoded during the sweep: the bar moves forward only.
        self.assertEqual(seen, sorted(seen))
        self.assertGreater(len(set(seen)), len(times) // 2)
        lengths = window_lengths(agc)
        self.assertEqual(sum(lengths), len(times))
        self.assertEqual(len(lengths), -(-len(times) // 16))
        original = values(source, times, "POINTS", None)
        restored = values(simple.OpenDataFile(agc), times, "POINTS", None)
        distance = np.sqrt(((restored - original) ** 2).sum(axis=2)).max()
        self.assertLessEqual(distance, bound)
        self.assertAlmostEqual(figures["MaxError"], distance, delta=1e-6 * bound)
        # The Animation Compression filter streams the same windows: the same points.
        shown = simple.AnimationCompression(Input=source, MaxVertexError=bound, FramesPerWindow=16)
        last = [len(times) - 1]
        np.testing.assert_array_equal(values(shown, [times[-1]], "POINTS", None), restored[last])

    def test_a_corrupt_later_window_fails_when_its_frames_are_asked_for(self):
        # The reader decodes a window's geometry when a frame of it is asked
        # for: a file whose last window's geometry chunk is cut short (under
        # a valid CRC) opens and shows its first frames, then names the block.
        pvd = animgc_test.shared_data("horse-gallop", "horse-gallop.pvd")
        good = os.path.join(WORK, "horse_windows.agc")
        animgc.compress(pvd, good, FramesPerWindow=16)
        with open(good, "rb") as f:
            data = f.read()
        chunks, offset = [], 12
        while offset < len(data):
            kind, size = data[offset:offset + 4], int.from_bytes(data[offset + 4:offset + 12], "little")
            chunks.append((kind, data[offset + 12:offset + 12 + size]))
            offset += 16 + size
        last = max(i for i, (kind, _) in enumerate(chunks) if kind in (b"CPCA", b"GPCA"))
        blocks = sum(kind in (b"HEAD", b"BLCK") for kind, _ in chunks)
        out = bytearray(data[:12])
        for i, (kind, payload) in enumerate(chunks):
            if i == last:
                payload = payload[: len(payload) // 2]
            chunk = kind + len(payload).to_bytes(8, "little") + payload
            crc = zlib.crc32(chunk, zlib.crc32(data[:12]) if i == 0 else 0)
            out += chunk + crc.to_bytes(4, "little")
        bad = os.path.join(WORK, "horse_corrupt_window.agc")
        with open(bad, "wb") as f:
            f.write(out)
        code = (
            "from paraview import simple, servermanager\n"
            "r = simple.AnimGCReader(FileName=%r)\n"
            "times = r.TimestepValues\n"
            "r.UpdatePipeline(times[0])\n"
            "print('FIRST', servermanager.Fetch(r).GetNumberOfPoints(), flush=True)\n"
            "r.UpdatePipeline(times[-1])\n"
            "print('LAST', r.GetDataInformation().GetNumberOfPoints(), flush=True)\n"
        ) % bad
        rc, output = animgc_test.run_pvpython(code)
        self.assertEqual(rc, 0, output)
        self.assertRegex(output, r"FIRST [1-9][0-9]*")
        self.assertIn("Cannot read block %d (frames from " % (blocks - 1), output)
        self.assertIn("GPCA" if b"GPCA" in (k for k, _ in chunks) else "CPCA", output)
        self.assertIn("LAST 0", output)


if __name__ == "__main__":
    unittest.main()
