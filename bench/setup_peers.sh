#!/usr/bin/env bash
# The benchmarks' peers (SZ3, ZFP, zstd, scikit-fem) in their own venv; prints its python.
exec bash "$(dirname "${BASH_SOURCE[0]}")/../scripts/venv.sh" peers
