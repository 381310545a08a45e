#!/usr/bin/env bash
# Builds everything (src, tests, bench) with GCC and with clang 14, each in its own build folder
# with the project's warnings as errors, and runs the whole test suite in each. Not run by CI
# (it doubles the build time); run it after changes one compiler may reject.
#   tools/check_compilers.sh [gcc|clang ...]    (default: both)
# Build folders: build-gcc and build-clang (NEU_GCC_BUILD_DIR, NEU_CLANG_BUILD_DIR); NEU_JOBS jobs.
# Exits non-zero if either compiler fails to build warning-free or any test fails.
set -euo pipefail
cd "$(dirname "$0")/.."

jobs="${NEU_JOBS:-$(nproc)}"
compilers=("$@")
[ ${#compilers[@]} -eq 0 ] && compilers=(gcc clang)

. tools/install_missing.sh
for c in "${compilers[@]}"; do
  case "$c" in
    gcc) install_missing g++ ;;
    clang) install_missing clang-14 ;;
    *) echo "usage: tools/check_compilers.sh [gcc|clang ...]" >&2; exit 2 ;;
  esac
done

failed=()
for c in "${compilers[@]}"; do
  if [ "$c" = gcc ]; then
    cxx=g++ dir="${NEU_GCC_BUILD_DIR:-build-gcc}"
  else
    cxx=clang++-14 dir="${NEU_CLANG_BUILD_DIR:-build-clang}"
  fi
  echo "== $c: configuring and building $dir ($cxx, warnings are errors, $jobs jobs)"
  # CMAKE_COMPILE_WARNING_AS_ERROR (CMake >= 3.24) leaves CMake's own feature checks alone.
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
    -DCMAKE_COMPILE_WARNING_AS_ERROR=ON >/dev/null
  if ! cmake --build "$dir" -j "$jobs"; then
    failed+=("$c: build")
    continue
  fi
  echo "== $c: running the test suite"
  ctest --test-dir "$dir" --output-on-failure -j "$jobs" || failed+=("$c: tests")
done

if [ ${#failed[@]} -ne 0 ]; then
  printf '!! %s\n' "${failed[@]}"
  exit 1
fi
echo "== ${compilers[*]}: built warning-free and every test passed"
