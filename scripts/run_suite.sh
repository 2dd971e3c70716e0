#!/usr/bin/env bash
# Command (1) of the README: install what is missing, build in Release, run the
# default benchmark suite (validation and paper scenes): tables and figures into
# results/default/, the run folders into runs/default/ (docs/harness.md).
# Extra arguments go to `beamcontact bench` (e.g. --jobs 4, --force).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install_dependencies.sh"
"$root/scripts/build.sh"
build="${BUILD_DIR:-$root/build}"
cd "$root"
"$build/bin/beamcontact" bench default --out results/default --runs runs/default "$@"
