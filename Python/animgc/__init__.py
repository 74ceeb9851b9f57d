"""AnimGC from pvpython: compress, decompress, compare and rate-distortion curves.

    import animgc
    figures = animgc.compress("cow.pvd", "cow.agc", method="S-CPCA", target_kg=0.5)
    metrics = animgc.compare("cow.pvd", "cow.agc")
    table = animgc.rd_curve("cow.pvd", methods=["PCA", "S-CPCA"], rates=[1, 2, 4], png="rd.png")

Every function takes a ParaView source proxy or a path: a .pvd, a .agc, any
file ParaView opens, a directory of numbered frames (frame_0001.vtp, .vtu,
.obj, .ply, .vtk) or a glob pattern of them. Importing the package loads the
AnimGC plugin when ParaView has not already (build/bin/animgc-pvpython loads
it by itself). Figures are those the plugin's filters report: the writer's
for sizes and rates, the Animation Distortion filter's for errors.
"""
import glob
import os
import re
import time

from paraview import servermanager, simple

__all__ = ["UserError", "load_plugin", "open_input", "compress", "decompress", "compare", "info", "rd_curve",
           "scratch_directory", "METHODS", "ERROR_FIELD_PRESET"]

METHODS = ("PCA", "CPCA", "S-CPCA", "OPCA", "M-OPCA", "G-PCA", "SVD")
#: The colour map the tutorial and the CLI use for error fields.
ERROR_FIELD_PRESET = "Inferno (matplotlib)"
FRAME_EXTENSIONS = ("vtp", "vtu", "vtk", "obj", "ply")
_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


class UserError(Exception):
    """A problem with the input or the arguments, stated in one line."""


def _plugin_path():
    candidates = [os.environ.get("ANIMGC_PLUGIN", ""),
                  os.path.join(_ROOT, "build", "lib", "paraview-plugins", "AnimGC", "AnimGC.so")]
    for path in candidates:
        if path and os.path.exists(path):
            return path
    raise UserError("the AnimGC plugin is not built: run scripts/build.sh, or set ANIMGC_PLUGIN to AnimGC.so")


def load_plugin():
    """Loads the AnimGC plugin unless its proxies are already known."""
    if servermanager.ProxyManager().GetPrototypeProxy("filters", "AnimationCompression") is None:
        simple.LoadPlugin(_plugin_path(), remote=False, ns=None)
    return True


class _Errors:
    """Collects the VTK errors raised while a pipeline runs."""

    def __init__(self):
        from vtkmodules.vtkCommonCore import vtkOutputWindow

        self.window = vtkOutputWindow.GetInstance()
        self.messages = []

    def __enter__(self):
        def keep(_obj, _event, text=None):
            self.messages.append(text or "")
        keep.CallDataType = "string0"
        self.tag = self.window.AddObserver("ErrorEvent", keep)
        return self

    def __exit__(self, *exc):
        self.window.RemoveObserver(self.tag)
        return False

    def first(self):
        """The first error's message, without VTK's location prefix."""
        for text in self.messages:
            lines = [l for l in text.splitlines() if l.strip() and not l.startswith("ERROR: In ")]
            if lines:
                return re.sub(r"^\w+ \(0x[0-9a-f]+\): ", "", lines[0].strip())
        return ""


def numbered_frames(pattern):
    """The files of a numbered series, in order: a directory, a glob or one file of it.

    Raises UserError when the numbering has a gap (a missing frame would
    shift every later time value) or mixes prefixes or extensions."""
    if os.path.isdir(pattern):
        names = [p for p in glob.glob(os.path.join(pattern, "*")) if p.rsplit(".", 1)[-1].lower() in FRAME_EXTENSIONS]
    else:
        names = glob.glob(pattern)
    found = {}
    for path in names:
        m = re.match(r"^(.*?)(\d+)\.([A-Za-z]+)$", os.path.basename(path))
        if m:
            found.setdefault((m.group(1), m.group(3).lower()), []).append((int(m.group(2)), path))
    if not found:
        raise UserError("no numbered frames (name_0001.vtp, .vtu, .vtk, .obj, .ply) in '%s'" % pattern)
    if len(found) > 1:
        raise UserError("'%s' mixes several series: %s" % (
            pattern, ", ".join(sorted("%s*.%s" % key for key in found))))
    (prefix, extension), frames = next(iter(found.items()))
    frames.sort()
    numbers = [n for n, _ in frames]
    if len(set(numbers)) != len(numbers):
        raise UserError("frame numbers repeat in '%s'" % pattern)
    for previous, following in zip(numbers, numbers[1:]):
        if following != previous + 1:
            raise UserError("frame %d is missing from '%s' (between %s and %s); use a .pvd for irregular times" % (
                previous + 1, pattern, os.path.basename(frames[numbers.index(previous)][1]),
                os.path.basename(frames[numbers.index(following)][1])))
    return [path for _, path in frames]


