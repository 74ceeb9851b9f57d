"""ParaView macro: compress the active source with AnimGC and show the
original, the reconstruction and its per-vertex error side by side.

Add it once with Macros > Import new macro... (this file); then select a
loaded time series (a .pvd, a file series) in the Pipeline Browser and
click "AnimGC_SideBySide" in the Macros toolbar. The compression uses the
filter's defaults (S-CPCA); change them afterwards on the
AnimationCompression filter the macro adds.
"""
import os
import sys

from paraview import simple

# The animgc package lives next to this file's folder in a checkout.
here = os.path.dirname(os.path.abspath(__file__))
for candidate in (os.path.join(here, ".."), os.environ.get("ANIMGC_PYTHON", "")):
    if candidate and os.path.isdir(os.path.join(candidate, "animgc")) and candidate not in sys.path:
        sys.path.insert(0, candidate)
from animgc import views  # noqa: E402

source = simple.GetActiveSource()
if source is None:
    raise RuntimeError("AnimGC_SideBySide: select a time series in the Pipeline Browser first")
layout, shown, compressed = views.side_by_side(source)
simple.SetActiveView(shown[2])
simple.SetActiveSource(compressed)
simple.Render(shown[0])
