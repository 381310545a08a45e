# One GoogleTest binary per test folder, linked against its layer; ctest labels: unit, stat, slow.
find_package(GTest REQUIRED)
include(GoogleTest)

# Test files whose file-local helpers (the closed sphere's series, a scene string, errors_of)
# share their names with another file's in the same folder: compiled on their own, outside the
# unity batches (NEU_UNITY_TESTS). A new clash shows as a redefinition error in a build.
set(NEU_TESTS_OUTSIDE_BATCHES
  app/convergence_test.cpp
  integrators/bdpt_strategies_test.cpp integrators/determinism_test.cpp integrators/film_outputs_test.cpp
  integrators/mlt_test.cpp integrators/photon_test.cpp integrators/vcm_test.cpp
  scene/self_intersection_test.cpp
  scene_import/mitsuba_errors_test.cpp scene_import/mitsuba_import_test.cpp
  scene_import/pbrt_errors_test.cpp scene_import/pbrt_import_test.cpp)
list(TRANSFORM NEU_TESTS_OUTSIDE_BATCHES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set_source_files_properties(${NEU_TESTS_OUTSIDE_BATCHES} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# Extra compile options for the test binaries only. The test command's sanitizer build gives -O0:
# the tests' own code compiles three times faster there, and the renders they run are library code,
# still at that build's -O1. Not for the folders whose tests do their heavy work in their own code
# (brute-force references, chi-square histograms): at -O0 those ran twice as long as they saved.
set(NEU_TEST_COMPILE_OPTIONS "" CACHE STRING "Extra compile options for the test binaries (a ;-list)")
set(NEU_TESTS_DOING_OWN_WORK accel lights materials range_search samplers)

function(neu_add_test_folder folder layer)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  set(target test_${folder})
  add_executable(${target} ${srcs})
  set_target_properties(${target} PROPERTIES UNITY_BUILD ${NEU_UNITY_TESTS} UNITY_BUILD_BATCH_SIZE ${NEU_UNITY_BATCH})
  if(NOT folder IN_LIST NEU_TESTS_DOING_OWN_WORK)
    target_compile_options(${target} PRIVATE ${NEU_TEST_COMPILE_OPTIONS})
  endif()
  if(NEU_UNITY_TESTS)
    # In a batch every test file is an included file, so GCC would warn that each fixture in an
    # anonymous namespace is the base of a test class "defined in a header"; and GCC 12's inlining
    # across a batch gives false -Wstringop-overflow reports inside std::vector::insert.
    target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage -Wno-stringop-overflow>)
  endif()
  target_link_libraries(${target} PRIVATE ${layer} neumann_warnings GTest::gtest GTest::gtest_main)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    NEU_SOURCE_DIR="${PROJECT_SOURCE_DIR}" NEU_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # NO_PRETTY_VALUES: a parameterised test is named by its name generator alone; CMake would
  # otherwise append gtest's "# GetParam() = ..." comment to every named instance.
  gtest_discover_tests(${target} TEST_PREFIX "${folder}." DISCOVERY_TIMEOUT 120 NO_PRETTY_VALUES
                       PROPERTIES LABELS ${folder})
endfunction()

neu_add_test_folder(core neu_core)
neu_add_test_folder(accel neu_accel)
neu_add_test_folder(io neu_io)
neu_add_test_folder(materials neu_materials)
neu_add_test_folder(samplers neu_samplers)
neu_add_test_folder(lights neu_lights)
neu_add_test_folder(range_search neu_range_search)
neu_add_test_folder(film neu_film)
neu_add_test_folder(scene neu_scene)
neu_add_test_folder(scene_file neu_scene_file)
neu_add_test_folder(integrators neu_integrators)
neu_add_test_folder(app neu_integrators)
# The pbrt-v4 and Mitsuba 3 importers live in neu_scene_file; their tests render, so they link the integrators.
neu_add_test_folder(scene_import neu_integrators)
if(TARGET neu_preview)  # the live preview's server, with cpp-httplib's client
  neu_add_test_folder(preview neu_preview)
  target_link_libraries(test_preview PRIVATE PkgConfig::HTTPLIB)
endif()
if(TARGET test_app AND TARGET neumann)
  add_dependencies(test_app neumann)
  # tests/app/mpi_render_test.cpp runs mpirun when there is one and neumann has MPI; it skips otherwise.
  if(NEU_HAVE_MPI AND MPIEXEC_EXECUTABLE)
    target_compile_definitions(test_app PRIVATE NEU_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  else()
    message(STATUS "Distributed rendering tests skipped: no MPI or no mpirun")
  endif()
endif()
if(TARGET test_app AND TARGET neu_preview)  # the --serve tests run only where the preview is built
  target_compile_definitions(test_app PRIVATE NEU_HAVE_PREVIEW=1)
endif()
# The cost view's test runs neumann-bench-accel --count on the rays of its image, the accel tests
# its kernel names and --eye.
if(TARGET test_integrators AND NEU_BUILD_BENCH)
  add_dependencies(test_integrators neumann-bench-accel)
  add_dependencies(test_accel neumann-bench-accel)
endif()

# `cmake --install` puts a working neumann under the prefix's bin/ (README, "Building by hand").
if(TARGET neumann)
  add_test(NAME app.InstallPutsNeumannInBin
           COMMAND sh -c "rm -rf \"$1\" && \"$2\" --install \"$3\" --prefix \"$1\" >/dev/null && \"$1/bin/neumann\" --version"
                   sh ${CMAKE_BINARY_DIR}/install-test ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR})
  set_tests_properties(app.InstallPutsNeumannInBin PROPERTIES LABELS app PASS_REGULAR_EXPRESSION "neumann 0\\.1\\.0")
endif()

# The EXR layer tests read files back with OpenEXR itself (tests/io/exr_channels.h).
foreach(t test_io test_app)
  if(TARGET ${t})
    target_link_libraries(${t} PRIVATE OpenEXR::OpenEXR)
  endif()
endforeach()

# No file of src/ or tests/<folder> includes a header from a layer above its own
# (tools/check_layers.py, docs/ARCHITECTURE.md "Layers"); --self-test feeds the check a fake tree
# with upward includes, which it must reject.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME layers.NoUpwardIncludes
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_layers.py ${PROJECT_SOURCE_DIR})
  add_test(NAME layers.CheckRejectsUpwardIncludes
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_layers.py --self-test)
  set_tests_properties(layers.NoUpwardIncludes layers.CheckRejectsUpwardIncludes PROPERTIES LABELS layers)
  # No expression of src/, tests/ or bench/ draws two random numbers in an unspecified order (the
  # arguments of one call, the operands of one operator): compilers differ there, and so would the
  # images (tools/check_draw_order.py). --self-test feeds it snippets it must reject and accept.
  add_test(NAME lint.DrawsInSpecifiedOrder
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_draw_order.py ${PROJECT_SOURCE_DIR})
  add_test(NAME lint.CheckRejectsUnspecifiedDrawOrder
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_draw_order.py --self-test)
endif()

