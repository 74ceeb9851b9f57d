"""Runs docs/make_tutorial.py into a scratch directory and checks each
picture: the size the tutorial states, and a drawing (not a blank view)."""
import os
import runpy
import sys

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkIOImage import vtkPNGReader

script, out = sys.argv[1], sys.argv[2]
sys.argv = [script, out]
runpy.run_path(script, run_name="__main__")

expected = {"tutorial-side-by-side.png": (1500, 520), "tutorial-svd-layers.png": (1000, 500),
            "tutorial-rd.png": (600, 420)}
for name, size in expected.items():
    reader = vtkPNGReader()
    reader.SetFileName(os.path.join(out, name))
    reader.Update()
    image = reader.GetOutput()
    assert image.GetDimensions()[:2] == size, (name, image.GetDimensions())
    pixels = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars()).reshape(-1, image.GetNumberOfScalarComponents())
    drawn = np.any(pixels[:, :3] != pixels[0, :3], axis=1).mean()
    colours = len(np.unique(pixels[:, :3], axis=0))
    assert drawn > 0.05, "%s is almost all background (%.3f)" % (name, drawn)
    assert colours > 50, "%s has only %d colours" % (name, colours)
    print("%s: %d x %d, %.0f%% drawn, %d colours" % (name, size[0], size[1], 100 * drawn, colours))

# The GUI macro on the active source: three more views, the filter active.
from paraview import simple  # noqa: E402

macro = os.path.join(os.path.dirname(os.path.abspath(script)), "..", "Python", "macros", "AnimGC_SideBySide.py")
before = len(simple.GetViews())
readers = [p for p in simple.GetSources().values() if p.GetXMLName() == "PVDReader"]
simple.SetActiveSource(readers[0])  # the tutorial's sample series
runpy.run_path(macro)
assert len(simple.GetViews()) == before + 3, (before, len(simple.GetViews()))
assert simple.GetActiveSource().GetXMLName() == "AnimationCompression"
print("macro checked: original, reconstruction and error views")