def open_input(source):
    """A ParaView source for a proxy or a path (see the module's docstring)."""
    load_plugin()
    if not isinstance(source, (str, os.PathLike)):
        return source
    path = os.fspath(source)
    if os.path.isdir(path) or any(c in path for c in "*?["):
        files = numbered_frames(path)
        try:
            proxy = simple.OpenDataFile(files if len(files) > 1 else files[0])
        except (AttributeError, RuntimeError):  # a reader without file-series support (OBJ)
            proxy = _series_through_vtp(files)
    elif not os.path.exists(path):
        raise UserError("no such file: '%s'" % path)
    else:
        proxy = simple.OpenDataFile(path)
    if proxy is None:
        raise UserError("ParaView has no reader for '%s'" % path)
    return proxy


_scratch_directories = []


def scratch_directory(prefix="animgc-"):
    """A new temporary directory, removed with its files when the Python
    process exits: the readers opened on its files may be used until then."""
    import atexit
    import tempfile

    if not _scratch_directories:
        atexit.register(remove_scratch_directories)
    path = tempfile.mkdtemp(prefix=prefix)
    _scratch_directories.append(path)
    return path


def remove_scratch_directories():
    """Removes the directories scratch_directory made (for a process that
    leaves through os._exit, which skips atexit)."""
    import shutil

    while _scratch_directories:
        shutil.rmtree(_scratch_directories.pop(), ignore_errors=True)


def _series_through_vtp(files):
    """Frames that ParaView's reader opens one at a time, as a .vtp series
    in a temporary directory (time values 0, 1, ... as for other series)."""
    scratch = scratch_directory("animgc-frames-")
    converted = []
    for index, path in enumerate(files):
        frame = simple.OpenDataFile(path)
        if frame is None:
            raise UserError("ParaView has no reader for '%s'" % path)
        target = os.path.join(scratch, "frame_%06d.vtp" % index)
        simple.SaveData(target, proxy=frame)
        simple.Delete(frame)
        converted.append(target)
    return simple.OpenDataFile(converted if len(converted) > 1 else converted[0])


def _settings(method, target_bpvf, target_kg, max_error, properties):
    if method not in METHODS:
        raise UserError("unknown method '%s' (one of %s)" % (method, ", ".join(METHODS)))
    targets = [t for t in (target_bpvf, target_kg, max_error) if t is not None]
    if len(targets) > 1:
        raise UserError("give one rate-control target: target_bpvf, target_kg or max_error")
    if any(t <= 0 for t in targets):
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
             **properties):
    """Writes source to the .agc file output and returns the figures of that file.

    method: one of METHODS. At most one rate-control target: target_bpvf
    (bits per vertex per frame of the whole file, connectivity and lossless
    arrays included, as the writer's TargetBitsPerVertexFrame), target_kg
    (KG error in %),
    max_error (largest vertex error, in the data's units). Other writer
    properties pass as keywords (EnergyThreshold=99.9, QuantizationBits=12,
    NumberOfClusters=5, ...). progress, if given, is called with fractions.

    Returns a dict with the writer's figures (CompressedBytes,
    BitsPerVertexFrame, GeometryBitsPerVertexFrame, NumberOfComponents,
    SelectedEnergyThreshold, SelectedQuantizationBits, CorrectedVertices,
    TargetMet, CompressionRatio against raw float32) and the errors of the
    file against the source (KGError, MaxError, ... as compare() gives them).
    """
    settings = _settings(method, target_bpvf, target_kg, max_error, properties)
    proxy = open_input(source)
    output = os.path.abspath(os.fspath(output))
    if not output.endswith(".agc"):
        raise UserError("the output must be a .agc file: '%s'" % output)
    started = time.time()
    with _Errors() as errors:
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
        }
        simple.Delete(writer)
    fresh = os.path.exists(output) and os.path.getmtime(output) >= started - 1 and os.path.getsize(output) == written
    if errors.messages or written == 0 or not fresh:
        raise UserError(errors.first() or "the file '%s' was not written" % output)
    figures["CompressionRatio"] = 96.0 / figures["BitsPerVertexFrame"] if figures["BitsPerVertexFrame"] > 0 else 0.0
    decoded = simple.OpenDataFile(output)
    figures.update(compare(proxy, decoded))
    simple.Delete(decoded)
    return figures


