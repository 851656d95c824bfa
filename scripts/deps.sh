#!/usr/bin/env bash
# Installs (as root) or names (otherwise) the Debian packages the build, tests and plots need.
# Idempotent and quiet when everything is present. Usage: scripts/deps.sh [--plots]
set -euo pipefail

want_plots=0
[ "${1:-}" = "--plots" ] && want_plots=1

missing=()
command -v cmake >/dev/null || missing+=(cmake)
command -v g++ >/dev/null || missing+=(g++)
command -v make >/dev/null || missing+=(make)
command -v valgrind >/dev/null || missing+=(valgrind)
[ -f /usr/include/gtest/gtest.h ] || missing+=(libgtest-dev)
[ -f /usr/include/benchmark/benchmark.h ] || missing+=(libbenchmark-dev)
[ -f /usr/include/hwy/highway.h ] || missing+=(libhwy-dev)
command -v mpirun >/dev/null || missing+=(openmpi-bin)      # the MPI rung (sph-mpi) and its tests
command -v mpicxx >/dev/null || missing+=(libopenmpi-dev)
if [ "$want_plots" = 1 ]; then  # the figures (plots/*.py) and the animation (plots/movie.py: Pillow for GIFs)
  for pair in matplotlib:python3-matplotlib numpy:python3-numpy PIL:python3-pil; do
    /usr/bin/python3 -c "import ${pair%%:*}" 2>/dev/null || missing+=("${pair#*:}")
  done
fi

[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null; then
  echo "deps: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
else
  echo "deps: missing Debian packages: ${missing[*]}" >&2
  echo "deps: install them with: sudo apt-get install ${missing[*]}" >&2
  exit 1
fi
