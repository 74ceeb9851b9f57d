#!/usr/bin/env bash
# The writers solvers use, for the real-input tests and benchmarks, in a venv
# of their own (Debian has no meshio): meshio and h5py (XDMF heavy data).
# Prints the venv's python.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="${ANIMGC_WRITERS_VENV:-$root/build/writers-venv}"
if [ ! -x "$venv/bin/python" ]; then
  /usr/bin/python3 -m venv "$venv" >&2
fi
if ! "$venv/bin/python" -c "import meshio, h5py, numpy" 2>/dev/null; then
  "$venv/bin/pip" install -q "meshio==5.3.5" h5py numpy >&2
fi
echo "$venv/bin/python"
