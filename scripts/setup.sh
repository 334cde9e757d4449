#!/usr/bin/env bash
# Installs what hertz needs from Debian's packages (only what is missing), then configures and
# builds.  Used by `make run`, `make test` and CI.  Usage: scripts/setup.sh [BUILD_DIR] [cmake args...]
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(build-essential cmake pkg-config libsundials-dev libsuitesparse-dev liblua5.4-dev
          libyaml-dev libfftw3-dev libhdf5-dev liblapacke-dev liblapack-dev libopenblas-dev libopenmpi-dev
          openmpi-bin gnuplot-nox python3 python3-numpy python3-h5py python3-scipy python3-yaml python3-numba
          python3-dev python3-setuptools python3-wheel python3-pip python3-venv python3-pytest
          python3-matplotlib python3-pil python3-sklearn  # python3-pil: tests/figures_test.sh reads the FRF PNG
          clang libclang-rt-14-dev)  # clang: ASan + UBSan (make test-asan) and libFuzzer (make fuzz)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build=${1:-build}
shift || true
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
fi
cmake --build "$build" -j"$(nproc)"
