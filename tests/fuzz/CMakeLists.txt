# Fuzz targets for every input parser (docs/TESTING.md, "Fuzzing").
#   NEUMANN_FUZZ=ON (clang): fuzz_<name>, libFuzzer + ASan + UBSan; tools/fuzz.sh runs them.
#   Every build with tests: fuzz_replay_<name>, the same code under a plain main(), run by ctest on
#   the seed corpus and the regression inputs (tests/fuzz/corpus/<name>, tests/fuzz/regressions/<name>).
set(NEU_FUZZ_TARGETS scene_json scene_pbrt scene_mitsuba scene_gltf obj ply hdr pfm texture)

foreach(name ${NEU_FUZZ_TARGETS})
  if(NEUMANN_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE neu_scene_file neumann_warnings)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endif()
  if(NEU_BUILD_TESTS)
    add_executable(fuzz_replay_${name} fuzz_${name}.cpp replay_main.cpp)
    target_link_libraries(fuzz_replay_${name} PRIVATE neu_scene_file neumann_warnings)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    # Every input decodes in milliseconds; the slow ones the fuzzer found took seconds before
    # their bounds (a 72-byte TGA claiming 16M pixels: 3 s). Each input gets 1 s, the sanitizer
    # build included, and the whole replay 30 s.
    add_test(NAME fuzz.replay.${name} COMMAND fuzz_replay_${name} --max-seconds-per-input=1 ${inputs})
    set_tests_properties(fuzz.replay.${name} PROPERTIES LABELS fuzz TIMEOUT 30)
  endif()
endforeach()
