"""Writing and reading .agc files: compress (the writer and the errors it
measured, or the file compared with its source), decompress (a .pvd series
again) and info."""
import math
import os
import re
import time

from paraview import simple

from .comparison import compare
from .errors import UserError, VTKErrors
from .inputs import open_input
from .plugin import ROOT

# The Core's methods by number (Core.Methods.PythonListsTheCoreMethodsInOrder ties them).
METHODS = ("PCA", "CPCA", "S-CPCA", "OPCA", "M-OPCA", "G-PCA", "SVD")
# compare()'s names of the errors the writer measures, and the writer's.
_WRITER_ERRORS = {"KGError": "AchievedKGError", "KGErrorTemporalMean": "AchievedKGErrorTemporalMean",
                  "MaxError": "AchievedMaxError", "RMS": "AchievedRMSError"}


def _array_settings(array_error_bound, array_errors, lossless_arrays):
    """The writer's array properties from the API's arguments: a relative
    bound (0 = every array exact), {name: absolute bound}, names kept exact."""
    settings = {}
    if array_error_bound is not None:
        if not array_error_bound >= 0:
            raise UserError("the relative array error bound must be 0 or more")
        settings["ArrayErrorBound"] = float(array_error_bound)
    if array_errors:
        pairs = []
        for name, bound in sorted(array_errors.items()):
            if not float(bound) > 0:
                raise UserError("the error bound of array '%s' must be positive" % name)
            pairs += [name, repr(float(bound))]
        settings["ArrayAbsoluteErrors"] = pairs
    if lossless_arrays:
        settings["LosslessArrays"] = list(lossless_arrays)
    return settings


def _settings(method, target_bpvf, target_kg, max_error, properties):
    if method not in METHODS:
        raise UserError("unknown method '%s' (one of %s)" % (method, ", ".join(METHODS)))
    # Which targets combine is the writer's to say; a value <= 0 would
    # silently switch a target off (the writer's properties are clamped at 0).
    if any(t is not None and t <= 0 for t in (target_bpvf, target_kg, max_error)):
        raise UserError("a rate-control target must be positive")
    settings = dict(Method=method, **properties)
    if target_bpvf is not None:
        settings["TargetBitsPerVertexFrame"] = float(target_bpvf)
    if target_kg is not None:
        settings["TargetKGError"] = float(target_kg)
    if max_error is not None:
        settings["MaxVertexError"] = float(max_error)
    return settings


def _watch_progress(proxy, progress):
    """Calls progress(fraction) as the proxy's algorithm reports (built-in sessions)."""
    if progress is None:
        return None
    algorithm = proxy.GetClientSideObject()
    return algorithm, algorithm.AddObserver("ProgressEvent", lambda obj, _e: progress(obj.GetProgress()))


