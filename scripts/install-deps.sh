#!/usr/bin/env bash
# Installs the Debian packages spool needs that are missing, and nothing else.
#   scripts/install-deps.sh         what `make demo` and `make test` need
#   scripts/install-deps.sh --cortex-m4   also the ARM cross-compiler, newlib and qemu (make cortex-m4)
#   scripts/install-deps.sh --ci    all of it: also clang 14 with its sanitizer runtime (CI's extra builds)
set -euo pipefail

packages=(cmake make g++ libeigen3-dev libboost-dev catch2 libbenchmark-dev valgrind python3 gnuplot-nox)
if [[ "${1:-}" == "--ci" ]]; then
  packages+=(clang-14 libclang-rt-14-dev)
fi
if [[ "${1:-}" == "--ci" || "${1:-}" == "--cortex-m4" ]]; then
  packages+=(gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

echo "spool: installing missing Debian packages: ${missing[*]}"
if [[ $(id -u) -eq 0 ]]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1; then
  sudo=(sudo)
else
  echo "spool: these packages are missing and neither root nor sudo is available: ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
