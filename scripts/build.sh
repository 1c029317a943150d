#!/usr/bin/env bash
# Installs what is missing, configures and builds stobench (Release, portable flags).
# Usage: scripts/build.sh [build-dir] [extra cmake arguments...] [-- target...]
# Builds every target unless targets follow "--". Used by demo.sh and test.sh; warnings are
# errors when CI=true.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${1:-$repo/build}"
shift || true
cmake_args=()
targets=()
while [ $# -gt 0 ]; do
  if [ "$1" = "--" ]; then
    shift
    targets=("$@")
    break
  fi
  cmake_args+=("$1")
  shift
done

bash "$repo/scripts/install_deps.sh"

werror=OFF
if [ "${CI:-}" = "true" ]; then werror=ON; fi
# Ninja for a new build directory: it compiles a target's sources while the libraries it links are
# still being built, where make waits for them, which keeps both of CI's cores busy. A directory
# configured before keeps its generator.
generator=()
if [ ! -f "$build_dir/CMakeCache.txt" ] && command -v ninja >/dev/null; then generator=(-G Ninja); fi
cmake -S "$repo" -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DSTOBENCH_WERROR="$werror" \
  "${cmake_args[@]}" >/dev/null
if [ ${#targets[@]} -gt 0 ]; then
  cmake --build "$build_dir" --parallel "$(nproc)" --target "${targets[@]}"
else
  cmake --build "$build_dir" --parallel "$(nproc)"
fi
