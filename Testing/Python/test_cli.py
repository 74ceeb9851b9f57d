"""The animgc command line: every subcommand on the generated sample and on
cow, its exit codes, bad arguments, missing files and a gap in a numbered
series."""
import glob
import json
import os
import re
import shutil
import subprocess
import tempfile
import unittest

import animgc_test
from animgc_tools import sample

WORK = animgc_test.workdir()
CLI = os.path.join(os.path.dirname(os.environ["ANIMGC_LAUNCHER"]), "animgc")
SAMPLE = sample.write_sample(os.path.join(WORK, "sample"), frames=24, resolution=40)


def animgc(*args):
    """Runs the CLI with a temporary directory of its own, which it must
    leave empty (OBJ frames and rd files go through scratch directories)."""
    scratch = tempfile.mkdtemp(dir=WORK, prefix="tmp-")
    done = subprocess.run([CLI] + list(args), capture_output=True, text=True, timeout=600,
                          env=dict(os.environ, TMPDIR=scratch))
    assert not os.listdir(scratch), ("left in the temporary directory", args, os.listdir(scratch))
    os.rmdir(scratch)
    return done.returncode, done.stdout, done.stderr


class CommandLine(unittest.TestCase):
    def test_compress_info_decompress_compare_on_the_sample(self):
        agc = os.path.join(WORK, "sample.agc")
        # The whole file's rate: the per-frame Temperature array, stored
        # exactly here, alone takes about 9 of the 12 bits.
        rc, out, err = animgc("compress", SAMPLE, agc, "--target-bpvf", "12", "--array-error-bound", "0", "--json")
        self.assertEqual(rc, 0, err)
        figures = json.loads(out)
        self.assertIn("compress 100 %", err)  # progress on stderr
        self.assertEqual(figures["CompressedBytes"], os.path.getsize(agc))
        self.assertTrue(figures["TargetMet"])
        self.assertLessEqual(figures["BitsPerVertexFrame"], 12.0)
        self.assertGreater(figures["BitsPerVertexFrame"], 12.0 * 0.97)

        rc, out, err = animgc("info", agc, "--json")
        self.assertEqual(rc, 0, err)
        info = json.loads(out)
        self.assertEqual(info["file_bytes"], os.path.getsize(agc))
        self.assertEqual(info["frames"], 24)
        self.assertEqual([round(t, 9) for t in info["times"]], [round(0.1 * f, 9) for f in range(24)])
        self.assertEqual(info["blocks"][0]["points"], 40 * 38 + 2)  # vtkSphereSource: 2 poles + rings
        self.assertEqual(info["blocks"][0]["method"], "S-CPCA")
        self.assertEqual({a["name"] for a in info["blocks"][0]["arrays"]}, {"Temperature", "Region", "Label"})
        # The chunks follow each other and stay inside the file.
        ends = [c["offset"] + c["bytes"] for c in info["chunks"]]
        self.assertEqual([c["type"] for c in info["chunks"]][:2], ["HEAD", "TOPO"])
        self.assertTrue(all(a < b["offset"] for a, b in zip(ends, info["chunks"][1:])))
        self.assertLessEqual(ends[-1], info["file_bytes"])
        rc, text, err = animgc("info", agc)
        self.assertEqual(rc, 0, err)
        self.assertIn("24 frames", text)
        self.assertIn("per frame", text)  # Temperature

        pvd = os.path.join(WORK, "restored", "restored.pvd")
        rc, out, err = animgc("decompress", agc, pvd)
        self.assertEqual(rc, 0, err)
        self.assertEqual(len(re.findall("<DataSet ", open(pvd).read())), 24)

        rc, out, err = animgc("compare", SAMPLE, pvd, "--json")
        self.assertEqual(rc, 0, err)
        metrics = json.loads(out)
        # The restored series holds the reader's output, so its error is the
        # file's; compress reports what the encoder measured on its own
        # decode (before the reader rounds to float32: 1e-6 apart at most).
        self.assertNotIn("STED", figures)
        for key in ("KGError", "KGErrorTemporalMean", "MaxError", "RMS"):
            self.assertAlmostEqual(metrics[key], figures[key], delta=1e-6 * figures[key], msg=key)
        self.assertGreater(metrics["KGError"], 0.0)
        rc, out, err = animgc("compress", SAMPLE, agc, "--target-bpvf", "12", "--array-error-bound", "0", "--json",
                              "--all-metrics")
        self.assertEqual(rc, 0, err)
        everything = json.loads(out)
        self.assertEqual(everything["STED"], metrics["STED"])
        self.assertEqual(everything["KGError"], metrics["KGError"])
        rc, out, err = animgc("compare", SAMPLE, SAMPLE, "--json")
        self.assertEqual(rc, 0, err)
        self.assertEqual(json.loads(out)["KGError"], 0.0)

    def test_array_flags(self):
        agc = os.path.join(WORK, "arrays.agc")
        rc, out, err = animgc("compress", SAMPLE, agc, "--array-error", "Temperature=0.05", "--json")
        self.assertEqual(rc, 0, err)
        rc, out, err = animgc("info", agc, "--json")
        arrays = {a["name"]: a for a in json.loads(out)["blocks"][0]["arrays"]}
        self.assertEqual((arrays["Temperature"]["coding"], arrays["Temperature"]["error_bound"]), ("bounded", 0.05))
        self.assertEqual(arrays["Label"]["coding"], "exact")  # an integer array
        rc, text, err = animgc("info", agc)
        self.assertIn("Temperature, 1 components, per frame, within 0.05", text)
        rc, out, err = animgc("compress", SAMPLE, agc, "--lossless-array", "Temperature", "--json")
        self.assertEqual(rc, 0, err)
        rc, out, err = animgc("info", agc, "--json")
        self.assertEqual({a["name"]: a["coding"] for a in json.loads(out)["blocks"][0]["arrays"]}["Temperature"], "exact")
        for bad, message in ((["--array-error", "Temperature=abc"], "--array-error wants NAME=VALUE with a number"),
                             (["--array-error", "Temperature=0"], "a name and a positive bound"),
                             (["--array-error-bound", "-1"], "must be 0 or more")):
            rc, out, err = animgc("compress", SAMPLE, os.path.join(WORK, "bad.agc"), *bad)
            self.assertEqual(rc, 1, (bad, err))
            self.assertIn(message, err)
            self.assertFalse(os.path.exists(os.path.join(WORK, "bad.agc")))

    def test_threads_give_the_same_file(self):
        files = []
        for threads in ("1", "3"):
            agc = os.path.join(WORK, "threads-%s.agc" % threads)
            rc, out, err = animgc("compress", SAMPLE, agc, "--threads", threads, "--json")
            self.assertEqual(rc, 0, err)
            files.append(open(agc, "rb").read())
        self.assertEqual(files[0], files[1])
        rc, out, err = animgc("compress", SAMPLE, os.path.join(WORK, "bad.agc"), "--threads", "many")
        self.assertEqual(rc, 1, err)

    def test_a_pvd_is_read_ahead_into_the_same_file(self):
        # The CLI reads a .pvd of VTK XML files on every core (AnimGCSeriesReader):
        # the file is the one ParaView's own PVD reader gives.
        from paraview import simple

        self.assertTrue(SAMPLE.endswith(".pvd"))
        agc = os.path.join(WORK, "ahead.agc")
        rc, out, err = animgc("compress", SAMPLE, agc)
        self.assertEqual(rc, 0, err)
        reference = os.path.join(WORK, "pvd-reader.agc")
        simple.SaveData(reference, proxy=simple.PVDReader(FileName=SAMPLE))
        self.assertEqual(open(agc, "rb").read(), open(reference, "rb").read())

    def test_numbered_frames_and_a_gap(self):
        frames = os.path.join(WORK, "frames")
        os.makedirs(frames)
        for f, path in enumerate(sorted(glob.glob(os.path.join(WORK, "sample", "sample_*.vtp")))[:5]):
            shutil.copy(path, os.path.join(frames, "frame_%04d.vtp" % (f + 1)))
        rc, out, err = animgc("compress", frames, os.path.join(WORK, "frames.agc"), "--json")
        self.assertEqual(rc, 0, err)
        rc, out, err = animgc("info", os.path.join(WORK, "frames.agc"), "--json")
        self.assertEqual(json.loads(out)["frames"], 5)
        rc, out, err = animgc("compress", os.path.join(frames, "frame_*.vtp"), os.path.join(WORK, "glob.agc"))
        self.assertEqual(rc, 0, err)
        # OBJ (whose ParaView reader takes one file) and PLY frames of the same surfaces.
        from vtkmodules.vtkIOGeometry import vtkOBJWriter
        from vtkmodules.vtkIOPLY import vtkPLYWriter
        from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

        for extension, writer_type in (("obj", vtkOBJWriter), ("ply", vtkPLYWriter)):
            folder = os.path.join(WORK, extension)
            os.makedirs(folder)
            for f in range(1, 4):
                reader = vtkXMLPolyDataReader()
                reader.SetFileName(os.path.join(frames, "frame_%04d.vtp" % f))
                reader.Update()
                writer = writer_type()
                writer.SetFileName(os.path.join(folder, "frame_%04d.%s" % (f, extension)))
                writer.SetInputData(reader.GetOutput())
                writer.Write()
            agc = os.path.join(WORK, extension + ".agc")
            rc, out, err = animgc("compress", folder, agc)
            self.assertEqual(rc, 0, err)
            rc, out, err = animgc("info", agc, "--json")
            self.assertEqual(json.loads(out)["frames"], 3, extension)
            self.assertGreaterEqual(json.loads(out)["blocks"][0]["points"], 40 * 38 + 2, extension)
        os.remove(os.path.join(frames, "frame_0003.vtp"))
        rc, out, err = animgc("compress", frames, os.path.join(WORK, "gap.agc"))
        self.assertEqual(rc, 1)
        self.assertIn("frame 3 is missing", err)
        self.assertEqual(len(err.strip().splitlines()), 1, err)
        self.assertFalse(os.path.exists(os.path.join(WORK, "gap.agc")))

    def test_exit_codes_of_user_errors(self):
        agc = os.path.join(WORK, "errors.agc")
        cases = [
            (("compress", os.path.join(WORK, "missing.pvd"), agc), "no such file"),
            (("compress", SAMPLE, agc, "--method", "FOO"), "unknown method 'FOO'"),
            (("compress", SAMPLE, agc, "--target-bpvf", "2", "--target-kg", "1"), "TargetBitsPerVertexFrame or TargetKGError, not both"),
            (("compress", SAMPLE, os.path.join(WORK, "out.vtp")), "must be a .agc file"),
            (("compress", SAMPLE), "required"),
            (("frobnicate",), "invalid choice"),
            (("info", SAMPLE), "bad magic"),
            (("info", os.path.join(WORK, "missing.agc")), "no such file"),
            (("decompress", SAMPLE, os.path.join(WORK, "x.pvd")), "reads a .agc file"),
            (("compare", SAMPLE, os.path.join(WORK, "missing.pvd")), "no such file"),
            (("rd", SAMPLE, "--rates", "one,two"), "--rates takes numbers"),
        ]
        for args, message in cases:
            rc, out, err = animgc(*args)
            self.assertEqual(rc, 1, (args, out, err))
            self.assertIn(message, err, args)
            self.assertNotIn("Traceback", err, args)
        self.assertFalse(os.path.exists(agc))
        with open(os.path.join(WORK, "cut.agc"), "wb") as cut:
            animgc("compress", SAMPLE, os.path.join(WORK, "whole.agc"))
            cut.write(open(os.path.join(WORK, "whole.agc"), "rb").read()[:200])
        rc, out, err = animgc("decompress", os.path.join(WORK, "cut.agc"), os.path.join(WORK, "cut", "cut.pvd"))
        self.assertEqual(rc, 1, err)
        rc, out, err = animgc("--help")
        self.assertEqual(rc, 0)
        for command in ("compress", "decompress", "info", "compare", "rd"):
            self.assertIn(command, out)

    def test_cow_rate_control_and_rd_plot(self):
        cow = animgc_test.shared_data("cow", "cow.pvd")
        agc = os.path.join(WORK, "cow.agc")
        rc, out, err = animgc("compress", cow, agc, "--target-kg", "0.5", "--json")
        self.assertEqual(rc, 0, err)
        figures = json.loads(out)
        self.assertTrue(figures["TargetMet"])
        self.assertLessEqual(figures["KGError"], 0.5)
        self.assertGreater(figures["KGError"], 0.25)  # the smallest file, not just any below
        png = os.path.join(WORK, "cow-rd.png")
        rc, out, err = animgc("rd", cow, "--methods", "PCA,S-CPCA", "--rates", "1,3", "--png", png, "--json")
        self.assertEqual(rc, 0, err)
        rows = json.loads(out)
        self.assertEqual([(r["Method"], r["TargetBitsPerVertexFrame"]) for r in rows],
                         [("PCA", 1.0), ("PCA", 3.0), ("S-CPCA", 1.0), ("S-CPCA", 3.0)])
        for low, high in ((rows[0], rows[1]), (rows[2], rows[3])):
            self.assertLessEqual(low["BitsPerVertexFrame"], 1.0)
            self.assertLess(high["KGError"], low["KGError"])
        with open(png, "rb") as image:
            self.assertEqual(image.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertGreater(os.path.getsize(png), 10000)


class StartWithDocumentationIndex(unittest.TestCase):
    """The command line's faster start (Python/animgc_start.py) documents
    simple's functions from an index: the same text as ParaView's scan."""

    def test_every_proxy_documented_as_paraview_does(self):
        import animgc_start
        from paraview import servermanager, simple  # simple: the connection

        self.assertIsNotNone(animgc_start.ORIGINAL_DOCUMENTATION, "ParaView's ProxyNamespace changed")
        namespaces = servermanager.ActiveConnection.ProxiesNS
        checked = 0
        for namespace in (namespaces.filters, namespaces.sources, namespaces.writers, namespaces.animation):
            for name in sorted(dir(namespace)):
                self.assertEqual(animgc_start.documentation_from_index(namespace, name),
                                 animgc_start.ORIGINAL_DOCUMENTATION(namespace, name), name)
                checked += 1
            with self.assertRaises(RuntimeError):  # an unknown name fails as in ParaView
                animgc_start.documentation_from_index(namespace, "NoSuchProxyAnywhere")
        self.assertIn("Compresses every time step", animgc_start.documentation_from_index(namespaces.filters, "AnimationCompression"))
        self.assertGreater(checked, 300)


if __name__ == "__main__":
    animgc_test.main()
