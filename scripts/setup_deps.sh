#!/usr/bin/env bash
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#
# scripts/setup_deps.sh [BUILD_DIR]
#
# Installs every Debian 12 package motionslam needs, when missing (apt-get, no recommends; needs
# root or sudo only if something is missing), and a Python venv in BUILD_DIR/venv (default
# build/venv) with the Python tools the scripts and tests use (evo for the evaluator cross-check; lcm and
# mcap for scripts/lcm_to_mcap.py).
# Idempotent: a second run installs nothing and returns at once.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${1:-$root/build}

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libopencv-dev libopencv-contrib-dev
  libceres-dev libsuitesparse-dev
  liblcm-dev liblcm-bin liblcm-java libglib2.0-dev libopenni2-dev
  libpcl-dev libflann-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  default-jdk-headless libjchart2d-java
  iproute2 python3-venv time faketime doxygen
  clang libfuzzer-14-dev libclang-rt-14-dev
  libboost-dev libjs-three chromium chromium-driver python3-selenium
)
python_packages=(evo==1.38.1 lcm==1.5.3 mcap==1.6.0)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "setup_deps: installing ${#missing[@]} Debian packages: ${missing[*]}"
  sudo=()
  if [[ $(id -u) -ne 0 ]]; then
    if command -v sudo >/dev/null; then
      sudo=(sudo)
    else
      echo "setup_deps: error: packages are missing and this is not root (no sudo): ${missing[*]}" >&2
      exit 1
    fi
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -q
  "${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "setup_deps: all ${#packages[@]} Debian packages present"
fi

venv=$build_dir/venv
want=$(printf '%s\n' "${python_packages[@]}")
if [[ -x $venv/bin/python3 ]] && [[ -f $venv/.motionslam-requirements ]] &&
  [[ $(cat "$venv/.motionslam-requirements") == "$want" ]] && "$venv/bin/python3" -c "import evo, lcm, mcap" 2>/dev/null; then
  echo "setup_deps: Python venv $venv ready"
else
  echo "setup_deps: creating Python venv $venv (${python_packages[*]})"
  rm -rf "$venv"
  mkdir -p "$build_dir"
  python3 -m venv "$venv"
  "$venv/bin/python3" -m pip install --quiet --disable-pip-version-check "${python_packages[@]}"
  printf '%s\n' "$want" >"$venv/.motionslam-requirements"
fi
