#!/usr/bin/env bash
# Installs the Debian packages stobench needs, and only those that are missing (idempotent).
# Runs as root, or through sudo otherwise. Sourced by demo.sh and test.sh; also runnable alone.
set -euo pipefail

STOBENCH_DEBIAN_PACKAGES=(
  cmake ninja-build g++ make pkg-config git
  libeigen3-dev libceres-dev libbenchmark-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libcli11-dev
  python3 python3-matplotlib python3-numpy python3-scipy python3-jsonschema
  clang libclang-rt-14-dev clang-format lld
  slurm-wlm munge
)

missing=()
for pkg in "${STOBENCH_DEBIAN_PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -gt 0 ]; then
  echo "stobench: installing missing Debian packages: ${missing[*]}"
  if [ "$(id -u)" -eq 0 ]; then as_root=(); else as_root=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${as_root[@]}" apt-get update -qq
  # On CI (CI=true, a throwaway machine) dpkg skips its fsync after each file: measured on a fresh
  # Debian 12 with the packages already downloaded, 6 min 0 s with it and 2 min 59 s without. On a
  # user's machine it keeps them, so a crash during the install cannot leave a package half-written.
  unsafe_io=()
  if [ "${CI:-}" = "true" ]; then unsafe_io=(-o Dpkg::Options::=--force-unsafe-io); fi
  "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${unsafe_io[@]}" "${missing[@]}"
fi
