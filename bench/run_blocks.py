"""Block-isomorphic rate distortion (thesis Figs. 4.11 and 4.14 on our
cow-dance recipe, animgc_tools.blocks) and segmentation time.

Run:  build/bin/animgc-pvpython bench/run_blocks.py [--frames-per-block 40]
Prints Markdown tables for docs/BENCHMARKS.md.
"""
import argparse
import os
import subprocess
import time

from animgc import scratch_directory
from animgc_tools import blocks, series
from paraview import simple

HERE = os.path.dirname(os.path.abspath(__file__))
parser = argparse.ArgumentParser()
parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
parser.add_argument("--frames-per-block", type=int, default=40)
parser.add_argument("--tool", default=os.path.join(HERE, "..", "build", "bin", "animgc_bench"))
args = parser.parse_args()
work = scratch_directory("animgc-blocks-")
n = args.frames_per_block
path, layouts = blocks.cow_dance(args.data, work, blocks.cow_dance_schedule((n, n, n, n)))
reader = simple.PVDReader(FileName=path)
times = list(reader.TimestepValues)
series_bytes = sum(os.path.getsize(os.path.join(work, f)) for f in os.listdir(work) if f.endswith(".vtp"))
print("cow-dance, %d frames in 4 blocks of %d; the .vtp series: %d bytes\n" % (len(times), n, series_bytes))
print("| method | energy % | bits | .agc B | bpvf | geometry bpvf | KG % | STED | max vertex error | encode s |")
print("|---|---|---|---|---|---|---|---|---|---|")
block_frames = [list(range(b * n, (b + 1) * n)) for b in range(4)]


def sted(agc):
    """STED of the decoded file: per block (the Distortion filter compares
    isomorphic series), averaged with each block's frame count as weight."""
    decoded = simple.OpenDataFile(agc)
    total = 0.0
    for frames in block_frames:
        a = simple.ExtractTimeSteps(Input=reader, TimeStepIndices=frames)
        b = simple.ExtractTimeSteps(Input=decoded, TimeStepIndices=frames)
        d = simple.AnimationDistortion(Original=a, Reconstructed=b)
        d.UpdatePipeline(times[frames[0]])
        from paraview import servermanager
        table = servermanager.Fetch(d, idx=1)
        total += table.GetColumnByName("STED").GetValue(0) * len(frames)
        for proxy in (d, b, a):
            simple.Delete(proxy)
    simple.Delete(decoded)
    return total / sum(len(f) for f in block_frames)


for method in ("PCA", "CPCA", "S-CPCA", "OPCA", "M-OPCA", "G-PCA"):
    for energy in (99.0, 99.9, 99.99, 99.999):
        start = time.perf_counter()
        f = simple.AnimationCompression(Input=reader, Method=method, EnergyThreshold=energy, QuantizationBits=12)
        field = series.fetch(f, times[0]).GetFieldData()
        seconds = time.perf_counter() - start
        value = lambda name: field.GetArray(name).GetValue(0)
        simple.Delete(f)
        agc = os.path.join(work, "out.agc")
        simple.SaveData(agc, proxy=reader, Method=method, EnergyThreshold=energy, QuantizationBits=12)
        print("| %s | %g | 12 | %d | %.3f | %.3f | %.4f | %.4f | %.4g | %.1f |" % (
            method if method in ("M-OPCA", "G-PCA") else "SA-" + method, energy, value("CompressedBytes"),
            value("BitsPerVertexFrame"), value("GeometryBitsPerVertexFrame"), value("KGError"), sted(agc),
            value("MaxError"), seconds))
print("\nSegmentation of a generated 20,000-vertex, 600-frame sequence (6 blocks), Core alone:\n")
print("```\n" + subprocess.run([args.tool, "segmentation", "20000", "600"], check=True, capture_output=True,
                                 text=True).stdout.strip() + "\n```")
