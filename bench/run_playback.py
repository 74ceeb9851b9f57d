"""Playback from a compressed file in ParaView (issue 19 asks for 30 frames
per second on the jump-sized sequence): every time step of an .agc
requested from the reader, as the Time control steps through it: once
updated alone (what the GUI asks before it renders), then twice updated
and fetched to the client (a copy the GUI does not make). Rendering is
VTK's and is left out.

    build/bin/animgc-pvpython --no-mpi bench/run_playback.py FILE.agc

Prints one JSON line: frames, points, and the frames per second of each pass.
"""
import json
import sys
import time

from animgc_tools import series
from paraview import simple


def main():
    reader = simple.OpenDataFile(sys.argv[1])
    times = list(reader.TimestepValues)
    start = time.perf_counter()
    for t in times:
        reader.UpdatePipeline(t)
    updated = len(times) / (time.perf_counter() - start)
    fetched = []
    points = 0
    for _ in range(2):
        start = time.perf_counter()
        for t in times:
            points = series.fetch(reader, t).GetNumberOfPoints()
        fetched.append(len(times) / (time.perf_counter() - start))
    print(json.dumps({"file": sys.argv[1], "frames": len(times), "points": points,
                      "updated_frames_per_second": updated, "fetched_frames_per_second": fetched}))


if __name__ == "__main__":
    main()
