"""Speed at scale (issue 19): the Core's S-CPCA encode and decode of the
generated waving sheet (animgc_bench large) as the points and the frames
grow, on one thread and on every core, beside SZ3 and ZFP on the same
points at AnimGC's largest error (bench/speed_peers.py in the peers' venv).

    /usr/bin/python3 bench/run_speed.py [--build build] [--quick]  > bench/results/speed-report.md

Writes bench/results/speed.jsonl (one line per run), docs/images/speed-scaling.png,
and prints the Markdown tables for docs/BENCHMARKS.md. Times move by 25 %
between runs on these machines: read the ratios.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

HERE = os.path.dirname(os.path.abspath(__file__))
RESULTS = os.path.join(HERE, "results", "speed.jsonl")
IMAGE = os.path.join(HERE, "..", "docs", "images", "speed-scaling.png")
SCPCA = 3
POINTS = [10**4, 3 * 10**4, 10**5, 3 * 10**5, 10**6]  # at 100 frames
FRAMES = [100, 200, 400, 800, 1600]  # at 10^4 points
PEER_POINTS = {10**5, 10**6}


def bench(build, points, frames, threads, dump=None):
    command = [os.path.join(build, "bin", "animgc_bench"), "large", str(points), str(frames), str(SCPCA),
               "--threads", str(threads)] + (["--dump", dump] if dump else [])
    done = subprocess.run(command, check=True, capture_output=True, text=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def peers(dump, bound):
    venv = subprocess.run(["bash", os.path.join(HERE, "setup_peers.sh")], check=True, capture_output=True,
                          text=True).stdout.strip().splitlines()[-1]
    done = subprocess.run([venv, os.path.join(HERE, "speed_peers.py"), dump, repr(bound)], check=True,
                          capture_output=True, text=True, cwd=HERE)
    return json.loads(done.stdout.strip().splitlines()[-1])


def measure(build, quick):
    runs = []
    points = POINTS[:3] if quick else POINTS
    frames = FRAMES[:3] if quick else FRAMES
    with tempfile.TemporaryDirectory(prefix="animgc-speed-") as work:
        for p in points:
            dump = os.path.join(work, "sheet.f32") if p in PEER_POINTS else None
            for threads in (1, 0):
                r = bench(build, p, 100, threads, dump if threads == 0 else None)
                r["series"] = "points"
                if threads == 0 and dump:
                    r["peers"] = peers(dump, r["max_error"])
                    os.remove(dump)
                runs.append(r)
                print(json.dumps(r), file=sys.stderr)
        for f in frames:
            for threads in (1, 0):
                r = bench(build, 10**4, f, threads)
                r["series"] = "frames"
                runs.append(r)
                print(json.dumps(r), file=sys.stderr)
    with open(RESULTS, "w") as out:
        for r in runs:
            out.write(json.dumps(r) + "\n")
    return runs


def report(runs):
    cores = max(r["threads"] for r in runs)
    print("S-CPCA, K = 5, 99.99 %% energy, 12 bits, default prediction; the generated waving sheet "
          "(`animgc_bench large`); MB/s of float32 input; %d cores.\n" % cores)
    for series, label in (("points", "points (100 frames)"), ("frames", "frames (10^4 points)")):
        print("| %s | encode s, 1 thread | encode s, %d threads | speed-up | MB/s | open s | frames MB/s | "
              "peak / raw | file bytes |" % (label, cores))
        print("|---|---|---|---|---|---|---|---|---|")
        key = "points" if series == "points" else "frames"
        one = {r[key]: r for r in runs if r["series"] == series and r["threads"] == 1}
        for r in runs:
            if r["series"] != series or r["threads"] == 1:
                continue
            o = one[r[key]]
            print("| %d | %.2f | %.2f | %.2fx | %.1f | %.3f | %.0f | %.2f | %d |" % (
                r[key], o["encode_seconds"], r["encode_seconds"], o["encode_seconds"] / r["encode_seconds"],
                r["encode_mb_per_s"], r["open_seconds"], r["decode_frames_mb_per_s"], r["peak_over_raw"],
                r["file_bytes"]))
        print()
    print("Against SZ3 and ZFP on the same float32 points at AnimGC's largest error (SZ3: best of three layouts):\n")
    print("| points x frames | max error | AnimGC encode s | SZ3 s | AnimGC / SZ3 | ZFP s | AnimGC bytes | "
          "SZ3 bytes | ZFP bytes |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in runs:
        if "peers" in r:
            p = r["peers"]
            print("| %d x %d | %.3g | %.2f | %.2f | %.1fx | %.2f | %d | %d | %d |" % (
                r["points"], r["frames"], r["max_error"], r["encode_seconds"], p["sz3_seconds"],
                r["encode_seconds"] / p["sz3_seconds"], p["zfp_seconds"], r["file_bytes"], p["sz3_bytes"],
                p["zfp_bytes"]))
    figure, axes = plt.subplots(1, 2, figsize=(10, 4))
    for axis, series, key, label in ((axes[0], "points", "points", "points (100 frames)"),
                                     (axes[1], "frames", "frames", "frames (10^4 points)")):
        for threads, style in ((1, "o-"), (cores, "s-")):
            rows = sorted((r[key], r["encode_seconds"]) for r in runs if r["series"] == series and r["threads"] == threads)
            axis.loglog([x for x, _ in rows], [y for _, y in rows], style, label="encode, %d thread%s" % (
                threads, "" if threads == 1 else "s"))
        rows = sorted((r[key], r["encode_seconds"]) for r in runs if r["series"] == series and r["threads"] == 1)
        x0, y0 = rows[0]
        slope = [(x, y0 * (x / x0) ** (1 if series == "points" else 2)) for x, _ in rows]
        axis.loglog([x for x, _ in slope], [y for _, y in slope], ":", color="grey",
                    label="linear" if series == "points" else "quadratic")
        axis.set_xlabel(label)
        axis.set_ylabel("seconds")
        axis.legend()
        axis.grid(True, which="both", alpha=0.3)
    figure.tight_layout()
    figure.savefig(IMAGE, dpi=100)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default=os.path.join(HERE, "..", "build"))
    parser.add_argument("--quick", action="store_true", help="up to 10^5 points and 400 frames")
    parser.add_argument("--report-only", action="store_true", help="report bench/results/speed.jsonl again")
    args = parser.parse_args()
    if args.report_only:
        runs = [json.loads(line) for line in open(RESULTS)]
    else:
        runs = measure(args.build, args.quick)
    report(runs)


if __name__ == "__main__":
    main()
