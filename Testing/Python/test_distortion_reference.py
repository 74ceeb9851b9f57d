"""Animation Distortion against the plain reference implementation in
reference_metrics.py, on a small mesh with random and smooth distortions,
and on identical and mismatched inputs."""
import math
import unittest

import numpy as np
import animgc_test
import make_distortion_reference
import reference_metrics
from animgc_tools import series
from paraview import simple
from vtkmodules.util import numpy_support

WORK = animgc_test.workdir()
NX, NY, NF = 7, 6, 9


TRIANGLES = make_distortion_reference.triangles(NX, NY)


def waving(nf=NF):
    frames = []
    for f in range(nf):
        t = 0.4 * f
        pts = []
        for j in range(NY):
            for i in range(NX):
                x, y = i / (NX - 1), j / (NY - 1)
                pts.append((x + 0.05 * math.sin(2 * y + t), y, 0.3 * math.sin(3 * x - t) * math.cos(2 * y + 0.5 * t)))
        frames.append(np.array(pts))
    # A static vertex: corner 0 never moves (zero-length temporal edges).
    for fr in frames:
        fr[0] = frames[0][0]
    return frames


def write_series(name, frames):
    return simple.PVDReader(FileName=animgc_test.write_series(WORK, name, frames, TRIANGLES))


class Reference(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.orig_frames = waving()
        rng = np.random.default_rng(5)
        cls.rec_frames = []
        for f, p in enumerate(cls.orig_frames):
            noise = rng.normal(scale=0.004, size=p.shape)
            smooth = 0.01 * np.sin(5 * p[:, [0]] + 0.7 * f) * np.array([[0.3, 1.0, 0.6]])
            cls.rec_frames.append(p + noise + smooth)
        cls.original = write_series("orig", cls.orig_frames)
        cls.reconstructed = write_series("rec", cls.rec_frames)
        cls.expected, cls.fields, cls.frames = reference_metrics.all_metrics(cls.orig_frames, cls.rec_frames, TRIANGLES)

    def check_against(self, distortion, expected, fields, frames_to_check):
        times = list(self.original.TimestepValues)
        for f in frames_to_check:
            mesh = series.fetch(distortion, times[f])
            fd = mesh.GetFieldData()
            for name, value in expected.items():
                got = fd.GetArray(name).GetValue(0)
                if math.isinf(value):
                    self.assertTrue(math.isinf(got), name)
                else:
                    self.assertAlmostEqual(got, value, delta=1e-9 * max(abs(value), 1e-300), msg=name)
            for name, matrix in fields.items():
                got = numpy_support.vtk_to_numpy(mesh.GetPointData().GetArray(name))
                np.testing.assert_allclose(got, matrix[:, f], rtol=1e-9, atol=1e-12, err_msg="%s frame %d" % (name, f))

    def test_every_metric_and_field_matches_the_reference(self):
        d = simple.AnimationDistortion(Original=self.original, Reconstructed=self.reconstructed, ComputeAHD=1)
        self.check_against(d, self.expected, self.fields, (0, 4, NF - 1))

    def test_per_frame_and_metrics_tables(self):
        from paraview import servermanager
        d = simple.AnimationDistortion(Original=self.original, Reconstructed=self.reconstructed, ComputeAHD=1)
        d.UpdatePipeline(0.0)
        metrics = servermanager.Fetch(d, None, None, 1)
        self.assertEqual(metrics.GetNumberOfRows(), 1)
        for name, value in self.expected.items():
            self.assertAlmostEqual(metrics.GetColumnByName(name).GetValue(0), value,
                                   delta=1e-9 * max(abs(value), 1e-300), msg=name)
        per_frame = servermanager.Fetch(d, None, None, 2)
        self.assertEqual(per_frame.GetNumberOfRows(), NF)
        column = lambda name: numpy_support.vtk_to_numpy(per_frame.GetColumnByName(name))
        np.testing.assert_allclose(column("Time"), 0.5 * np.arange(NF))
        np.testing.assert_allclose(column("SpatialEdgeError"), self.frames["SpatialEdgeError"], rtol=1e-9)
        np.testing.assert_allclose(column("TemporalEdgeError"), self.frames["TemporalEdgeError"], rtol=1e-9)
        np.testing.assert_allclose(column("HausdorffDistance"), self.frames["HausdorffDistance"], rtol=1e-12)
        np.testing.assert_allclose(column("STEDSpatial"), self.fields["STEDSpatial"].mean(axis=0), rtol=1e-9)
        self.assertAlmostEqual(column("RMS").mean(), self.expected["ARMS"], delta=1e-12)

    def test_swapped_inputs_follow_each_definition(self):
        expected, fields, _ = reference_metrics.all_metrics(self.rec_frames, self.orig_frames, TRIANGLES)
        expected.pop("AHD")
        d = simple.AnimationDistortion(Original=self.reconstructed, Reconstructed=self.original)
        self.check_against(d, expected, {"VertexError": fields["VertexError"], "AISTEDSpatial": fields["AISTEDSpatial"]},
                           (2,))

    def test_core_reference_file_is_current(self):
        # TestDistortion.cxx checks the Core against this file (to 1e-9): it
        # must be what the reference implementation gives now, the same
        # names and the same values to 1e-12. Not to the last bit: libm's
        # pow and exp take FMA paths on some processors, a unit in the last
        # place apart (DMPD and SPPD differ so between two machines here).
        with open(make_distortion_reference.PATH) as committed:
            old = committed.read().splitlines()
        new = make_distortion_reference.text().splitlines()
        self.assertEqual(len(old), len(new))
        for was, now in zip(old, new):
            was_fields, now_fields = was.split("\t"), now.split("\t")
            self.assertEqual(len(was_fields), len(now_fields), now)
            for a, b in zip(was_fields, now_fields):
                try:
                    x, y = float(a), float(b)
                except ValueError:
                    self.assertEqual(a, b)
                    continue
                self.assertTrue(math.isclose(x, y, rel_tol=1e-12, abs_tol=1e-300), (was, now))

    def test_identical_inputs_give_zero_everywhere(self):
        d = simple.AnimationDistortion(Original=self.original, Reconstructed=self.original)
        times = list(self.original.TimestepValues)
        mesh = series.fetch(d, times[3])
        fd = mesh.GetFieldData()
        for i in range(fd.GetNumberOfArrays()):
            name = fd.GetArrayName(i)
            value = fd.GetArray(i).GetValue(0)
            if name == "SNR":
                self.assertTrue(math.isinf(value))
            elif name != "AISTEDWeight":
                self.assertEqual(value, 0.0, name)
        for name in self.fields:
            self.assertEqual(np.abs(numpy_support.vtk_to_numpy(mesh.GetPointData().GetArray(name))).max(), 0.0, name)


if __name__ == "__main__":
    animgc_test.main()
