#!/usr/bin/env bash
# Fuzzes the Core decoder with libFuzzer (with ASan and UBSan) for SECONDS
# (default 600), or for ANIMGC_FUZZ_RUNS inputs when that is set (then the
# run is the same on every machine: the test command's short run uses it),
# starting from generated seed files and the recorded
# regressions. A crash, a sanitizer report, a leak, an allocation above
# 4 GiB or an input taking over 20 s fails the run and leaves the input in
# build-fuzz/crashes/: add it to Testing/Fuzz/regressions once fixed. The
# mutations follow ANIMGC_FUZZ_SEED (default 1), so a run is repeatable.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-600}"
build="${ANIMGC_BUILD_DIR:-$root/build}"
fuzz="${ANIMGC_FUZZ_DIR:-$root/build-fuzz}"
bash "$root/scripts/install-deps.sh"
cmake -S "$root" -B "$build" -G Ninja -DBUILD_SHARED_LIBS=ON -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$build" --target animgc_fuzz_seeds
cmake -S "$root/Testing/Fuzz" -B "$fuzz" -G Ninja -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14
cmake --build "$fuzz" -j "$(nproc)"
mkdir -p "$fuzz/seeds" "$fuzz/corpus" "$fuzz/crashes"
"$build/bin/animgc_fuzz_seeds" "$fuzz/seeds" > /dev/null
# The corpus grows in build-fuzz/corpus across runs.
if [ -n "${ANIMGC_FUZZ_RUNS:-}" ]; then
  bound=(-runs="$ANIMGC_FUZZ_RUNS")
else
  bound=(-max_total_time="$seconds")
fi
"$fuzz/animgc_fuzz_decoder" "${bound[@]}" -rss_limit_mb=8192 -malloc_limit_mb=4096 -timeout=20 \
  -max_len=65536 -seed="${ANIMGC_FUZZ_SEED:-1}" -print_final_stats=1 -artifact_prefix="$fuzz/crashes/" \
  "$fuzz/corpus" "$fuzz/seeds" "$root/Testing/Fuzz/regressions"
