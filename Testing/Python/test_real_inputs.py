"""Simulation outputs from the writers solvers use, opened by ParaView's own
readers as the GUI opens them, written to .agc and read back: the same data
type and tree (block names, an assembly), every frame with the source's
point and cell counts, lossless arrays bit-exact, every float value within
its bound, static points bit-exact (issue 30)."""
import json
import os
import subprocess
import unittest

import numpy as np
import animgc_test
from animgc_tools import solver_outputs, trees
from paraview import simple

WORK = animgc_test.workdir()
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ARRAY_BOUND = 1e-4  # the writer's default ArrayErrorBound, relative to each array's range


def meshio_case(kind):
    return solver_outputs.write_meshio_case_in_venv(kind, os.path.join(WORK, "meshio-" + kind))


def frames(proxy):
    """Deep copies of the reader's output at each of its time steps."""
    times = list(proxy.TimestepValues) if proxy.TimestepValues else [0.0]
    out = []
    for t in times:
        proxy.UpdatePipeline(t)
        data = proxy.GetClientSideObject().GetOutputDataObject(0)
        copy = data.NewInstance()
        copy.DeepCopy(data)
        out.append(copy)
    return times, out


CLI = os.path.join(os.path.dirname(os.environ["ANIMGC_LAUNCHER"]), "animgc")
PVBATCH_WRITE = '''
import sys
from paraview import simple
files = sys.argv[3:]
simple.SaveData(sys.argv[1], proxy=simple.OpenDataFile(files if len(files) > 1 else files[0]),
                MaxVertexError=float(sys.argv[2]))
'''


def cli(*args):
    done = subprocess.run([CLI] + list(args), capture_output=True, text=True, timeout=600)
    return done.returncode, done.stdout, done.stderr


