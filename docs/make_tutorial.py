"""Makes the tutorial's pictures (docs/TUTORIAL.md). Run:
    bash scripts/with-xvfb.sh build/bin/animgc-pvpython docs/make_tutorial.py [OUTDIR]
OUTDIR defaults to docs/images. Writes, from the generated sample:
  tutorial-side-by-side.png  1500 x 520: original | reconstruction | error (S-CPCA, defaults)
  tutorial-svd-layers.png    1000 x 500: an SVD file at spatial layer 3 of 8 | all layers
  tutorial-rd.png             600 x 420: KG error against geometry rate, PCA and S-CPCA
"""
import os
import sys

import animgc
from animgc import scratch_directory, views
from animgc_tools import sample
from paraview import simple

HERE = os.path.dirname(os.path.abspath(__file__))
out = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "images"))
os.makedirs(out, exist_ok=True)
work = scratch_directory("animgc-tutorial-")
pvd = sample.write_sample(os.path.join(work, "sample"))
source = simple.OpenDataFile(pvd)

# 1. Original, reconstruction and error, as the GUI macro shows them.
layout, shown, _ = views.side_by_side(source, Method="S-CPCA")
shown[0].ResetCamera()  # the other two views follow its camera
camera = shown[0].GetActiveCamera()
camera.Azimuth(30)
camera.Elevation(20)
simple.SaveScreenshot(os.path.join(out, "tutorial-side-by-side.png"), layout, ImageResolution=[1500, 520])

# 2. Level of detail: an SVD file read at spatial layer 3 of 8, beside all layers.
agc = os.path.join(work, "sample-svd.agc")
simple.SaveData(agc, proxy=source, Method="SVD", SpatialLayers=8, TemporalLayers=4)
lod = simple.CreateLayout("AnimGC: levels of detail")
lod.SplitHorizontal(0, 0.5)
for cell, layer in ((1, 3), (2, 0)):
    reader = simple.AnimGCReader(FileName=agc, SpatialLayer=layer)
    view = views.titled_view("spatial layer %s" % (layer or "8 (all)"))
    simple.AssignViewToLayout(view=view, layout=lod, hint=cell)
    display = simple.Show(reader, view)
    simple.ColorBy(display, None)
    display.SetRepresentationType("Surface With Edges")
    display.DiffuseColor = views.SURFACE_COLOUR
    view.ResetCamera()
    view.GetActiveCamera().Azimuth(30)
    view.GetActiveCamera().Elevation(20)
simple.SaveScreenshot(os.path.join(out, "tutorial-svd-layers.png"), lod, ImageResolution=[1000, 500])

# 3. A rate-distortion plot from the Python API.
animgc.rd_curve(source, methods=["PCA", "S-CPCA"], rates=[2.5, 3, 4, 5], png=os.path.join(out, "tutorial-rd.png"),
                workdir=os.path.join(work, "rd"))
for name in ("tutorial-side-by-side.png", "tutorial-svd-layers.png", "tutorial-rd.png"):
    print(os.path.join(out, name))
