"""`animgc compress` end to end (read the .pvd in ParaView, encode, write,
and the compare its figures come from) on the generated waving sheet,
beside SZ3 and ZFP on the same float32 points at the error the file has
(issue 19). The .pvd series are made by bench/make_sheet_pvd.py into
build/bench-data/sheet-POINTS/ when absent.

    /usr/bin/python3 bench/run_cli_speed.py [--sizes 15830x222,100000x100,1000000x100] [--build build]

(15,830 x 222 is the size of the issue's "jump" sequence.)

Prints Markdown tables (the command against the peers, then its time
split by bench/cli_phases.py); one JSON line per run on stderr. The peak
resident size is the compress command's (its pvpython included); the
baseline is a pvpython that opened the .pvd's first frame and stopped.
"""
import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BASELINE = r"""
import sys
from paraview import simple
reader = simple.PVDReader(FileName=sys.argv[1])
reader.UpdatePipeline(reader.TimestepValues[0])
"""


def timed(command):
    """Wall seconds and peak resident MiB of a command (GNU time's %M)."""
    started = time.time()
    done = subprocess.run(["/usr/bin/time", "-f", "%M"] + command, capture_output=True, text=True)
    seconds = time.time() - started
    if done.returncode != 0:
        sys.exit("%s failed:\n%s" % (" ".join(command), done.stderr[-2000:]))
    return seconds, int(done.stderr.strip().splitlines()[-1]) / 1024.0, done.stdout


def sheet(build, points, frames):
    out = os.path.join(ROOT, "build", "bench-data", "sheet-%d-%d" % (points, frames))
    if not os.path.exists(os.path.join(out, "sheet.pvd")):
        subprocess.run([os.path.join(build, "bin", "animgc-pvpython"), "--no-mpi", os.path.join(HERE, "make_sheet_pvd.py"),
                        str(points), str(frames), out], check=True, stdout=subprocess.DEVNULL)
    return out


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--sizes", default="15830x222,100000x100,1000000x100", help="POINTSxFRAMES, comma-separated")
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    args = parser.parse_args()
    peers_python = subprocess.run(["bash", os.path.join(HERE, "setup_peers.sh")], check=True, capture_output=True,
                                  text=True).stdout.strip().splitlines()[-1]
    pvpython = os.path.join(args.build, "bin", "animgc-pvpython")
    rows = []
    for size in args.sizes.split(","):
        points, frames = (int(v) for v in size.split("x"))
        folder = sheet(args.build, points, frames)
        pvd, agc = os.path.join(folder, "sheet.pvd"), os.path.join(folder, "sheet.agc")
        baseline_script = os.path.join(folder, "baseline.py")
        with open(baseline_script, "w") as f:
            f.write(BASELINE)
        _, baseline_mb, _ = timed([pvpython, "--no-mpi", baseline_script, pvd])
        seconds, peak_mb, out = timed([os.path.join(args.build, "bin", "animgc"), "compress", pvd, agc, "--json"])
        figures = json.loads(out[out.index("{"):])
        peers = subprocess.run([peers_python, os.path.join(HERE, "speed_peers.py"), os.path.join(folder, "sheet.f32"),
                                repr(figures["MaxError"])], check=True, capture_output=True, text=True, cwd=HERE)
        p = json.loads(peers.stdout.strip().splitlines()[-1])
        phases = subprocess.run([pvpython, "--no-mpi", os.path.join(HERE, "cli_phases.py"), pvd,
                                 os.path.join(folder, "phases.agc")], check=True, capture_output=True, text=True)
        split = json.loads(phases.stdout.strip().splitlines()[-1])
        if split["compressed_bytes"] != figures["CompressedBytes"]:
            sys.exit("cli_phases.py wrote %d bytes, the timed command %d: not the same encode" % (
                split["compressed_bytes"], figures["CompressedBytes"]))
        row = dict(points=p["points"], frames=p["frames"], raw_mb=p["raw_float32_mb"], cli_seconds=seconds,
                   cli_peak_mb=peak_mb, baseline_mb=baseline_mb, agc_bytes=figures["CompressedBytes"],
                   max_error=figures["MaxError"], kg=figures["KGError"], **{k: p[k] for k in (
                       "sz3_seconds", "sz3_bytes", "sz3_max_error", "zfp_seconds", "zfp_bytes")},
                   **{"phase_" + k: v for k, v in split.items() if k != "compressed_bytes"})
        print(json.dumps(row), file=sys.stderr)
        rows.append(row)
    print_table(["points x frames", "raw MiB", "`animgc compress` s", "SZ3 s", "CLI / SZ3", "ZFP s", "CLI peak MiB",
                 "pvpython baseline MiB", "(peak - baseline) / raw", "AnimGC bytes", "SZ3 bytes", "max error"],
                [("%d x %d | %.0f | %.1f | %.2f | %.1fx | %.2f | %.0f | %.0f | %.2f | %d | %d | %.3g" % (
                    r["points"], r["frames"], r["raw_mb"], r["cli_seconds"], r["sz3_seconds"],
                    r["cli_seconds"] / r["sz3_seconds"], r["zfp_seconds"], r["cli_peak_mb"], r["baseline_mb"],
                    (r["cli_peak_mb"] - r["baseline_mb"]) / r["raw_mb"], r["agc_bytes"], r["sz3_bytes"],
                    r["max_error"])) for r in rows])
    print()
    print("Inside one pvpython (bench/cli_phases.py, a second compress), seconds:")
    print()
    print_table(["points x frames", "`import paraview.simple`", "open", "collect the frames",
                 "a loop of reader updates alone (after)", "encode and write"],
                [("%d x %d | %.2f | %.2f | %.2f | %.2f | %.2f" % (
                    r["points"], r["frames"], r["phase_import_simple"], r["phase_open"], r["phase_collect"],
                    r["phase_read_only"], r["phase_encode_write"])) for r in rows])


def print_table(header, lines):
    """A Markdown table: header names, then one 'a | b | c' line per row."""
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for line in lines:
        print("| " + line + " |")

if __name__ == "__main__":
    main()
