"""Opening what the user names: a proxy, a .pvd, a .agc, any file ParaView
reads, or a numbered series of frames (a directory or a glob)."""
import glob
import os
import re

from paraview import simple

from .errors import UserError
from .plugin import load_plugin
from .scratch import scratch_directory

# A frame's number is the last run of digits in its name: frame_0001.vtu,
# UCD_12.inp, run.e-s.0003 (an Exodus restart series).
NUMBERED = re.compile(r"^(.*?)(\d+)(\D*)$")


def numbered_frames(pattern):
    """The files of a numbered series, in order: a directory, a glob or one file of it.

    Any extension ParaView reads is taken, as the GUI groups a folder's
    files into a series. Raises UserError when the numbering has a gap (a
    missing frame would shift every later time value) or the files form
    several series."""
    if os.path.isdir(pattern):
        names = [p for p in glob.glob(os.path.join(pattern, "*")) if os.path.isfile(p)]
    else:
        names = glob.glob(pattern)
    found = {}
    for path in names:
        m = NUMBERED.match(os.path.basename(path))
        if m:
            found.setdefault((m.group(1), m.group(3)), []).append((int(m.group(2)), path))
    # A folder may hold a series beside files of one (heavy data, a .pvd): only series count.
    series = {key: frames for key, frames in found.items() if len(frames) > 1} or found
    if not series:
        raise UserError("no numbered frames (name_0001.vtu, UCD_1.inp, run.e-s.0001, ...) in '%s'" % pattern)
    if len(series) > 1:
        raise UserError("'%s' mixes several series: %s" % (
            pattern, ", ".join(sorted("%s*%s" % key for key in series))))
    (prefix, suffix), frames = next(iter(series.items()))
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
        series = xml_series(path)
        proxy = simple.AnimGCSeriesReader(FileNames=series[1], TimeValues=series[0]) if series \
            else simple.OpenDataFile(path)
    if proxy is None:
        raise UserError("ParaView has no reader for '%s'" % path)
    return proxy


XML_EXTENSIONS = (".vtp", ".vtu", ".vti", ".vtr", ".vts", ".pvtp", ".pvtu")


def xml_series(path):
    """(times, files) of a .pvd that ParaView's PVD reader gives as one
    dataset per step (one part, one group, VTK XML files, times that
    increase), which the AnimGC series reader reads ahead on every core;
    None for any other file."""
    import xml.etree.ElementTree as ET

    if not path.lower().endswith(".pvd"):
        return None
    try:
        entries = ET.parse(path).getroot().findall("./Collection/DataSet")
        rows = sorted((float(e.get("timestep")), e.get("part", "0"), e.get("group", ""), e.get("file")) for e in entries)
    except (ET.ParseError, OSError, TypeError, ValueError):
        return None
    if not rows or len({(part, group) for _, part, group, _ in rows}) != 1:
        return None
    times = [t for t, _, _, _ in rows]
    files = [os.path.join(os.path.dirname(os.path.abspath(path)), f) for _, _, _, f in rows]
    if any(b <= a for a, b in zip(times, times[1:])) or not all(f.lower().endswith(XML_EXTENSIONS) for f in files):
        return None
    return times, files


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
