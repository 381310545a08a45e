#!/usr/bin/env bash
# Reruns the statistical test binaries over many seeds (NEU_TEST_SEED shifts every fixed seed)
# and prints each test's failure count: a healthy test at family level 0.01 fails about 0.2 times
# in 20 seeds; one that never fails and never catches its negative control is too weak.
#   bench/seed_sweep.sh [build-dir] [seeds] [binaries...]
set -uo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
seeds="${2:-20}"
shift 2 2>/dev/null || true
binaries=("$@")
[ ${#binaries[@]} -gt 0 ] || binaries=(test_core test_materials test_samplers test_lights test_film test_integrators)
declare -A fails
for b in "${binaries[@]}"; do
  for s in $(seq 1 "$seeds"); do
    out=$(NEU_TEST_SEED=$s "$build/tests/$b" --gtest_brief=1 2>&1)
    while read -r name; do
      [ -n "$name" ] && fails["$b $name"]=$(( ${fails["$b $name"]:-0} + 1 ))
    done < <(printf '%s\n' "$out" | sed -n 's/^\[  FAILED  \] \([A-Za-z0-9_./]*\).*/\1/p' | sort -u)
  done
  echo "$b: $seeds seeds done" >&2
done
echo "failures over $seeds seeds (tests not listed never failed):"
for k in "${!fails[@]}"; do echo "  ${fails[$k]}  $k"; done | sort -rn
