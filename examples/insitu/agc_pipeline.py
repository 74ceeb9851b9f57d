"""Catalyst 2 pipeline script: each step the simulation gives as "input" is
a frame of an AnimGC file, appended window by window (AnimGCWriter with
AppendSteps). Settings from the environment: ANIMGC_INSITU_FILE,
ANIMGC_INSITU_FRAMES_PER_WINDOW, ANIMGC_INSITU_MAX_VERTEX_ERROR and
ANIMGC_INSITU_ARRAY_ERROR_BOUND (plate_simulation.py sets them)."""
import os

from paraview import simple
from animgc.plugin import load_plugin

load_plugin()
producer = simple.TrivialProducer(registrationName="input")
writer = simple.CreateWriter(
    os.environ["ANIMGC_INSITU_FILE"], producer, AppendSteps=1,
    FramesPerWindow=int(os.environ.get("ANIMGC_INSITU_FRAMES_PER_WINDOW", "10")),
    MaxVertexError=float(os.environ.get("ANIMGC_INSITU_MAX_VERTEX_ERROR", "1e-4")),
    ArrayErrorBound=float(os.environ.get("ANIMGC_INSITU_ARRAY_ERROR_BOUND", "1e-3")))


def catalyst_execute(info):
    writer.UpdatePipeline(info.time)


def catalyst_finalize():
    writer.InvokeCommand("FinishAppending")
    writer.UpdatePropertyInformation()
    print("AnimGC: %s holds %d windows, %d bytes" % (
        os.environ["ANIMGC_INSITU_FILE"], writer.GetPropertyValue("NumberOfWindowsAppended"),
        int(writer.GetPropertyValue("CompressedBytes"))), flush=True)
