#!/usr/bin/env bash
# The peers of the array benchmark in a venv of their own (Debian has no
# SZ3): PyPI's hdf5plugin (SZ3, ZFP filters for h5py), zfpy, zstandard, and
# scikit-fem for a larger plate simulation. Prints the venv's python.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="${ANIMGC_PEERS_VENV:-$root/build/peers-venv}"
if [ ! -x "$venv/bin/python" ]; then
  /usr/bin/python3 -m venv "$venv" >&2
fi
if ! "$venv/bin/python" -c "import h5py, hdf5plugin, zfpy, zstandard, skfem, scipy" 2>/dev/null; then
  "$venv/bin/pip" install -q numpy scipy h5py hdf5plugin zfpy zstandard scikit-fem >&2
fi
echo "$venv/bin/python"
