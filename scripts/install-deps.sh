#!/usr/bin/env bash
# The one list of Debian packages vtolkit needs to build, test, benchmark and plot.
# Idempotent: installs only what is missing, and runs `apt-get update` only when something is.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libboost-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  librandom123-dev libtbb-dev
  openmpi-bin libopenmpi-dev  # campaigns across ranks (docs/cluster.md); the build works without
  pybind11-dev python3-dev python3-numpy python3-scipy python3-matplotlib python3-pytest python3-yaml
  # firmware: Cortex-M4F cross toolchain (C++ headers for Eigen) and the QEMU it runs under (docs/firmware.md)
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
  clang libfuzzer-14-dev  # fuzz/ (libFuzzer of Debian's clang 14)
  # docs site (make docs: Doxygen XML -> breathe, MyST pages, Python autodoc) and the executed notebooks
  doxygen python3-sphinx python3-breathe python3-myst-parser
  jupyter-nbconvert python3-nbconvert python3-nbformat python3-ipykernel
  python3-pandas python3-tqdm  # optional Python conveniences (Result.to_pandas, progress bars)
  python3-pip python3-setuptools python3-wheel  # pip install --no-build-isolation . (pyproject.toml)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
if ! $SUDO apt-get install -y --no-install-recommends "${missing[@]}"; then
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
