#!/usr/bin/env bash
# Installs Hion's build and test dependencies from Debian's archive.
#
#   scripts/install-deps.sh            core: compiler, CMake, Eigen, Ceres, OpenBLAS, nlohmann-json, GoogleTest
#   scripts/install-deps.sh --cross    also the Cortex-M cross toolchain and QEMU
#
# Packages already present are skipped; nothing is installed when all are. Runs as root (no sudo
# needed) or through sudo when it is available.
set -euo pipefail

core=(g++ clang cmake ninja-build pkg-config libeigen3-dev libceres-dev libopenblas-dev nlohmann-json3-dev
      libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox python3)
cross=(gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm)

want=("${core[@]}")
for arg in "$@"; do
  case "$arg" in
    --cross) want+=("${cross[@]}") ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "install-deps.sh: unknown option '$arg' (try --help)" >&2; exit 2 ;;
  esac
done

missing=()
for pkg in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed' || missing+=("$pkg")
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -eq 0 ]; then as_root=()
elif command -v sudo >/dev/null 2>&1; then as_root=(sudo)
else echo "install-deps.sh: missing packages (${missing[*]}) and not root; install them or run as root" >&2; exit 1
fi

echo "install-deps.sh: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
