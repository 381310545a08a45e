# NEU_SANITIZE=ON: ASan + UBSan on every target, failing on the first report. Line tables (-g1)
# are all the reports' stack traces read; full -g made the test command's sanitizer build 40 %
# longer to compile.
if(NEU_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

# NEUMANN_FUZZ=ON: every library is instrumented for libFuzzer's coverage feedback and checked by
# ASan + UBSan; the fuzz_* executables link libFuzzer itself (tests/fuzz/CMakeLists.txt).
if(NEUMANN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "NEUMANN_FUZZ needs clang (e.g. CXX=clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
