#!/bin/sh
# Tools for the store crate's interop tests on Debian/Ubuntu CI runners:
# libhdf5 (for --features libhdf5), h5dump, and h5py for .ci/check_hdf5.py.
set -eu
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update
$SUDO apt-get install -y libhdf5-dev hdf5-tools
python3 -m pip install h5py
