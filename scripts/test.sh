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
# A short run of the decoder fuzzer (build-fuzz/); scripts/fuzz.sh 600 for a longer one.
bash "$root/scripts/fuzz.sh" "${ANIMGC_FUZZ_SECONDS:-60}"
