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
  clang libclang-rt-14-dev  # make test-sanitize: clang 14's ASan/UBSan and libFuzzer runtimes (fuzz/)
  # `vtolkit report` (docs/report.md): the headless browser that tests the page (tests/report)
  chromium chromium-driver python3-selenium
  # docs site (make docs: Doxygen XML -> breathe, MyST pages, Python autodoc) and the executed notebooks
  doxygen python3-sphinx python3-breathe python3-myst-parser
  jupyter-nbconvert python3-nbconvert python3-nbformat python3-ipykernel
  python3-pandas python3-tqdm  # optional Python conveniences (Result.to_pandas, progress bars)
  python3-pip python3-setuptools python3-wheel  # pip install --no-build-isolation . (pyproject.toml)
)
# npm, for the page's pinned JavaScript (web/package-lock.json): Debian's, unless an npm is there
# already (a Node.js installed from elsewhere brings its own, and conflicts with Debian's npm)
if ! command -v npm >/dev/null 2>&1; then packages+=(nodejs npm); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# The page's JavaScript, from the npm registry at the versions of web/package-lock.json (`npm ci`),
# into web/node_modules; again only when the lock file changed since the last install.
install_web() {
  local web
  web="$(cd "$(dirname "${BASH_SOURCE[0]}")/../web" && pwd)"
  if [ -f "$web/node_modules/three/build/three.module.min.js" ] \
     && [ "$web/node_modules/.package-lock.json" -nt "$web/package-lock.json" ]; then
    echo "install-deps: web/node_modules up to date"
    return 0
  fi
  echo "install-deps: npm ci in web/"
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error)
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  install_web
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
install_web
