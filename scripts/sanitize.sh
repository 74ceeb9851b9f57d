#!/usr/bin/env bash
# The Core and VTK-level tests built with AddressSanitizer and
# UndefinedBehaviorSanitizer in a second build directory; any report fails.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${ANIMGC_SANITIZE_DIR:-$root/build-asan}"
bash "$root/scripts/install-deps.sh"
# -O1 -g1 (line tables), as AddressSanitizer's documentation advises: the
# build is most of this script's time, and reports still name file and line.
cmake -S "$root" -B "$build" -G Ninja -DBUILD_SHARED_LIBS=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DANIMGC_SANITIZE=address,undefined
cmake --build "$build" -j "$(nproc)" --target AnimGCCoreTests TestAnimGCPipeline TestDefaultsMirrorCore
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" -R '^(Core|VTK)\.'
