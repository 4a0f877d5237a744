#!/usr/bin/env bash
# Installs what pipewalker needs (Debian 12 packages) when missing, then configures and builds
# Release into build/. Sourced or run by scripts/run.sh and scripts/test.sh.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${PIPEWALKER_BUILD_DIR:-$here/build}"

packages=(build-essential cmake pkg-config
  libeigen3-dev libtbb-dev libnlopt-cxx-dev libhdf5-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libboost-dev
  libmuparser-dev libpagmo-dev libboost-serialization-dev
  zlib1g-dev libdeflate-dev liblz4-dev hdf5-filter-plugin
  python3-numpy python3-h5py python3-matplotlib python3-xarray python3-h5netcdf python3-pil
  python3-nbclient python3-nbformat python3-ipykernel python3-hdf5plugin
  pybind11-dev python3-pybind11 python3-dev python3-pytest python3-scipy
  python3-netcdf4 netcdf-bin        # the netCDF readers of tests/python/test_readers.py (netCDF-C's ncdump)
  dpkg-dev man-db)                  # cpack -G DEB's dpkg-shlibdeps; `man -l` in tests/install
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "pipewalker setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq "${missing[@]}" >/dev/null
fi

jobs="$(nproc 2>/dev/null || echo 2)"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$jobs"
