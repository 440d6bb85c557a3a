#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine for hexquant and builds it (Release) into ./build.
# Idempotent: re-running only installs what is missing and rebuilds what changed.
#   scripts/setup.sh            install packages, configure, build
#   BUILD_TYPE=Debug ASAN=ON scripts/setup.sh   AddressSanitizer build into ./build-asan
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake pkg-config
  libgmp-dev                       # exact rationals (gmpxx)
  libeigen3-dev                    # small dense/sparse linear algebra
  libsuitesparse-dev               # CHOLMOD sparse Cholesky (integer-grid map)
  coinor-libcbc-dev coinor-libclp-dev coinor-libosi-dev coinor-libcoinutils-dev  # MILP / LP
  libtbb-dev                       # parallel loops
  libgtest-dev                     # tests
  libcli11-dev nlohmann-json3-dev  # command line, JSON reports
  libpng-dev                       # PNG pictures (hexquant render)
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

BUILD_TYPE="${BUILD_TYPE:-Release}"
ASAN="${ASAN:-OFF}"
BUILD_DIR="${BUILD_DIR:-build}"
[ "$ASAN" = "ON" ] && BUILD_DIR="${BUILD_DIR/%build/build-asan}"
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE="$BUILD_TYPE" -DHEXQUANT_ASAN="$ASAN" >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
echo "hexquant built: $BUILD_DIR/bin/hexquant"
