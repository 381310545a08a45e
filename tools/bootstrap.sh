#!/usr/bin/env bash
# One-command set-up on a fresh Debian machine: installs what is missing, builds, then either
# renders the bundled default scene (`render`) or runs every test (`test`).
#   tools/bootstrap.sh render   -> out/cornell-box.png
#   tools/bootstrap.sh test     -> the whole ctest suite, then again built with ASan + UBSan
#                                  (NEU_SANITIZERS=0 skips that second pass); where
#                                  ../shared/scenes exists, NEU_REQUIRE_SCENES=1 turns a
#                                  test skipped for missing shared data into a failure; test
#                                  also installs chromium, for the report test (NEU_REQUIRE_CHROMIUM=1);
#                                  the Python module's tests must run (NEU_REQUIRE_PYTHON=1)
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:-render}"
build_dir="${NEU_BUILD_DIR:-build}"
jobs="${NEU_JOBS:-$(nproc)}"

packages=(build-essential cmake ninja-build pkg-config libtbb-dev libopenexr-dev libstb-dev
          nlohmann-json3-dev libpugixml-dev libtinygltf-dev libcpp-httplib-dev libcli11-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev libembree-dev python3)
# The tests open the HTML report of `neumann compare` and the live preview (through ChromeDriver)
# in headless Chromium, build and test the Python module (python/) and render with `mpirun -np 2`
# (docs/distributed.md).
if [ "$mode" = test ]; then packages+=(chromium chromium-driver pybind11-dev python3-dev python3-numpy python3-pytest libopenmpi-dev openmpi-bin); fi
. tools/install_missing.sh
install_missing "${packages[@]}"

echo "== configuring and building ($build_dir, $jobs jobs)"
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
# Rendering needs only the renderer; the tests need everything (tests, benchmarks).
if [ "$mode" = render ]; then
  cmake --build "$build_dir" -j "$jobs" --target neumann
else
  cmake --build "$build_dir" -j "$jobs"
fi

case "$mode" in
  render)
    mkdir -p out
    "$build_dir/neumann" render scenes/cornell-box.json -o out/cornell-box.png
    echo "== the image is at $(pwd)/out/cornell-box.png"
    ;;
  test)
    # Where the shared test data are installed, a test that needs them must not skip.
    if [ -d "${NEU_SCENES_DIR:-../shared/scenes}" ]; then
      export NEU_REQUIRE_SCENES="${NEU_REQUIRE_SCENES:-1}"
    fi
    # Chromium was installed above: the report test must run, not skip.
    export NEU_REQUIRE_CHROMIUM="${NEU_REQUIRE_CHROMIUM:-1}"
    # pybind11-dev and python3-dev were installed above: python.pytest must run, not skip
    # (the sanitizer build leaves the module out on purpose and still skips it).
    export NEU_REQUIRE_PYTHON="${NEU_REQUIRE_PYTHON:-1}"
    echo "== running the test suite (shared test data required: ${NEU_REQUIRE_SCENES:-0})"
    ctest --test-dir "$build_dir" --output-on-failure -j "$jobs"
    if [ "${NEU_SANITIZERS:-1}" != 0 ]; then
      san_dir="${NEU_SANITIZE_BUILD_DIR:-build-asan}"
      # In unity batches, the tests' own code at -O0 (CMakeLists.txt, tests/CMakeLists.txt), and
      # line tables only for debug information (-g1: the reports' stack traces keep their files and
      # lines; full -g made this build 40 % longer): its compile time matters more than its speed.
      echo "== building with AddressSanitizer and UndefinedBehaviorSanitizer ($san_dir, -O1 -g1, unity batches)"
      cmake -S . -B "$san_dir" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
        -DNEU_SANITIZE=ON -DNEU_BUILD_BENCH=OFF -DNEU_UNITY_BUILD=ON -DNEU_TEST_COMPILE_OPTIONS=-O0 >/dev/null
      cmake --build "$san_dir" -j "$jobs"
      echo "== running the test suite under the sanitizers (any report fails it)"
      # The long statistical estimates (the photon, VCM, many-light and Metropolis integrators, the
      # block-by-block BDPT and light-tracing agreements, the importers' region-by-region Cornell
      # boxes; minutes at -O1 with ASan) and the two-rank render of every integrator (40 s) are left
      # to the optimised run above; their code runs here all the same, in the bit-identity, Ctrl-C
      # and command-line tests of every integrator and the other MPI tests.
      ASAN_OPTIONS=halt_on_error=1:detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
        ctest --test-dir "$san_dir" --output-on-failure -j "$jobs" --timeout 1800 \
          -E '^(integrators\.((PhotonClosedSphere|PhotonCornell|VcmClosedSphere|VcmCornell|VcmAndSppm|ManyLightsClosedSphere|ManyLightsCornell|Lightcuts|MltClosedSphere|MltCornell|BdptWeights|VcmThinLens|BdptStrategies)\.|Agreement\.(LightTracerMatchesPathTracerWhereItCanSee|BdptMatchesPathTracerEverywhere)$)|scene_import\.[A-Za-z]+Import\.CornellBoxMatchesTheJsonVersionRegionByRegion$|app\.MpiRender\.EveryIntegratorGivesTheOneProcessImageWithTwoRanks$)'

    fi
    ;;
  *)
    echo "usage: tools/bootstrap.sh render|test" >&2
    exit 2
    ;;
esac
