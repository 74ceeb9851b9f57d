"""Checks that two builds write the same .agc bytes: every method and the
rate targets on the generated sample, the reference sequences and a
block-isomorphic sequence (write_method_files.py), once with each build.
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

HERE = os.path.dirname(os.path.abspath(__file__))


def write_all(build, out, data, quick):
    launcher = os.path.join(build, "bin", "animgc-pvpython")
    command = [launcher, "--no-mpi", os.path.join(HERE, "write_method_files.py"), out, data]
    subprocess.run(command + (["--quick"] if quick else []), check=True, stdout=subprocess.DEVNULL)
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
        before = write_all(args.reference, os.path.join(work, "reference"), args.data, args.quick)
        after = write_all(args.build, os.path.join(work, "build"), args.data, args.quick)
    differ = [n for n in before if before[n] != after.get(n)] + [n for n in after if n not in before]
    for name in sorted(set(before) | set(after)):
        print("%-34s %s" % (name, "differs" if name in differ else "identical"))
    print("%d files, %d identical, %d differ" % (len(before), len(before) - len(differ), len(differ)))
    return 1 if differ or not before else 0


if __name__ == "__main__":
    sys.exit(main())
