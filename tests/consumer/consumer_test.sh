#!/usr/bin/env bash
# The library as a controller's project consumes it, three ways, each checked the same way:
#  1. find_package(stobench) from a prefix that `cmake --install` filled;
#  2. add_subdirectory(stobench sources), which must build the library targets only;
#  3. find_package from /usr after `apt install ./stobench-dev_*.deb` (made by CPack), removed again
#     at the end (only if this script installed it).
# Each consumer build runs tests/consumer/observe_log.cc (the super-twisting observer on a user's own
# model) on a log of samples, and its estimates must equal the bench's on the same log bit for bit
# (the same operations in the same order: no tolerance). The consumer's compile line must carry
# none of stobench's flags, and its link line none of the bench's dependencies nor our link options.
# Usage: consumer_test.sh BUILD_DIR   (a configured and built stobench build; prints its steps)
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:?usage: consumer_test.sh BUILD_DIR}" && pwd)
work=$(mktemp -d /tmp/stobench-consumer.XXXXXX)
deb_installed_here=0
if [ "$(id -u)" -eq 0 ]; then as_root=(); else as_root=(sudo); fi
cleanup() {
  if [ "$deb_installed_here" = 1 ]; then "${as_root[@]}" apt-get remove -y -qq stobench-dev >/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "consumer test FAILED: $*" >&2; exit 1; }

source "$repo/tests/consumer/reference_run.sh"   # defines make_reference LOG REFERENCE and MODEL_ARGS
make_reference "$work/log.csv" "$work/reference.csv"

# check_consumer NAME BUILD_DIR: the consumer's flags and link line, then its estimates.
check_consumer() {
  local name=$1 dir=$2
  local compile link
  compile=$(/usr/bin/python3 - "$dir/compile_commands.json" <<'PY'
import json, sys
entries = [e for e in json.load(open(sys.argv[1])) if e["file"].endswith("observe_log.cc")]
print(entries[0]["command"] if entries else "")
PY
)
  [ -n "$compile" ] || fail "$name: no compile command for observe_log.cc"
  for flag in -ffp-contract=off -fno-math-errno -Wpedantic -Wextra -Werror -fsanitize; do
    case " $compile " in *" $flag"*) fail "$name: the consumer's compile line carries stobench's $flag: $compile" ;; esac
  done
  link=$(cat "$dir/CMakeFiles/observe_log.dir/link.txt")
  if grep -Eiq 'ceres|glog|gflags|cli11|gtest|benchmark' <<<"$link"; then
    fail "$name: the consumer links a bench dependency: $link"
  fi
  case " $link " in
    *" -fuse-ld="* | *" -fsanitize"*) fail "$name: the consumer's link line carries stobench's link options: $link" ;;
  esac
  echo "  $name link line: $link"
  "$dir/observe_log" "$work/log.csv" "${MODEL_ARGS[@]}" >"$work/$name.csv"
  /usr/bin/python3 "$repo/tests/consumer/compare_estimates.py" "$work/reference.csv" "$work/$name.csv" ||
    fail "$name: its estimates differ from the bench's"
}

configure_and_build() {
  local dir=$1; shift
  cmake -S "$repo/tests/consumer" -B "$dir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF "$@" >"$dir.configure.log" 2>&1 || { cat "$dir.configure.log"; fail "configure $dir"; }
  cmake --build "$dir" --parallel 2 >"$dir.build.log" 2>&1 || { cat "$dir.build.log"; fail "build $dir"; }
}

echo "consumer 1/3: find_package from an installed prefix"
cmake --install "$build" --prefix "$work/prefix" --component development >/dev/null
[ -f "$work/prefix/include/stobench/estimators/super_twisting_observer.h" ] || fail "headers not under include/stobench"
configure_and_build "$work/find" -DCMAKE_PREFIX_PATH="$work/prefix"
check_consumer installed_prefix "$work/find"

echo "consumer 2/3: add_subdirectory of the sources"
configure_and_build "$work/subdir" -DSTOBENCH_SOURCE_DIR="$repo"
[ ! -e "$work/subdir/stobench/bench" ] || fail "add_subdirectory built the bench, not only the library"
grep -q "Ceres\|CLI11" "$work/subdir/CMakeCache.txt" && fail "add_subdirectory looked for the bench's packages (Ceres, CLI11)"
check_consumer add_subdirectory "$work/subdir"

echo "consumer 3/3: the Debian package"
(cd "$build" && cpack -G DEB -B "$work/deb" >"$work/cpack.log" 2>&1) || { cat "$work/cpack.log"; fail "cpack -G DEB"; }
deb=$(ls "$work"/deb/stobench-dev_*.deb)
if dpkg -s stobench-dev >/dev/null 2>&1; then fail "stobench-dev is already installed on this machine; remove it first"; fi
"${as_root[@]}" apt-get install -y -qq "$deb" >"$work/apt.log" 2>&1 || { cat "$work/apt.log"; fail "apt install $deb"; }
deb_installed_here=1
configure_and_build "$work/system"
grep -q "stobench_DIR:PATH=/usr/" "$work/system/CMakeCache.txt" || fail "find_package did not find the package under /usr"
check_consumer debian_package "$work/system"
echo "consumer: all three builds agree with the bench bit for bit"
