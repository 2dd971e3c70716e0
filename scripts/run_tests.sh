#!/usr/bin/env bash
# Command (2) of the README: install what is missing, build in Release with
# warnings as errors, and run every test (unit, integration, benchmark, style).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install_dependencies.sh"
"$root/scripts/build.sh" -DBEAMCONTACT_WERROR=ON
cd "${BUILD_DIR:-$root/build}"
ctest --output-on-failure -j "${JOBS:-$(nproc)}"
