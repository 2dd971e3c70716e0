#!/usr/bin/env bash
# Configures and builds the project in Release into ./build (or $BUILD_DIR).
# Extra arguments go to the CMake configure step (e.g. -DBEAMCONTACT_WERROR=ON).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
jobs="${JOBS:-$(nproc)}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$build" -j "$jobs"