def decompress(agc, output, progress=None):
    """Writes every frame of a .agc file to a .pvd series (one .vtp or .vtu per frame).

    Returns {"File": output, "Frames": count}."""
    output = os.path.abspath(os.fspath(output))
    if not output.endswith(".pvd"):
        raise UserError("the output must be a .pvd file: '%s'" % output)
    with _Errors() as errors:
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


def compare(original, reconstructed, **properties):
    """Every global metric of the Animation Distortion filter, as a dict.

    KGError (%), KGErrorTemporalMean, ARMS, RMS, MaxError, MSE, SNR, STED,
    AISTED, DMPD, ... (docs/METRICS.md); properties go to the filter (for
    example ComputeAHD=1)."""
    a, b = open_input(original), open_input(reconstructed)
    with _Errors() as errors:
        distortion = simple.AnimationDistortion(Original=a, Reconstructed=b, **properties)
        distortion.UpdatePipeline()
        table = servermanager.Fetch(distortion, idx=1)
        metrics = {}
        for c in range(table.GetNumberOfColumns()):
            column = table.GetColumn(c)
            if column.GetNumberOfTuples() > 0:
                metrics[column.GetName()] = column.GetTuple1(0)
        simple.Delete(distortion)
    if errors.messages or not metrics:
        raise UserError(errors.first() or "the two inputs cannot be compared")
    return metrics


def info(path):
    """What a .agc file holds (header, blocks, layers, objects, chunks), from the Core's decoder."""
    import json
    import subprocess

    path = os.fspath(path)
    if not os.path.exists(path):
        raise UserError("no such file: '%s'" % path)
    inspect = os.environ.get("ANIMGC_INSPECT") or os.path.join(_ROOT, "build", "bin", "animgc_inspect")
    if not os.path.exists(inspect):
        raise UserError("animgc_inspect is not built: run scripts/build.sh")
    done = subprocess.run([inspect, path], capture_output=True, text=True)
    if done.returncode != 0:
        raise UserError(done.stderr.strip().replace("animgc: ", "", 1) or "cannot read '%s'" % path)
    return json.loads(done.stdout)


def rd_curve(source, methods=("PCA", "S-CPCA"), rates=(0.5, 1.0, 2.0, 4.0), png=None, workdir=None, progress=None,
             **properties):
    """Rate-distortion points: every method at every target rate (whole-file bpvf).

    Returns a list of dicts (Method, TargetBitsPerVertexFrame, the achieved
    GeometryBitsPerVertexFrame and BitsPerVertexFrame, KGError, STED, ...);
    with png, also draws KG error against the achieved geometry rate (the
    part the methods differ in) with matplotlib.
    The files go to workdir (by default a temporary directory, removed when
    the process exits)."""
    proxy = open_input(source)
    scratch = workdir or scratch_directory("animgc-rd-")
    os.makedirs(scratch, exist_ok=True)
    rows = []
    total = len(methods) * len(rates)
    for m, method in enumerate(methods):
        for r, rate in enumerate(rates):
            out = os.path.join(scratch, "%s-%g.agc" % (method, rate))
            figures = compress(proxy, out, method=method, target_bpvf=rate, **properties)
            figures["TargetBitsPerVertexFrame"] = rate
            rows.append(figures)
            if progress:
                progress((m * len(rates) + r + 1) / total)
    if png:
        plot_rd(rows, png)
    return rows


def plot_rd(rows, png, metric="KGError"):
    """KG error (or another metric) against geometry bits per vertex-frame, a line per method."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(6, 4.2), dpi=100)
    for method in dict.fromkeys(row["Method"] for row in rows):
        points = sorted((row["GeometryBitsPerVertexFrame"], row[metric]) for row in rows if row["Method"] == method)
        axes.plot([p[0] for p in points], [p[1] for p in points], marker="o", label=method)
    axes.set_xlabel("geometry bits per vertex per frame")
    axes.set_ylabel(metric + (" (%)" if metric.startswith("KG") else ""))
    axes.set_yscale("log")
    axes.grid(True, which="both", alpha=0.3)
    axes.legend()
    figure.tight_layout()
    figure.savefig(png)
    plt.close(figure)
    return png
