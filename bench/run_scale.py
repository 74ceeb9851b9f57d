"""Issue 32's table from one run: the waving sheet (`animgc_bench large
POINTS FRAMES 3 --frames-per-window W`, S-CPCA, 2 threads) against SZ3 on
the same float32 points, window by window, at AnimGC's largest error
(bench/sheet_windows_peers.py). For each point count: encode, opening (the
reader's: the first window), decode of the frames, peak memory against a
window's raw bytes, file bytes; each as a ratio to SZ3 where the issue sets
one. "open + frames" adds the later windows' geometry decodes that playback
pays on the way; frames MB/s is the frames' reconstruction alone.

    python3 bench/run_scale.py [--points 100000,1000000] [--frames 100] [--frames-per-window 10]
        [--layout frames,tuples,components]

Run from the repository with build/ built and the peers venv
(bash scripts/venv.sh peers); prints a Markdown table."""
import argparse
import json
import os
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BENCH = os.path.join(ROOT, "build", "bin", "animgc_bench")


def last_json(command, **kwargs):
    done = subprocess.run(command, capture_output=True, text=True, **kwargs)
    if done.returncode != 0:
        raise SystemExit(" ".join(command) + ":\n" + done.stdout + done.stderr)
    return json.loads([line for line in done.stdout.splitlines() if line.startswith("{")][-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", default="100000,1000000")
    parser.add_argument("--frames", type=int, default=100)
    parser.add_argument("--frames-per-window", type=int, default=10)
    parser.add_argument("--layout", help="SZ3 in this layout only (default: the best of three per window)")
    args = parser.parse_args()
    peers = subprocess.run(["bash", os.path.join(ROOT, "scripts", "venv.sh"), "peers"], capture_output=True,
                           text=True, check=True).stdout.strip()
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for points in (int(p) for p in args.points.split(",")):
            agc = os.path.join(work, "sheet%d.agc" % points)
            encoded = last_json([BENCH, "large", str(points), str(args.frames), "3", agc,
                                 "--frames-per-window", str(args.frames_per_window)])
            decoded = last_json([BENCH, "decode", agc])
            command = [peers, os.path.join(ROOT, "bench", "sheet_windows_peers.py"), str(points), str(args.frames),
                       str(args.frames_per_window), repr(encoded["max_error"])]
            sz3 = last_json(command + (["--layout", args.layout] if args.layout else []),
                            cwd=os.path.join(ROOT, "bench"))
            rows.append((encoded, decoded, sz3))
            print(json.dumps(dict(animgc=encoded, decode=decoded, sz3=sz3)), flush=True)
    print()
    print("| points x %d frames, W = %d | encode s (AnimGC / SZ3) | open s | frames MB/s | open + frames s "
          "(/ SZ3 decompression) | peak / window raw | bytes (AnimGC / SZ3) |" % (args.frames, args.frames_per_window))
    print("|---|---|---|---|---|---|---|")
    for encoded, decoded, sz3 in rows:
        both = decoded["open_seconds"] + decoded["later_blocks_seconds"] + decoded["frames_seconds"]
        print("| %d | %.1f / %.1f = **%.2fx** | %.2f | %.0f | %.1f / %.1f = **%.2fx** | %.2f | %d / %d = %.2fx |" % (
            encoded["points"], encoded["encode_seconds"], sz3["sz3_seconds"], encoded["encode_seconds"] / sz3["sz3_seconds"],
            decoded["open_seconds"], decoded["frames_mb_per_s"], both, sz3["sz3_decode_seconds"],
            both / sz3["sz3_decode_seconds"], encoded["peak_over_window_raw"], encoded["file_bytes"], sz3["sz3_bytes"],
            encoded["file_bytes"] / sz3["sz3_bytes"]))
    print("| goal | at most 0.5x | under 0.5 at 10^6 | at least 1000 | at most 0.5x | a window | |")


if __name__ == "__main__":
    main()
