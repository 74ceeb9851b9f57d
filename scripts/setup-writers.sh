#!/usr/bin/env bash
# The writers solvers use (meshio, h5py) in their own venv; prints its python.
exec bash "$(dirname "${BASH_SOURCE[0]}")/venv.sh" writers
