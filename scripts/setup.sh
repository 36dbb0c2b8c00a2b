#!/usr/bin/env bash
# Installs the Debian 12 packages fbsched needs (idempotent: apt-get update once, only when something is
# missing), then configures and builds in Release into build/.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(g++ cmake ninja-build pkg-config liberfa-dev libhealpix-cxx-dev libsqlite3-dev libcairo2-dev libyaml-cpp-dev libboost-dev
          libcli11-dev libfmt-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev libopenmpi-dev
          openmpi-bin libpagmo-dev pybind11-dev python3-dev python3-numpy python3-pytest
          libcpp-httplib-dev libjs-chart.js chromium python3-healpy python3-matplotlib sqlite3)
# libjs-chart.js: the report's interactive charts; chromium: the test that opens the report in a browser;
# python3-healpy and python3-matplotlib: examples/python; sqlite3: the bench scripts' queries.
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --parallel "$(nproc)"
