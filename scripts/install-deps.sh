#!/usr/bin/env bash
# Installs the Debian packages AnimGC needs to build, test and run (see
# ../shared/platform.md for why each is there). Does nothing when all are present.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git
  paraview paraview-dev python3-paraview libeigen3-dev libopenmesh-dev
  libutfcpp-dev libdouble-conversion-dev libopenmpi-dev python3-mpi4py python3-dev
  libavformat-dev libavcodec-dev libavutil-dev libswscale-dev
  qtbase5-dev qttools5-dev libqt5svg5-dev libqt5x11extras5-dev libqt5opengl5-dev
  qtxmlpatterns5-dev-tools
  libxml2-dev libhdf5-dev libnetcdf-dev libtiff-dev libpng-dev libjpeg-dev
  libglew-dev libgl2ps-dev libfreetype-dev libtheora-dev libexpat1-dev
  liblz4-dev liblzma-dev zlib1g-dev libboost-dev libgdal-dev
  libx11-dev libgl-dev libxt-dev
  libzstd-dev libgtest-dev libzfp-dev libdraco-dev libmeshoptimizer-dev libspectra-dev
  python3-numpy python3-scipy python3-matplotlib python3-pytest
  xvfb xauth x11-utils
  clang-14 libclang-rt-14-dev
  openmpi-bin
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
