"""ParaView client/server: pvpython connected to a pvserver on loopback, the
plugin loaded on both sides. The writer, the reader and the filters run on
the server (the files are written and read there); the client fetches the
results."""
import os
import socket
import subprocess
import time
import unittest

import numpy as np
import animgc_test
from animgc_tools import sample, series
from paraview import servermanager, simple
from vtkmodules.util import numpy_support

WORK = animgc_test.workdir()
PVD = sample.write_sample(os.path.join(WORK, "sample"), frames=8, resolution=16)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class ClientServer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.port = free_port()
        launcher = os.path.join(os.path.dirname(os.environ["ANIMGC_LAUNCHER"]), "animgc-pvserver")
        cls.log = open(os.path.join(WORK, "pvserver.log"), "w")
        cls.server = subprocess.Popen([launcher, "--server-port=%d" % cls.port], stdout=cls.log,
                                      stderr=subprocess.STDOUT)
        try:
            deadline = time.time() + 60
            while time.time() < deadline:
                with open(os.path.join(WORK, "pvserver.log")) as f:
                    if "Accepting connection" in f.read():
                        break
                if cls.server.poll() is not None:
                    raise RuntimeError("pvserver exited: see " + cls.log.name)
                time.sleep(0.2)
            # The launchers auto-load the plugin in both processes (PV_PLUGIN_PATH);
            # the pipeline below only runs if the server has it.
            cls.connection = simple.Connect("localhost", cls.port)
        except Exception:
            cls.server.kill()
            raise

    @classmethod
    def tearDownClass(cls):
        simple.Disconnect()
        cls.server.terminate()
        cls.server.wait(timeout=30)
        cls.log.close()

    def test_server_side_pipeline(self):
        self.assertTrue(servermanager.ActiveConnection.IsRemote())
        source = simple.PVDReader(FileName=PVD)
        times = list(source.TimestepValues)
        path = os.path.join(WORK, "remote.agc")
        simple.SaveData(path, proxy=source, Method="S-CPCA", EnergyThreshold=99.99)
        self.assertTrue(os.path.getsize(path) > 0)  # written by the server process
        played = simple.OpenDataFile(path)
        self.assertEqual(list(played.TimestepValues), times)
        original = series.trajectories(source, times)
        decoded = series.trajectories(played, times)
        self.assertEqual(decoded.shape, original.shape)
        extent = np.ptp(original.reshape(original.shape[0], -1, 3), axis=(0, 1)).max()
        self.assertLess(np.abs(decoded - original).max(), 0.05 * extent)
        # A filter on the server, its figures fetched to the client.
        check = simple.AnimationCompression(Input=source)
        check.UpdatePipeline(times[2])
        result = servermanager.Fetch(check)
        errors = numpy_support.vtk_to_numpy(result.GetPointData().GetArray("ReconstructionError"))
        self.assertEqual(len(errors), original.shape[0])
        self.assertGreater(result.GetFieldData().GetArray("KGError").GetValue(0), 0.0)


if __name__ == "__main__":
    animgc_test.main()
