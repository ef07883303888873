#!/usr/bin/env bash
# Installs topomap's dependencies from Debian 12 packages, unpacks the libcgal-demo meshes into
# data/external/ and builds a Release tree in build/. Idempotent and non-interactive; run as root.
#   bash setup.sh            set up and build
#   BUILD_DIR=dir bash setup.sh   build elsewhere (default: build)
#   bash setup.sh --sanitize  also build build-sanitize/: clang-16 with AddressSanitizer and
#                             UndefinedBehaviorSanitizer, and the libFuzzer targets of tests/fuzz
set -euo pipefail
cd "$(dirname "$0")"

sanitize=0
for arg in "$@"; do
  case $arg in
    --sanitize) sanitize=1 ;;
    *) echo "setup: unknown option $arg (expected --sanitize)" >&2; exit 2 ;;
  esac
done

packages=(cmake g++ make libcgal-dev libcgal-demo libgmp-dev libmpfr-dev libeigen3-dev
          libsuitesparse-dev libopenblas0-pthread libboost-test-dev nlohmann-json3-dev
          python3-dev pybind11-dev python3-numpy python3-pytest povray time libcpp-httplib-dev chromium)
# (cpp-httplib serves `topomap view`; Chromium runs its browser tests, headless)
# (POV-Ray renders paper_repro's figures; GNU time measures its peak memory)
# (the Python module and its tests are for Debian's /usr/bin/python3)
# (OpenBLAS replaces the reference BLAS under CHOLMOD through Debian's alternatives.)
command -v npm >/dev/null || packages+=(nodejs npm)
((sanitize)) && packages+=(clang-16 libfuzzer-16-dev libclang-rt-16-dev)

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
# The viewer's page loads three.js from the build tree; its browser tests drive Chromium with
# playwright-core. Both from the npm registry, at the versions package-lock.json pins.
install_web_packages() {
  local web=$1/web
  mkdir -p "$web"
  if ! cmp -s src/view/web/package-lock.json "$web/package-lock.json" || [[ ! -d $web/node_modules/three ]]; then
    cp src/view/web/package.json src/view/web/package-lock.json "$web/"
    (cd "$web" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
    echo "setup: installed three.js and playwright-core into $web/node_modules"
  fi
}
install_web_packages "$build"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2

if ((sanitize)); then
  # -O1 keeps the sanitized suite fast enough; any report stops the program (TOPOMAP_SANITIZE).
  CC=clang-16 CXX=clang++-16 cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only" -DTOPOMAP_SANITIZE=ON -DTOPOMAP_FUZZ=ON \
    "-DTOPOMAP_REFERENCE_BUILD=$(cd "$build" && pwd)" \
    -DTOPOMAP_BUILD_BENCHMARKS=OFF >/dev/null
  install_web_packages build-sanitize
  cmake --build build-sanitize -j2
fi
