"""The parallel writer's files for run_file_identity.py: cow split into two
pieces per step, written by 2 pvbatch processes with each method the
parallel writer takes, and with a KG target.

    animgc-pvpython write_parallel_files.py prepare PIECES_DIR SHARED_DATA   # once: writes the pieces
    mpirun -np 2 animgc-pvbatch --sym write_parallel_files.py write PIECES.pvd OUTDIR
"""
import os
import sys

from paraview import simple

SETTINGS = [(m, dict(Method=m)) for m in ("PCA", "CPCA", "S-CPCA", "OPCA", "SVD")] + [
    ("kg", dict(Method="S-CPCA", TargetKGError=0.5))]


def prepare(directory, data):
    from animgc_tools import collection, series

    source = simple.OpenDataFile(os.path.join(data, "cow", "cow.pvd"))
    frames = ((t, series.fetch(source, t)) for t in source.TimestepValues)
    print(collection.write_pieces(directory, "cow", frames))


def write(pieces, out):
    reader = simple.OpenDataFile(pieces)
    for label, properties in SETTINGS:
        writer = simple.CreateWriter(os.path.join(out, "cow-pieces.%s.agc" % label), reader, **properties)
        writer.UpdatePipeline()
        simple.Delete(writer)


if __name__ == "__main__":
    if sys.argv[1] == "prepare":
        prepare(sys.argv[2], sys.argv[3])
    else:
        os.makedirs(sys.argv[3], exist_ok=True)
        write(sys.argv[2], sys.argv[3])
