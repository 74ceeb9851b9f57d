"""Makes the pictures in docs/images. Run:
    bash scripts/with-xvfb.sh build/bin/animgc-pvpython docs/make_pictures.py
(needs ../shared/data/cow). Writes docs/images/cow-error-fields.png: cow
compressed with PCA at the defaults, frame 100, coloured by VertexError (left)
and by AISTEDSpatial (right), colour maps from 0 to the 99th percentile, from the Animation Distortion filter.
"""
import os

import numpy as np
from animgc import scratch_directory
from paraview import servermanager, simple
from vtkmodules.util import numpy_support

HERE = os.path.dirname(os.path.abspath(__file__))
COW = os.path.join(HERE, "..", "..", "shared", "data", "cow", "cow.pvd")
agc = os.path.join(scratch_directory("animgc-pictures-"), "cow.agc")
cow = simple.PVDReader(FileName=COW)
simple.SaveData(agc, proxy=cow)
distortion = simple.AnimationDistortion(Original=cow, Reconstructed=simple.OpenDataFile(agc))
time = cow.TimestepValues[100]
distortion.UpdatePipeline(time)
frame = servermanager.Fetch(distortion)

layout = simple.CreateLayout("pictures")
views = []
for k, array in enumerate(("VertexError", "AISTEDSpatial")):
    view = simple.CreateView("RenderView")
    simple.AssignViewToLayout(view=view, layout=layout, hint=k)
    view.ViewTime = time
    view.OrientationAxesVisibility = 0
    display = simple.Show(simple.OutputPort(distortion, 0), view)
    simple.ColorBy(display, ("POINTS", array))
    lut = simple.GetColorTransferFunction(array)
    lut.ApplyPreset("Inferno (matplotlib)", True)
    # The 99th percentile keeps a few extreme vertices from washing out the map.
    values = numpy_support.vtk_to_numpy(frame.GetPointData().GetArray(array))
    lut.RescaleTransferFunction(0.0, float(np.percentile(values, 99)))
    display.SetScalarBarVisibility(view, True)
    simple.GetScalarBar(lut, view).Title = array
    simple.GetScalarBar(lut, view).ComponentTitle = ""
    view.CameraPosition = [1, 0, 0]
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraViewUp = [0, 0, 1]
    view.ResetCamera()
    simple.GetActiveCamera().Azimuth(35)
    simple.GetActiveCamera().Elevation(10)
    view.ResetCamera()
    views.append(view)
os.makedirs(os.path.join(HERE, "images"), exist_ok=True)
out = os.path.join(HERE, "images", "cow-error-fields.png")
simple.SaveScreenshot(out, layout, ImageResolution=[1400, 560])
print(out)
