#!/usr/bin/env bash
# Installs the Debian 12 packages the project builds with (run as root); clang and
# its runtimes (libclang-rt-14-dev) build the sanitizer and fuzzing stages.
# Only packages that are missing are installed; nothing else is downloaded.
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config
  libeigen3-dev libsuitesparse-dev libfcl-dev libccd-dev libnlopt-cxx-dev
  libbenchmark-dev libgtest-dev libgmock-dev
  libtomlplusplus-dev nlohmann-json3-dev libcli11-dev zlib1g-dev
  python3-matplotlib python3-numpy python3-jsonschema python3-meshio
  clang-format git
  clang libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_dependencies: all packages present"
  exit 0
fi
echo "install_dependencies: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
