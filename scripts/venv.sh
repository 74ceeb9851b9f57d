#!/usr/bin/env bash
# A Python venv of the project's PyPI tools (Debian packages none of them),
# made on first use under build/ and printed as its python:
#   writers  meshio and h5py, the writers solvers use (real-input tests)
#   peers    SZ3 (hdf5plugin), ZFP (zfpy), zstandard, scikit-fem (benchmarks)
#   sperr    SPERR (numcodecs-wasm-sperr); its own venv because numcodecs
#            fails to import next to zfpy 1.0.1
# ANIMGC_<KIND>_VENV overrides the folder.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
kind="${1:?usage: venv.sh writers|peers|sperr}"
case "$kind" in
  writers) imports="meshio, h5py, numpy"; packages=("meshio==5.3.5" h5py numpy) ;;
  peers) imports="h5py, hdf5plugin, zfpy, zstandard, skfem, scipy"
         packages=(numpy scipy h5py hdf5plugin zfpy zstandard scikit-fem) ;;
  sperr) imports="numpy, numcodecs_wasm_sperr"; packages=(numpy numcodecs-wasm-sperr) ;;
  *) echo "venv.sh: unknown kind '$kind' (writers, peers or sperr)" >&2; exit 2 ;;
esac
override="ANIMGC_${kind^^}_VENV"
venv="${!override:-$root/build/$kind-venv}"
if [ ! -x "$venv/bin/python" ]; then
  /usr/bin/python3 -m venv "$venv" >&2
fi
if ! "$venv/bin/python" -c "import $imports" 2>/dev/null; then
  "$venv/bin/pip" install -q "${packages[@]}" >&2
fi
echo "$venv/bin/python"
