#!/usr/bin/env bash
# Command (1) of the README: install what is missing, build in Release, run the
# default benchmark suite (validation and paper scenes) into results/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install_dependencies.sh"
"$root/scripts/build.sh"
build="${BUILD_DIR:-$root/build}"
"$build/bin/beamcontact" suite default --results "$root/results" --runs "$root/runs"
