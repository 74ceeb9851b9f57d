"""The SVD method end to end on cow: level-of-detail playback in the reader
(SpatialLayer, TemporalLayer) and files cut at or inside a layer."""
import math
import os
import struct

import numpy as np
from animgc_test import main, run_pvpython, shared_data, workdir
import unittest

from paraview import simple, servermanager
from vtkmodules.util import numpy_support

SPATIAL, TEMPORAL = 8, 4


def chunks(data):
    """(type, offset, end) of each chunk of an .agc file (docs/FORMAT.md)."""
    out, offset = [], 12
    while offset < len(data):
        kind = data[offset:offset + 4].decode()
        size = struct.unpack("<Q", data[offset + 4:offset + 12])[0]
        out.append((kind, offset, offset + 16 + size))
        offset += 16 + size
    return out


def fetch(proxy, time):
    proxy.UpdatePipeline(time)
    return servermanager.Fetch(proxy)


def mesh_figures(data):
    """Vertices, edges, triangles, and whether every edge has two triangles."""
    polys = numpy_support.vtk_to_numpy(data.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    edges = {}
    for a, b, c in polys:
        for e in ((a, b), (b, c), (c, a)):
            key = (min(e), max(e))
            edges[key] = edges.get(key, 0) + 1
    used = len(np.unique(polys))
    return used, len(edges), len(polys), all(n == 2 for n in edges.values())


class SvdLevels(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = workdir()
        cls.source = simple.PVDReader(FileName=shared_data("cow", "cow.pvd"))
        cls.times = list(cls.source.TimestepValues)
        cls.path = os.path.join(cls.work, "cow-svd.agc")
        simple.SaveData(cls.path, proxy=cls.source, Method="SVD", EnergyThreshold=99.999, QuantizationBits=14,
                        SpatialLayers=SPATIAL, TemporalLayers=TEMPORAL)
        cls.original = fetch(cls.source, cls.times[0])

    def test_full_layers_are_the_whole_sequence(self):
        reader = simple.OpenDataFile(self.path)
        self.assertEqual(list(reader.TimestepValues), self.times)
        decoded = fetch(reader, self.times[10])
        self.assertEqual(decoded.GetNumberOfPoints(), self.original.GetNumberOfPoints())
        self.assertEqual(decoded.GetNumberOfCells(), self.original.GetNumberOfCells())
        self.assertIsNone(decoded.GetPointData().GetArray("OriginalPointId"))
        reader.UpdatePipelineInformation()
        self.assertEqual(reader.GetProperty("NumberOfSpatialLayers").GetElement(0), SPATIAL)
        self.assertEqual(reader.GetProperty("NumberOfTemporalLayers").GetElement(0), TEMPORAL)
        simple.Delete(reader)

    def test_temporal_layers_list_dyadic_frames(self):
        reader = simple.OpenDataFile(self.path)
        for t in range(1, TEMPORAL + 1):
            reader.TemporalLayer = t
            reader.UpdatePipelineInformation()
            stride = 2 ** (TEMPORAL - t)
            # Eq. 3.21-3.22: every stride-th frame from the first.
            self.assertEqual(list(reader.TimestepValues), self.times[::stride], "layer %d" % t)
            self.assertEqual(len(reader.TimestepValues), math.ceil(len(self.times) / stride))
            # The last listed frame: its own time and the full reconstruction's points.
            last = reader.TimestepValues[-1]
            coarse = numpy_support.vtk_to_numpy(fetch(reader, last).GetPoints().GetData()).copy()
            self.assertEqual(reader.GetDataInformation().DataInformation.GetTime(), last, "layer %d" % t)
            reader.TemporalLayer = 0
            np.testing.assert_array_equal(coarse, numpy_support.vtk_to_numpy(fetch(reader, last).GetPoints().GetData()))
        simple.Delete(reader)

    def test_spatial_layers_are_coarse_closed_surfaces(self):
        reader = simple.OpenDataFile(self.path)
        time = self.times[37]
        full = fetch(reader, time)
        full_points = numpy_support.vtk_to_numpy(full.GetPoints().GetData())
        v, e, f, closed = mesh_figures(self.original)
        euler = v - e + f
        previous = full.GetNumberOfPoints() + 1
        for s in range(SPATIAL - 1, 0, -1):
            reader.SpatialLayer = s
            coarse = fetch(reader, time)
            n = coarse.GetNumberOfPoints()
            self.assertLess(n, previous, "layer %d" % s)
            previous = n
            ids = numpy_support.vtk_to_numpy(coarse.GetPointData().GetArray("OriginalPointId"))
            self.assertEqual(len(ids), n)
            self.assertTrue(np.all(np.diff(ids) > 0))
            # The layer's points are exactly the full reconstruction's points there.
            points = numpy_support.vtk_to_numpy(coarse.GetPoints().GetData())
            np.testing.assert_array_equal(points, full_points[ids])
            # Decimation keeps the surface: same Euler characteristic, still closed if it was.
            cv, ce, cf, cclosed = mesh_figures(coarse)
            self.assertEqual(cv, n)
            self.assertEqual(cv - ce + cf, euler, "layer %d" % s)
            self.assertEqual(cclosed, closed)
        self.assertLess(previous, full.GetNumberOfPoints() / 3)
        simple.Delete(reader)

    def test_cut_files_decode_to_the_layers_they_hold(self):
        with open(self.path, "rb") as f:
            data = f.read()
        layout = chunks(data)
        spatial = [c for c in layout if c[0] == "SVDS"]
        self.assertEqual(len(spatial), SPATIAL - 1)
        self.assertEqual(len([c for c in layout if c[0] == "SVDT"]), TEMPORAL - 1)
        full = simple.OpenDataFile(self.path)
        full.SpatialLayer = 4
        expected = fetch(full, self.times[0]).GetNumberOfPoints()
        simple.Delete(full)
        # Cut after spatial layer 4 (its chunk is the third SVDS), then inside layer 5.
        for name, end in (("boundary", spatial[2][2]), ("inside", spatial[3][1] + 40)):
            cut = os.path.join(self.work, "cut-%s.agc" % name)
            with open(cut, "wb") as out:
                out.write(data[:end])
            reader = simple.OpenDataFile(cut)
            # Only base temporal frames: the temporal enhancement layers come after the spatial ones.
            self.assertEqual(list(reader.TimestepValues), self.times[::2 ** (TEMPORAL - 1)], name)
            self.assertEqual(fetch(reader, self.times[0]).GetNumberOfPoints(), expected, name)
            simple.Delete(reader)
            code, output = run_pvpython(
                "from paraview import simple\nr = simple.OpenDataFile(%r)\nr.UpdatePipeline()\n" % cut)
            self.assertEqual(code, 0, output)
            self.assertIn("incomplete", output)
            self.assertIn("spatial layers 1..4 of 8", output)
        # A cut before the layers is an error, not a coarse file.
        base = [c for c in layout if c[0] == "SVDB"][0]
        cut = os.path.join(self.work, "cut-base.agc")
        with open(cut, "wb") as out:
            out.write(data[:base[1] + 30])
        code, output = run_pvpython(
            "from paraview import simple\nr = simple.OpenDataFile(%r)\nr.UpdatePipeline()\n" % cut)
        self.assertIn("truncated", output)


if __name__ == "__main__":
    main()
