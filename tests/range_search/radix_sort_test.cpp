// The hash grid's radix sort against std::stable_sort on the same keys: every key width from 1
// to 32 bits, sizes around the chunk size, keys with many repeats (stability is what keeps a
// bucket's points in index order).
#include <gtest/gtest.h>

#include <algorithm>
#include "math/rng.h"
#include "range_search/finite_points.h"
#include "range_search/radix_sort.h"
#include "stat/seed.h"

using namespace neumann;

namespace {

// Named once: after `using namespace neumann`, clang finds a bare `stat::` ambiguous with
// POSIX's `struct stat`.
using neumann::stat::test_seed;

std::vector<uint64_t> random_items(size_t n, int key_bits, uint32_t distinct, uint64_t seed) {
    Pcg32 rng = Pcg32::stream(test_seed(seed), uint64_t(key_bits), n);
    const uint64_t key_mask = key_bits == 32 ? 0xffffffffull : (1ull << key_bits) - 1;
    std::vector<uint64_t> keys(distinct);
    for (uint64_t& k : keys) k = (uint64_t(rng.next_u32()) & key_mask) << 32;
    std::vector<uint64_t> items(n);
    for (size_t i = 0; i < n; ++i) items[i] = keys[rng.next_bounded(distinct)] | uint32_t(i);
    return items;
}

TEST(RadixSort, EqualsStableSortForEveryKeyWidth) {
    std::vector<uint64_t> scratch;
    for (int key_bits = 1; key_bits <= 32; ++key_bits)
        for (size_t n : {size_t(0), size_t(1), size_t(2), size_t(1000), 3 * k_range_search_chunk + 5})
            for (uint32_t distinct : {1u, 7u, 5000u}) {
                std::vector<uint64_t> items = random_items(n, key_bits, distinct, 200);
                std::vector<uint64_t> expected = items;
                std::stable_sort(expected.begin(), expected.end(), [](uint64_t a, uint64_t b) { return (a >> 32) < (b >> 32); });
                radix_sort_by_high_word(items, scratch, key_bits);
                ASSERT_EQ(items, expected) << key_bits << " key bits, " << n << " items, " << distinct << " keys";
            }
}

}  // namespace
