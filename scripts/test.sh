#!/usr/bin/env bash
# The full test suite: Core unit tests, VTK-level tests and pvpython tests;
# then the Core and VTK-level tests under sanitizers and a short fuzzing run.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${ANIMGC_BUILD_DIR:-$root/build}"
bash "$root/scripts/build.sh"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)"
# The Core and VTK-level tests again under ASan and UBSan (build-asan/).
bash "$root/scripts/sanitize.sh"
# A short, repeatable run of the decoder fuzzer (build-fuzz/, a fresh corpus,
# a fixed number of inputs); scripts/fuzz.sh 600 for a longer campaign.
rm -rf "$root/build-fuzz/corpus"
ANIMGC_FUZZ_RUNS="${ANIMGC_FUZZ_RUNS:-150000}" bash "$root/scripts/fuzz.sh"
