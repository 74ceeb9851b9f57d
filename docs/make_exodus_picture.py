"""Makes docs/images/exodus-temperature-error.png (README, docs/TUTORIAL.md). Run:
    bash scripts/with-xvfb.sh build/bin/animgc-pvpython docs/make_exodus_picture.py [OUT.png]
An Exodus II file of a heat run on a fixed mesh with two element blocks,
written by VTK's vtkExodusIIWriter (animgc_tools.solver_outputs), opened
with ParaView's IOSS reader and saved as .agc at the defaults, as File >
Save Data does. Left: the decoded file at its last step (a
vtkPartitionedDataSetCollection again), block_2 alone, by Extract Block
with its name, coloured by Temperature. Right: the Temperature error of
Animation Compression on the Exodus file, from 0 to the bound (1e-4 of the
array's range), both blocks.
"""
import os
import sys
import tempfile

from paraview import simple
from animgc_tools import solver_outputs

HERE = os.path.dirname(os.path.abspath(__file__))
out = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "images", "exodus-temperature-error.png"))
work = tempfile.mkdtemp(prefix="animgc-exodus-")
exodus = simple.OpenDataFile(solver_outputs.write_vtk_case("exodus", work))
agc = os.path.join(work, "heat.agc")
simple.SaveData(agc, proxy=exodus)
decoded = simple.OpenDataFile(agc)
time = decoded.TimestepValues[-1]
block = simple.ExtractBlock(Input=decoded, Selectors=["/Root/block_2"])
compressed = simple.AnimationCompression(Input=exodus)
low, high = float("inf"), -float("inf")
for t in exodus.TimestepValues:  # the bound is 1e-4 of the range over all steps
    exodus.UpdatePipeline(t)
    a, b = exodus.PointData["Temperature"].GetRange()
    low, high = min(low, a), max(high, b)
bound = 1e-4 * (high - low)
layout = simple.CreateLayout("exodus")
for k, (source, array, title) in enumerate(((block, "Temperature", "block_2 of the decoded .agc: Temperature"),
                                            (compressed, "TemperatureError", "TemperatureError (bound %.2g)" % bound))):
    view = simple.CreateView("RenderView")
    simple.AssignViewToLayout(view=view, layout=layout, hint=k)
    view.ViewTime = time
    view.OrientationAxesVisibility = 0
    display = simple.Show(source, view)
    display.SetRepresentationType("Surface With Edges")
    simple.ColorBy(display, ("POINTS", array))
    lut = simple.GetColorTransferFunction(array)
    lut.ApplyPreset("Inferno (matplotlib)" if array.endswith("Error") else "Cool to Warm", True)
    if array.endswith("Error"):
        lut.RescaleTransferFunction(0.0, bound)
    else:
        lut.RescaleTransferFunction(low, high)
    display.SetScalarBarVisibility(view, True)
    bar = simple.GetScalarBar(lut, view)
    bar.Title = title
    bar.ComponentTitle = ""
    bar.Orientation = "Horizontal"
    bar.WindowLocation = "Lower Center"
    view.CameraPosition = [0.5, -2.0, 1.6]
    view.CameraFocalPoint = [0.5, 0.37, 0.15]
    view.CameraViewUp = [0, 0, 1]
    view.ResetCamera()
os.makedirs(os.path.dirname(out), exist_ok=True)
simple.SaveScreenshot(out, layout, ImageResolution=[1400, 520])
print(out)
