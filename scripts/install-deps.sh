#!/usr/bin/env bash
# Installs the Debian packages the suite needs, only those that are missing.
# Called by `make run`, `make test` and .ci/run; safe to run again.
set -euo pipefail

packages=(
  build-essential cmake git pkg-config
  libeigen3-dev            # linear algebra
  coinor-libipopt-dev      # interior-point NLP solver
  libnlopt-cxx-dev         # NLopt C++ API
  nlohmann-json3-dev       # JSON
  libgtest-dev libgmock-dev # unit tests
  libbenchmark-dev         # micro-benchmarks
  libglpk-dev coinor-libclp-dev # benchmark-only comparators (rrb_micro)
  libcli11-dev             # command line
  libssl-dev               # SHA-256 of problem content
  libmujoco-dev            # independent dynamics reference for the model tests
  libqhull-dev             # headers that the mujoco CMake target names
  liburdfdom-dev           # URDF reading for the spatial model (problems/model/urdf.cpp)
  liborocos-kdl-dev        # KDL: independent dynamics reference in the spatial-model tests and benchmarks
  gnuplot-nox              # plots in reports
  libpng-dev               # the report test decodes the PNGs
  clang libclang-rt-14-dev # libFuzzer and the sanitizer runtimes (make fuzz)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