class RealInputs(unittest.TestCase):
    def check_file(self, source, agc, static=False, vertex_error=None):
        """The checks of round_trip on a file written by someone else (the CLI, pvbatch)."""
        return self.round_trip(source, None, static=static, written=agc, MaxVertexError=vertex_error)

    def round_trip(self, source, name, static=False, written=None, cli_input=None, **settings):
        """Writes source to name.agc with SaveData and checks the decoded file
        against it frame by frame and block by block. static: the source's
        points are the same in every frame (two or more), and so must the
        decoded ones be, bit for bit; otherwise they are within MaxVertexError,
        set to 1e-3 of the first frame's extent."""
        times, original = frames(source)
        static = static and len(original) > 1
        extent = max(np.ptp(trees.points(leaf), axis=0).max() for _, leaf in trees.leaves(original[0])
                     if leaf is not None and not isinstance(leaf, str) and leaf.GetNumberOfPoints())
        if not static and settings.get("MaxVertexError") is None:
            settings["MaxVertexError"] = 1e-3 * extent
        if written:
            agc = written
        else:
            agc = os.path.join(WORK, name + ".agc")
            simple.SaveData(agc, proxy=source, **settings)
        if cli_input:
            # The command line opens the input as the GUI does: the same file.
            by_cli = os.path.join(WORK, name + "-cli.agc")
            options = [a for k, v in settings.items() for a in ("--set", "%s=%r" % (k, v))]
            rc, out, err = cli("compress", cli_input, by_cli, *options)
            self.assertEqual(rc, 0, err)
            self.assertEqual(open(by_cli, "rb").read(), open(agc, "rb").read(), name + ": the CLI's file differs")
        decoded_proxy = simple.OpenDataFile(agc)
        decoded_times, decoded = frames(decoded_proxy)
        simple.Delete(decoded_proxy)
        self.assertEqual(decoded_times, times if len(times) > 1 else decoded_times)
        self.assertEqual(len(decoded), len(original))
        # Each array's bound is relative to its range over the whole sequence.
        ranges = {}
        for frame in original:
            for _, leaf in trees.leaves(frame):
                if leaf is None or isinstance(leaf, str):
                    continue
                for key, values in trees.arrays(leaf).items():
                    if values.dtype.kind == "f" and values.size:
                        low, high = ranges.get(key, (np.inf, -np.inf))
                        finite = values[np.isfinite(values)]
                        if finite.size:
                            ranges[key] = (min(low, finite.min()), max(high, finite.max()))
        first_points = None
        for f, (a, b) in enumerate(zip(original, decoded)):
            self.assertEqual(b.GetClassName(), a.GetClassName(), "frame %d" % f)
            leaves_a, leaves_b = trees.leaves(a), trees.leaves(b)
            self.assertEqual([p for p, _ in leaves_b], [p for p, _ in leaves_a], "frame %d: the tree" % f)
            for k, ((path, la), (_, lb)) in enumerate(zip(leaves_a, leaves_b)):
                if la is None or isinstance(la, str):
                    continue
                where = "frame %d, block %d %s" % (f, k, path)
                self.assertEqual(lb.GetNumberOfPoints(), la.GetNumberOfPoints(), where)
                self.assertEqual(lb.GetNumberOfCells(), la.GetNumberOfCells(), where)
                arrays_a, arrays_b = trees.arrays(la), trees.arrays(lb)
                self.assertEqual(sorted(arrays_b), sorted(arrays_a), where)
                for key, va in arrays_a.items():
                    vb = arrays_b[key]
                    self.assertEqual(vb.dtype, va.dtype, "%s %s" % (where, key))
                    self.assertEqual(vb.shape, va.shape, "%s %s" % (where, key))
                    if va.dtype.kind != "f" or key not in ranges:
                        np.testing.assert_array_equal(vb, va, "%s %s" % (where, key))
                        continue
                    low, high = ranges[key]
                    bound = ARRAY_BOUND * (high - low)
                    error = np.abs(vb.astype(np.float64) - va.astype(np.float64))
                    self.assertLessEqual(np.nanmax(error, initial=0.0), bound * (1 + 1e-6) + 1e-300, "%s %s" % (where, key))
                pa, pb = trees.points(la), trees.points(lb)
                if static:
                    np.testing.assert_array_equal(pb, pa, where + ": static points")
                else:
                    bound = settings["MaxVertexError"]
                    self.assertLessEqual(np.linalg.norm(pb - pa, axis=1).max(initial=0.0), bound * (1 + 1e-6), where)
            if static:
                current = [trees.points(leaf) for _, leaf in leaves_a if leaf is not None and not isinstance(leaf, str)]
                if first_points is None:
                    first_points = current
                for p0, p in zip(first_points, current):
                    np.testing.assert_array_equal(p, p0, "the source is not static")
        return decoded

    # ---- Exodus II -------------------------------------------------------

    def test_exodus_vtk_writer_ioss_and_legacy_reader(self):
        path = solver_outputs.write_vtk_case("exodus", os.path.join(WORK, "vtk-exodus"))
        ioss = simple.OpenDataFile(path)
        self.assertEqual(ioss.GetXMLName(), "IOSSReader")
        decoded = self.round_trip(ioss, "exodus-ioss", static=True, cli_input=path)
        self.assertEqual(decoded[0].GetClassName(), "vtkPartitionedDataSetCollection")
        names = [decoded[0].GetMetaData(i).Get(decoded[0].NAME()) for i in range(decoded[0].GetNumberOfPartitionedDataSets())]
        self.assertEqual(names[:2], ["block_1", "block_2"])
        self.assertIsNotNone(decoded[0].GetDataAssembly())
        legacy = simple.ExodusIIReader(FileName=path)
        decoded = self.round_trip(legacy, "exodus-legacy", static=True)
        self.assertEqual(decoded[0].GetClassName(), "vtkMultiBlockDataSet")

    def test_exodus_deforming(self):
        path = solver_outputs.write_vtk_case("exodus-deforming", os.path.join(WORK, "vtk-exodus-deforming"))
        self.round_trip(simple.OpenDataFile(path), "exodus-deforming", cli_input=path)

    # ---- XDMF (FEniCS's layout) -------------------------------------------

    def test_xdmf_time_series(self):
        (path,) = meshio_case("xdmf")
        source = simple.OpenDataFile(path)
        self.assertEqual(source.GetXMLName(), "Xdmf3ReaderS")
        self.round_trip(source, "xdmf", static=True, cli_input=path)

    def test_xdmf_p1_dg(self):
        (path,) = meshio_case("xdmf-dg")
        self.round_trip(simple.OpenDataFile(path), "xdmf-dg", static=True, cli_input=path)

    # ---- series of one file per step --------------------------------------

    def test_avs_ucd_series_keeps_its_first_frame(self):
        paths = meshio_case("ucd")
        source = simple.OpenDataFile(paths)
        self.assertEqual(source.GetXMLName(), "AVSucdSeriesReader")
        decoded = self.round_trip(source, "ucd", cli_input=os.path.dirname(paths[0]))
        self.assertGreater(decoded[0].GetNumberOfPoints(), 0)

    def test_legacy_vtk_series(self):
        first = solver_outputs.write_vtk_case("legacy", os.path.join(WORK, "vtk-legacy"))
        folder = os.path.dirname(first)
        series = sorted((p for p in os.listdir(folder) if p.endswith(".vtk")), key=lambda p: int(p[5:-4]))
        self.round_trip(simple.OpenDataFile([os.path.join(folder, p) for p in series]), "legacy", static=True,
                        cli_input=folder)

    def test_pvd_of_vtu_vtp_pvtu_and_the_cli_reading_ahead(self):
        for kind in ("vtu", "vtp", "pvtu"):
            with self.subTest(kind=kind):
                path = solver_outputs.write_vtk_case(kind, os.path.join(WORK, "vtk-" + kind))
                # The CLI reads the series ahead (AnimGCSeriesReader): the same file.
                self.round_trip(simple.OpenDataFile(path), "xml-" + kind, cli_input=path)

    def test_ensight_gold(self):
        path = solver_outputs.write_vtk_case("ensight", os.path.join(WORK, "vtk-ensight"))
        decoded = self.round_trip(simple.OpenDataFile(path), "ensight", static=True, cli_input=path)
        self.assertEqual(decoded[0].GetClassName(), "vtkMultiBlockDataSet")

    # ---- structured grids -------------------------------------------------

    def test_image_rectilinear_structured(self):
        for kind in ("vti", "vtr", "vts"):
            with self.subTest(kind=kind):
                path = solver_outputs.write_vtk_case(kind, os.path.join(WORK, "vtk-" + kind))
                decoded = self.round_trip(simple.OpenDataFile(path), "grid-" + kind, static=kind != "vts", cli_input=path)
                self.assertEqual(decoded[0].GetExtent(), (0, 11, 0, 8, 0, 4))

    # ---- the command line and pvbatch --------------------------------------

    def test_cli_takes_a_folder_of_any_series_and_shows_the_blocks(self):
        paths = meshio_case("ucd")
        folder = os.path.dirname(paths[0])
        agc = os.path.join(WORK, "ucd-cli.agc")
        rc, out, err = cli("compress", folder, agc, "--set", "MaxVertexError=0.001")
        self.assertEqual(rc, 0, err)
        self.check_file(simple.OpenDataFile(paths), agc, vertex_error=0.001)
        exodus = solver_outputs.write_vtk_case("exodus", os.path.join(WORK, "cli-exodus"))
        agc = os.path.join(WORK, "exodus-cli.agc")
        rc, out, err = cli("compress", exodus, agc)
        self.assertEqual(rc, 0, err)
        self.check_file(simple.OpenDataFile(exodus), agc, static=True)
        rc, out, err = cli("info", agc)
        self.assertEqual(rc, 0, err)
        self.assertIn("vtkPartitionedDataSetCollection", out)
        self.assertIn("vtkPartitionedDataSet 'block_1'", out)
        self.assertIn("points: the same in every frame, stored once exactly", out)
        rc, out, err = cli("info", agc, "--json")
        tree = json.loads(out)["blocks"][0]["tree"]
        self.assertEqual([c["name"] for c in tree["children"]][:2], ["block_1", "block_2"])
        # compare measures the blocks as one mesh and names them; the fixed mesh is exact.
        rc, out, err = cli("compare", exodus, agc, "--json")
        self.assertEqual(rc, 0, err)
        metrics = json.loads(out)
        self.assertEqual(metrics["Blocks"], ["/Root/block_1", "/Root/block_2"])
        self.assertEqual(metrics["MaxError"], 0.0)
        self.assertGreater(metrics["TemperatureMaxRelativeError"], 0.0)  # lossy, and within the bound of its range
        self.assertLessEqual(metrics["TemperatureMaxRelativeError"], ARRAY_BOUND * (1 + 1e-6))

    def test_pvbatch_two_processes(self):
        # A reader that is not parallel gives every point to the first
        # process: no global ids are needed then. The fixed mesh is stored
        # once, exactly, as in a serial run; a deforming one within MaxVertexError.
        for kind, static in (("legacy", True), ("vtu", False)):
            with self.subTest(kind=kind):
                first = solver_outputs.write_vtk_case(kind, os.path.join(WORK, "mpi-" + kind))
                if kind == "legacy":
                    folder = os.path.dirname(first)
                    files = [os.path.join(folder, "heat_%d.vtk" % k) for k in range(len(os.listdir(folder)))]
                else:
                    files = [first]
                agc = os.path.join(WORK, kind + "-mpi.agc")
                animgc_test.run_mpi(self, PVBATCH_WRITE, agc, 0 if static else 1e-4, *files)
                self.check_file(simple.OpenDataFile(files if len(files) > 1 else files[0]), agc, static=static,
                                vertex_error=None if static else 1e-4)

    # ---- files of other programs (../shared/data/real) ---------------------

    def test_shared_real_files(self):
        for parts, static in ((("ensight-blow2", "blow2_bin.case"), False),
                              (("pvd-dual-sphere", "dualSphereAnimation.pvd"), False),
                              (("exodus-small", "box-noglom.ex2"), True),
                              (("exodus-small", "coarseGrid.e"), True)):
            with self.subTest(file=parts[-1]):
                path = animgc_test.shared_data("real", *parts)
                self.round_trip(simple.OpenDataFile(path), parts[-1].split(".")[0], static=static, cli_input=path)


if __name__ == "__main__":
    animgc_test.main()
