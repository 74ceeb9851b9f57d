"""Where `animgc compress`'s time goes: the same steps as the command
(its faster start, then animgc.compress), timed from inside one pvpython.

    build/bin/animgc-pvpython --no-mpi bench/cli_phases.py SHEET.pvd OUT.agc

Prints one JSON line (seconds): import_simple (after pvpython's own start,
which this process cannot see), open (plugin, reader, writer up to the
first frame), collect (every frame read by ParaView and added to the
sequence: the writer's progress up to one half), encode_write (the rest),
and read_only (a second pass that only updates ParaView's reader at each
time, for the reader's own share of collect).
"""
import json
import sys
import time

started = time.time()
import animgc_start  # noqa: E402

animgc_start.index_proxy_documentation()
from paraview import simple  # noqa: E402

imported = time.time()
from animgc import compression  # noqa: E402

marks = []
figures = compression.compress(sys.argv[1], sys.argv[2], progress=lambda f: marks.append((time.time(), f)))
finished = time.time()
first = marks[0][0]
collected = next(t for t, f in marks if f >= 0.5)
reader = simple.PVDReader(FileName=sys.argv[1])
read_started = time.time()
for t in reader.TimestepValues:
    reader.UpdatePipeline(t)
print(json.dumps(dict(import_simple=imported - started, open=first - imported, collect=collected - first,
                      encode_write=finished - collected, read_only=time.time() - read_started,
                      compressed_bytes=figures["CompressedBytes"])))
