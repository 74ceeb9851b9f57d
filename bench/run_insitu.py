"""In situ (examples/insitu/): the plate solver handing its steps to
Catalyst, which appends them to an .agc window by window. For each step
count: the run's wall time, the process's peak resident memory (GNU time),
and the file's bytes against the raw float32 points and arrays.

    python3 bench/run_insitu.py [--grid 201] [--steps 100,400,1600] [--frames-per-window 20]

Run from the repository with build/ built; prints a Markdown table."""
import argparse
import os
import re
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PVBATCH = os.path.join(ROOT, "build", "bin", "animgc-pvbatch")
EXAMPLE = os.path.join(ROOT, "examples", "insitu", "plate_simulation.py")


def run(out, steps, grid, window):
    """Wall seconds and peak resident MiB of one run of the example."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}
    done = subprocess.run(["/usr/bin/time", "-f", "TIME %e %M", PVBATCH, EXAMPLE, out, "--steps", str(steps),
                           "--grid", str(grid), "--frames-per-window", str(window)],
                          capture_output=True, text=True, env=env)
    if done.returncode != 0:
        raise SystemExit(done.stdout + done.stderr)
    seconds, kib = re.findall(r"TIME ([0-9.]+) ([0-9]+)", done.stderr)[-1]
    return float(seconds), int(kib) / 1024.0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", type=int, default=201)
    parser.add_argument("--steps", default="100,400,1600")
    parser.add_argument("--frames-per-window", type=int, default=20)
    args = parser.parse_args()
    nx, ny = args.grid, (args.grid - 1) // 2 + 1
    points, triangles = nx * ny, 2 * (nx - 1) * (ny - 1)
    print("| steps (%d points, %d triangles, W = %d) | run s | peak MiB | file bytes | raw float32 bytes | ratio |"
          % (points, triangles, args.frames_per_window))
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as work:
        for steps in (int(s) for s in args.steps.split(",")):
            out = os.path.join(work, "plate%d.agc" % steps)
            seconds, peak = run(out, steps, args.grid, args.frames_per_window)
            # Points, Displacement, Velocity (3 each), Temperature (1) per point; Slope per triangle.
            raw = steps * 4 * (points * 10 + triangles)
            size = os.path.getsize(out)
            print("| %d | %.1f | %.0f | %d | %d | %.1fx |" % (steps, seconds, peak, size, raw, raw / size), flush=True)


if __name__ == "__main__":
    main()
