"""Checks that two builds write the same .agc bytes: every method and the
rate targets on the generated sample, the reference sequences and a
block-isomorphic sequence (write_method_files.py), and the parallel
writer's files of cow from 2 processes (write_parallel_files.py), once with
each build.
A restructuring that must not change the format runs it before it lands.

    python3 bench/run_file_identity.py --reference OLD_BUILD [--build build] [--quick]

Exits 1 and names the files that differ; prints one line per file.
"""
import argparse
import hashlib
import os
import subprocess
import sys
import tempfile

import parallel_runs

HERE = os.path.dirname(os.path.abspath(__file__))


def write_all(build, out, data, quick, pieces):
    """The hashes of every file one build writes: serially, and from 2 processes (pieces)."""
    launcher = os.path.join(build, "bin", "animgc-pvpython")
    command = [launcher, "--no-mpi", os.path.join(HERE, "write_method_files.py"), out, data]
    subprocess.run(command + (["--quick"] if quick else []), check=True, stdout=subprocess.DEVNULL)
    parallel_runs.run_script(os.path.join(build, "bin", "animgc-pvbatch"), 2,
                             os.path.join(HERE, "write_parallel_files.py"), "write", pieces, out)
    return {name: hashlib.sha256(open(os.path.join(out, name), "rb").read()).hexdigest()
            for name in sorted(os.listdir(out)) if name.endswith(".agc")}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--reference", required=True, help="the build to compare against")
    parser.add_argument("--build", default=os.path.join(HERE, "..", "build"))
    parser.add_argument("--data", default=os.path.join(HERE, "..", "..", "shared", "data"))
    parser.add_argument("--quick", action="store_true", help="cow and the generated sequences only")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="animgc-identity-") as work:
        prepared = subprocess.run([os.path.join(args.build, "bin", "animgc-pvpython"), "--no-mpi",
                                   os.path.join(HERE, "write_parallel_files.py"), "prepare",
                                   os.path.join(work, "pieces"), args.data], check=True, capture_output=True, text=True)
        pieces = prepared.stdout.strip().splitlines()[-1]
        before = write_all(args.reference, os.path.join(work, "reference"), args.data, args.quick, pieces)
        after = write_all(args.build, os.path.join(work, "build"), args.data, args.quick, pieces)
    differ = [n for n in before if before[n] != after.get(n)] + [n for n in after if n not in before]
    for name in sorted(set(before) | set(after)):
        print("%-34s %s" % (name, "differs" if name in differ else "identical"))
    print("%d files, %d identical, %d differ" % (len(before), len(before) - len(differ), len(differ)))
    return 1 if differ or not before else 0


if __name__ == "__main__":
    sys.exit(main())
