"""Writes one .agc file per sequence and writer setting (every method, the
rate targets, the point order, a block-isomorphic sequence) into a folder,
with the build whose launcher runs this script; run_file_identity.py
compares two such folders byte for byte.

usage: animgc-pvpython write_method_files.py OUTDIR SHARED_DATA [--quick]
"""
import os
import sys

from paraview import simple

from animgc_tools import blocks, sample

METHODS = ("PCA", "CPCA", "S-CPCA", "OPCA", "M-OPCA", "G-PCA", "SVD")
# Settings beside the methods: rate and error targets, the coder's point order.
EXTRA = (
    ("kg", dict(Method="S-CPCA", TargetKGError=0.5)),
    ("bpvf", dict(Method="PCA", TargetBitsPerVertexFrame=2.0)),
    ("maxerr", dict(Method="CPCA", MaxVertexError=0.01)),
    ("reorder", dict(Method="S-CPCA", PreservePointOrder=0)),
    ("svd-layers", dict(Method="SVD", SpatialLayers=3, TemporalLayers=3, QualityLayers=2)),
)


def sequences(out, data, quick):
    """(name, path) of every input, the generated ones written into out."""
    yield "sample", sample.write_sample(os.path.join(out, "inputs", "sample"))
    names = ("cow",) if quick else ("cow", "chicken", "dance", "horse-gallop", "plate")
    for name in names:
        yield name, os.path.join(data, name, name + ".pvd")
    work = os.path.join(out, "inputs", "blocks")
    os.makedirs(work, exist_ok=True)
    path, _ = blocks.cow_dance(data, work)
    yield "cow-dance-blocks", path


def main():
    out, data = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    quick = "--quick" in sys.argv
    os.makedirs(out, exist_ok=True)
    for name, path in sequences(out, data, quick):
        source = simple.OpenDataFile(path)
        settings = [(m, dict(Method=m)) for m in METHODS] + list(EXTRA)
        for label, properties in settings:
            target = os.path.join(out, "%s.%s.agc" % (name, label))
            simple.SaveData(target, proxy=source, **properties)
            print("wrote", os.path.basename(target), os.path.getsize(target), flush=True)
        simple.Delete(source)


if __name__ == "__main__":
    main()