def compress(source, output, method="S-CPCA", target_bpvf=None, target_kg=None, max_error=None, progress=None,
             array_error_bound=None, array_errors=None, lossless_arrays=None, all_metrics=False, **properties):
    """Writes source to the .agc file output and returns the figures of that file.

    method: one of METHODS. Rate-control targets (the writer refuses the
    combinations it cannot meet, such as target_bpvf with another): target_bpvf
    (bits per vertex per frame of the whole file, connectivity and lossless
    arrays included, as the writer's TargetBitsPerVertexFrame), target_kg
    (KG error in %),
    max_error (largest vertex error, in the data's units). The point and
    cell arrays: array_error_bound (largest error of any value as a fraction
    of its array's range, default 1e-4, 0 = exact), array_errors ({name:
    absolute bound}) and lossless_arrays (names kept exact). Other writer
    properties pass as keywords (EnergyThreshold=99.9, QuantizationBits=12,
    NumberOfClusters=5, ...). progress, if given, is called with fractions.

    Returns a dict with the writer's figures (CompressedBytes,
    BitsPerVertexFrame, GeometryBitsPerVertexFrame, NumberOfComponents,
    SelectedEnergyThreshold, SelectedQuantizationBits, CorrectedVertices,
    TargetMet, CompressionRatio against raw float32) and the errors of the
    file against the source: KGError, KGErrorTemporalMean, MaxError and RMS
    as the encoder measured them on the decoded file (no second reading of
    either sequence), or, with all_metrics (or after a parallel write),
    every metric of compare() (STED, AISTED, DMPD, ...), which reads both
    sequences whole again.
    """
    settings = _settings(method, target_bpvf, target_kg, max_error, properties)
    settings.update(_array_settings(array_error_bound, array_errors, lossless_arrays))
    proxy = open_input(source)
    output = os.path.abspath(os.fspath(output))
    if not output.endswith(".agc"):
        raise UserError("the output must be a .agc file: '%s'" % output)
    started = time.time()
    with VTKErrors() as errors:
        writer = simple.CreateWriter(output, proxy, **settings)
        watched = _watch_progress(writer, progress)
        writer.UpdatePipeline()
        if watched:
            watched[0].RemoveObserver(watched[1])
        writer.UpdatePropertyInformation()
        written = int(writer.GetPropertyValue("CompressedBytes"))
        figures = {
            "File": output,
            "Method": method,
            "CompressedBytes": written,
            "BitsPerVertexFrame": writer.GetPropertyValue("AchievedBitsPerVertexFrame"),
            "GeometryBitsPerVertexFrame": writer.GetPropertyValue("AchievedGeometryBitsPerVertexFrame"),
            "NumberOfComponents": writer.GetPropertyValue("NumberOfComponentsUsed"),
            "SelectedEnergyThreshold": writer.GetPropertyValue("SelectedEnergyThreshold"),
            "SelectedQuantizationBits": writer.GetPropertyValue("SelectedQuantizationBits"),
            "CorrectedVertices": int(writer.GetPropertyValue("CorrectedVertices")),
            "TargetMet": bool(writer.GetPropertyValue("TargetMet")),
            "CompressionRatio": writer.GetPropertyValue("CompressionRatio"),
        }
        measured = {key: writer.GetPropertyValue(name) for key, name in _WRITER_ERRORS.items()}
        simple.Delete(writer)
    fresh = os.path.exists(output) and os.path.getmtime(output) >= started - 1 and os.path.getsize(output) == written
    if errors.messages or written == 0 or not fresh:
        raise UserError(errors.first() or "the file '%s' was not written" % output)
    if all_metrics or any(math.isnan(value) for value in measured.values()):
        decoded = simple.OpenDataFile(output)
        figures.update(compare(proxy, decoded))
        simple.Delete(decoded)
    else:
        figures.update(measured)
    return figures


def decompress(agc, output, progress=None):
    """Writes every frame of a .agc file to a .pvd series (one .vtp or .vtu per frame).

    Returns {"File": output, "Frames": count}."""
    output = os.path.abspath(os.fspath(output))
    if not output.endswith(".pvd"):
        raise UserError("the output must be a .pvd file: '%s'" % output)
    with VTKErrors() as errors:
        proxy = open_input(agc)
        proxy.UpdatePipelineInformation()
        frames = len(proxy.TimestepValues) or 1
        if not errors.messages:
            os.makedirs(os.path.dirname(output), exist_ok=True)
            try:
                simple.SaveData(output, proxy=proxy, WriteTimeSteps=1)
            except AttributeError:  # paraview.simple when the reader failed
                pass
    if errors.messages or not os.path.exists(output):
        raise UserError(errors.first() or "the series '%s' was not written" % output)
    _exact_times(output, list(proxy.TimestepValues))
    if progress:
        progress(1.0)
    return {"File": output, "Frames": frames}


def _exact_times(pvd, times):
    """ParaView's .pvd writer prints times with 6 digits (0.3 for
    0.30000000000000004), and its reader then takes the next step for the
    exact time: the collection gets the file's time values back, exactly."""
    with open(pvd) as f:
        text = f.read()
    stamps = re.findall(r'timestep="[^"]*"', text)
    if len(stamps) != len(times):
        return
    values = iter(times)
    text = re.sub(r'timestep="[^"]*"', lambda _m: 'timestep="%r"' % next(values), text)
    with open(pvd, "w") as f:
        f.write(text)


def info(path):
    """What a .agc file holds (header, blocks, layers, objects, chunks), from the Core's decoder."""
    import json
    import subprocess

    path = os.fspath(path)
    if not os.path.exists(path):
        raise UserError("no such file: '%s'" % path)
    inspect = os.environ.get("ANIMGC_INSPECT") or os.path.join(ROOT, "build", "bin", "animgc_inspect")
    if not os.path.exists(inspect):
        raise UserError("animgc_inspect is not built: run scripts/build.sh")
    done = subprocess.run([inspect, path], capture_output=True, text=True)
    if done.returncode != 0:
        raise UserError(done.stderr.strip().replace("animgc: ", "", 1) or "cannot read '%s'" % path)
    return json.loads(done.stdout)
