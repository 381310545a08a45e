// Fixed test seeds with an optional shift for seed sweeps: NEU_TEST_SEED=k moves every seed by
// k * 1'000'003, so a script can rerun the statistical suite over many seeds and count failures.
#pragma once
#include <cstdint>
#include <cstdlib>

namespace neumann::stat {

inline uint64_t test_seed(uint64_t base) {
    const char* s = std::getenv("NEU_TEST_SEED");
    const uint64_t shift = s ? std::strtoull(s, nullptr, 10) : 0;
    return base + shift * 1'000'003ull;
}

}  // namespace neumann::stat
