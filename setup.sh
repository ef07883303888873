#!/usr/bin/env bash
# Installs topomap's dependencies from Debian 12 packages, unpacks the libcgal-demo meshes into
# data/external/ and builds a Release tree in build/. Idempotent and non-interactive; run as root.
#   bash setup.sh            set up and build
#   BUILD_DIR=dir bash setup.sh   build elsewhere (default: build)
set -euo pipefail
cd "$(dirname "$0")"

packages=(cmake g++ make libcgal-dev libcgal-demo libgmp-dev libmpfr-dev libeigen3-dev
          libsuitesparse-dev libopenblas0-pthread libboost-test-dev nlohmann-json3-dev)
# (OpenBLAS replaces the reference BLAS under CHOLMOD through Debian's alternatives.)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# Real meshes nobody here wrote: the data of Debian's libcgal-demo package.
archive=/usr/share/doc/libcgal-dev/data.tar.gz
if [[ ! -f data/external/.unpacked ]]; then
  [[ -f $archive ]] || { echo "setup: $archive missing (libcgal-demo not installed?)" >&2; exit 1; }
  rm -rf data/external && mkdir -p data/external
  tar -xzf "$archive" -C data/external --strip-components=2 data/meshes
  touch data/external/.unpacked
  echo "setup: unpacked $(ls data/external | wc -l) libcgal-demo meshes into data/external/"
fi

build=${BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2
