"""A larger plate simulation for bench/run_arrays.py: ../shared/tools/make_plate.py
run with a finer mesh (MESH below, about 10^5 points), converted to a .pvd
of .vtu frames by ../shared/tools/npz2pvd.py into build/bench-data/plate-large/.

Run:  python3 bench/make_large_plate.py [FRAMES]   (needs bench/setup_peers.sh's venv
and build/bin/animgc-pvpython; FRAMES defaults to 50: the solve takes about 15
minutes and 12 GB here, npz2pvd's LZMA about 30 s per frame of this size)
"""
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
TOOLS = os.path.join(ROOT, "..", "shared", "tools")
# 161 x 81 x 8 = 104,328 points (the tool's own plate: 49 x 25 x 3 = 3675).
ORIGINAL_MESH = "np.linspace(0, 4, 49), np.linspace(0, 2, 25), np.linspace(0, 0.12, 3)"
MESH = "np.linspace(0, 4, 161), np.linspace(0, 2, 81), np.linspace(0, 0.12, 8)"


def main():
    out = os.path.join(ROOT, "build", "bench-data", "plate-large")
    os.makedirs(out, exist_ok=True)
    npz = os.path.join(out, "plate-large.npz")
    python = subprocess.run(["bash", os.path.join(HERE, "setup_peers.sh")], check=True, capture_output=True,
                            text=True).stdout.strip()
    source = open(os.path.join(TOOLS, "make_plate.py")).read()
    if ORIGINAL_MESH not in source:
        sys.exit("make_plate.py no longer has the mesh line this script refines")
    source = source.replace(ORIGINAL_MESH, MESH)
    frames = int(sys.argv[1]) if len(sys.argv) > 1 else 50
    source = source.replace("nsteps = 0.04, 0.25, 0.5, 150", "nsteps = 0.04, 0.25, 0.5, %d" % frames, 1)
    # The tool run as it is, with the finer mesh: its own code, not a copy in this repository.
    subprocess.run([python, "-c", source, npz], check=True)
    subprocess.run([os.path.join(ROOT, "build", "bin", "animgc-pvpython"), os.path.join(TOOLS, "npz2pvd.py"), npz, out,
                    "plate-large"], check=True)
    os.remove(npz)


main()
