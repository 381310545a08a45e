// The libFuzzer entry points every fuzz target defines. The same sources build two ways: with
// -DNEUMANN_FUZZ=ON (clang) they link libFuzzer and its sanitizers; in every build they link
// replay_main.cpp instead, which feeds the checked-in corpus and regression inputs through the
// same function, so a normal ctest run replays them without libFuzzer.
#pragma once
#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv);
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
