#!/usr/bin/env python3
"""Paired A/B of two builds opening the same file: `animgc_bench decode`
of the build before and of this one, in turn, PAIRS times; prints each
run's figures and, per figure, every run's value of both builds and the
median of the paired ratios (this build / the build before). Pairing keeps the ratio when the
machine's speed drifts; only the ratios mean anything between days.

    python3 bench/run_decode_pairs.py OLD/build/bin/animgc_bench build/bin/animgc_bench FILE.agc [PAIRS]
"""
import json
import statistics
import subprocess
import sys

FIGURES = ["open_seconds", "later_blocks_seconds", "frames_seconds", "open_every_block_seconds"]


def decode(bench, path):
    out = subprocess.run([bench, "decode", path], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    before, this, path = sys.argv[1:4]
    pairs = int(sys.argv[4]) if len(sys.argv) == 5 else 3
    runs = {"before": [], "this": []}
    for _ in range(pairs):
        for name, bench in (("before", before), ("this", this)):
            runs[name].append(decode(bench, path))
            print(name, json.dumps({k: runs[name][-1][k] for k in FIGURES}), flush=True)
    for key in FIGURES:
        old = [r[key] for r in runs["before"]]
        new = [r[key] for r in runs["this"]]
        ratios = [n / o for n, o in zip(new, old)]
        print(f"{key}: before {' / '.join(f'{v:.3f}' for v in old)}, this {' / '.join(f'{v:.3f}' for v in new)}, "
              f"median ratio {statistics.median(ratios):.3f} (min {min(ratios):.3f}, max {max(ratios):.3f})")


if __name__ == "__main__":
    main()