# The report of `neumann compare` in headless Chromium (tests/app/report_in_chromium.py): every
# image loaded and every curve drawn. Skipped (exit 77) where chromium is not installed, unless
# NEU_REQUIRE_CHROMIUM=1 (tools/bootstrap.sh test installs it and sets that).
if(Python3_Interpreter_FOUND AND TARGET neumann)
  add_test(NAME app.ReportInChromium
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/app/report_in_chromium.py
                   $<TARGET_FILE:neumann> ${PROJECT_SOURCE_DIR}/scenes/cornell-box.json)
  set_tests_properties(app.ReportInChromium PROPERTIES LABELS app SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
# The live preview (render --serve) driven through ChromeDriver (tests/app/preview_in_chromium.py):
# bad requests, the image updating, the stop button, and a negative control. Only in builds with
# the preview (cpp-httplib found); skipped without chromium and chromedriver, unless
# NEU_REQUIRE_CHROMIUM=1.
if(Python3_Interpreter_FOUND AND TARGET neumann AND TARGET neu_preview)
  add_test(NAME app.PreviewInChromium
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/app/preview_in_chromium.py
                   $<TARGET_FILE:neumann> ${PROJECT_SOURCE_DIR}/scenes/cornell-box.json)
  set_tests_properties(app.PreviewInChromium PROPERTIES LABELS app SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
