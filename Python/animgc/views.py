"""Views for AnimGC results: original, reconstruction and error side by side.

    from animgc import views
    views.side_by_side(OpenDataFile("cow.pvd"), Method="S-CPCA", TargetKGError=0.5)

The error colour map is the "AnimGC Error" preset (error-preset.json next
to this file): light for no error, dark red for the largest, so the
vertices that moved most stand out on a white background.
"""
import os

from paraview import simple

ERROR_PRESET = "AnimGC Error"
SURFACE_COLOUR = [0.62, 0.66, 0.72]  # a neutral grey-blue for uncoloured surfaces
TEXT_COLOUR = [0.1, 0.1, 0.1]
_PRESET_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "error-preset.json")


def error_colour_map(array, maximum):
    """The colour transfer function of array with the AnimGC Error preset over [0, maximum]."""
    presets = simple.servermanager.vtkSMTransferFunctionPresets.GetInstance()
    if not presets.HasPreset(ERROR_PRESET):
        presets.ImportPresets(_PRESET_FILE)
    lut = simple.GetColorTransferFunction(array)
    lut.ApplyPreset(ERROR_PRESET, True)
    lut.RescaleTransferFunction(0.0, max(float(maximum), 1e-300))
    lut.AutomaticRescaleRangeMode = "Never"
    return lut


def titled_view(title, time=None):
    """A render view on white, without axes, with title at its top."""
    view = simple.CreateView("RenderView")
    if time is not None:
        view.ViewTime = time
    view.OrientationAxesVisibility = 0
    view.Background = [1.0, 1.0, 1.0]
    try:
        view.UseColorPaletteForBackground = 0  # ParaView 5.10+: the palette would override Background
    except AttributeError:
        pass
    label = simple.Show(simple.Text(Text=title), view)
    label.Color = TEXT_COLOUR
    label.WindowLocation = "Upper Center"
    return view


def side_by_side(source, time=None, size=(1500, 520), **compression):
    """Compresses source with the Animation Compression filter and shows, in
    one layout of three linked views, the original, the reconstruction and
    the reconstruction coloured by its per-vertex error. Keywords go to the
    filter (Method, TargetKGError, ...). Returns (layout, views, filter)."""
    import animgc

    animgc.load_plugin()
    compressed = simple.AnimationCompression(Input=source, **compression)
    times = list(source.TimestepValues) or [0.0]
    time = times[len(times) // 2] if time is None else time
    compressed.UpdatePipeline(time)
    largest = compressed.PointData["ReconstructionError"].GetRange()[1]
    layout = simple.CreateLayout("AnimGC: original | reconstruction | error")
    views = []
    for proxy, title in ((source, "original"), (compressed, "reconstruction"), (compressed, "error")):
        view = titled_view(title, time)
        display = simple.Show(proxy, view)
        if title == "error":
            simple.ColorBy(display, ("POINTS", "ReconstructionError"))
            lut = error_colour_map("ReconstructionError", largest)
            display.SetScalarBarVisibility(view, True)
            bar = simple.GetScalarBar(lut, view)
            bar.Title = "vertex error"
            bar.ComponentTitle = ""
            bar.TitleColor = bar.LabelColor = TEXT_COLOUR
        else:
            simple.ColorBy(display, None)
            display.AmbientColor = display.DiffuseColor = SURFACE_COLOUR
        views.append(view)
    # Three cells side by side: a third, then the rest halved (cells 1, 5, 6).
    layout.SplitHorizontal(0, 1.0 / 3.0)
    layout.SplitHorizontal(2, 0.5)
    for view, cell in zip(views, (1, 5, 6)):
        simple.AssignViewToLayout(view=view, layout=layout, hint=cell)
    views[0].ResetCamera()
    for view in views[1:]:
        simple.AddCameraLink(views[0], view, "animgc-camera-%d" % id(view))
    layout.SetSize(*size)
    return layout, views, compressed
