#!/usr/bin/env bash
# Fuzzes every input parser: builds the libFuzzer targets (clang, -DNEUMANN_FUZZ=ON, ASan + UBSan)
# and runs each for SECONDS on its seed corpus, NEU_FUZZ_JOBS targets at a time (default: the
# number of cores).
#   tools/fuzz.sh SECONDS [TARGET ...]     targets: scene_json scene_mitsuba obj ply hdr pfm texture
# New inputs go to build-fuzz/corpus/<target>/, crashes and hangs to build-fuzz/artifacts/<target>/;
# the script exits non-zero if any target found one. Turn each into a regression input
# (tests/fuzz/regressions/<target>/), which ctest replays in every build.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${1:?usage: tools/fuzz.sh SECONDS [TARGET ...]}"
shift
all=(scene_json scene_mitsuba obj ply hdr pfm texture)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")
build_dir="${NEU_FUZZ_BUILD_DIR:-build-fuzz}"
jobs="${NEU_FUZZ_JOBS:-$(nproc)}"

. tools/install_missing.sh
install_missing clang-14 libclang-rt-14-dev

echo "== building the fuzz targets ($build_dir)"
CXX=clang++-14 cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DNEUMANN_FUZZ=ON \
  -DNEU_BUILD_TESTS=OFF -DNEU_BUILD_BENCH=OFF -DNEU_ENABLE_EMBREE=OFF >/dev/null
cmake --build "$build_dir" -j "$(nproc)" --target "${targets[@]/#/fuzz_}"

export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
run_one() {
  local t="$1" corpus="$build_dir/corpus/$1" artifacts="$build_dir/artifacts/$1"
  mkdir -p "$corpus" "$artifacts"
  local dict=()
  [ -f "tests/fuzz/dict/$t.dict" ] && dict=("-dict=tests/fuzz/dict/$t.dict")
  "$build_dir/fuzz/fuzz_$t" "$corpus" "tests/fuzz/corpus/$t" "${dict[@]}" -max_total_time="$seconds" \
    -timeout=20 -rss_limit_mb=3072 -artifact_prefix="$artifacts/" -print_final_stats=1 \
    >"$build_dir/fuzz-$t.log" 2>&1 || true
  echo "== $t: $(grep -E '^stat::number_of_executed_units' "$build_dir/fuzz-$t.log" | awk '{print $2}') runs," \
       "$(ls "$corpus" | wc -l) corpus inputs, $(ls "$artifacts" | wc -l) findings (log: $build_dir/fuzz-$t.log)"
}
running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then wait -n; running=$((running - 1)); fi
done
wait

# crash-, leak-, oom- and timeout- inputs fail the run; slow-unit- inputs (over 10 s, under the
# timeout) are only listed.
found=0
for t in "${targets[@]}"; do
  bad=$(ls "$build_dir/artifacts/$t" 2>/dev/null | grep -v '^slow-unit-' | tr '\n' ' ' || true)
  slow=$(ls "$build_dir/artifacts/$t" 2>/dev/null | grep '^slow-unit-' | tr '\n' ' ' || true)
  [ -n "$bad" ] && { found=1; echo "!! $t found: $bad"; }
  [ -n "$slow" ] && echo "-- $t: slow inputs (over 10 s): $slow"
done
exit "$found"
