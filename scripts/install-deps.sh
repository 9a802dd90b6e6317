#!/usr/bin/env bash
# Installs the Debian packages dyadic needs to build, test and benchmark.
# Idempotent: packages already present are skipped by apt-get.
set -euo pipefail
PKGS=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libsuitesparse-dev
  libcli11-dev libfmt-dev libyaml-cpp-dev nlohmann-json3-dev libmujoco-dev
  libgtest-dev libgmock-dev libbenchmark-dev libgmp-dev
  python3 python3-numpy python3-matplotlib python3-yaml graphviz
  clang-14 libclang-rt-14-dev
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
