"""Makes docs/images/plate-temperature-error.png (README, docs/TUTORIAL.md). Run:
    bash scripts/with-xvfb.sh build/bin/animgc-pvpython docs/make_plate_picture.py [OUT.png]
(needs ../shared/data/plate). The plate simulation through Animation
Compression at the defaults (S-CPCA geometry, every array within 1e-4 of its
range): at t = 3, the decoded Temperature (left) and TemperatureError, the
absolute error of each point's decoded temperature (right, from 0 to the
bound), on the deformed plate.
"""
import os
import sys

from paraview import simple

HERE = os.path.dirname(os.path.abspath(__file__))
PLATE = os.path.join(HERE, "..", "..", "shared", "data", "plate", "plate.pvd")
out = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "images", "plate-temperature-error.png"))
plate = simple.PVDReader(FileName=PLATE)
compressed = simple.AnimationCompression(Input=plate)
time = 3.0
compressed.UpdatePipeline(time)
low, high = float("inf"), -float("inf")
for t in plate.TimestepValues:  # the bound is 1e-4 of the range over all frames
    plate.UpdatePipeline(t)
    a, b = plate.PointData["Temperature"].GetRange()
    low, high = min(low, a), max(high, b)
bound = 1e-4 * (high - low)
layout = simple.CreateLayout("plate")
for k, (array, title) in enumerate((("Temperature", "Temperature, decoded"),
                                    ("TemperatureError", "TemperatureError (bound %.2g)" % bound))):
    view = simple.CreateView("RenderView")
    simple.AssignViewToLayout(view=view, layout=layout, hint=k)
    view.ViewTime = time
    view.OrientationAxesVisibility = 0
    display = simple.Show(compressed, view)
    simple.ColorBy(display, ("POINTS", array))
    lut = simple.GetColorTransferFunction(array)
    lut.ApplyPreset("Inferno (matplotlib)" if array.endswith("Error") else "Cool to Warm", True)
    if array.endswith("Error"):
        lut.RescaleTransferFunction(0.0, bound)
    else:
        display.RescaleTransferFunctionToDataRange(False, True)
    display.SetScalarBarVisibility(view, True)
    bar = simple.GetScalarBar(lut, view)
    bar.Title = title
    bar.ComponentTitle = ""
    bar.Orientation = "Horizontal"
    bar.WindowLocation = "Lower Center"
    view.CameraPosition = [2.0, -4.0, 3.0]
    view.CameraFocalPoint = [2.0, 1.0, 0.0]
    view.CameraViewUp = [0, 0, 1]
    view.ResetCamera()
    view.GetActiveCamera().Dolly(1.2)
os.makedirs(os.path.dirname(out), exist_ok=True)
simple.SaveScreenshot(out, layout, ImageResolution=[1400, 520])
print(out)
