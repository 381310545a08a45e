#include "range_search/radix_sort.h"

#include <algorithm>
#include "range_search/finite_points.h"

namespace neumann {

void radix_sort_by_high_word(std::vector<uint64_t>& items, std::vector<uint64_t>& scratch, int key_bits) {
    const size_t n = items.size();
    if (n < 2 || key_bits <= 0) return;
    // Digits of at most 11 bits (2048 bins), as few passes as that allows, digits of equal width.
    const int passes = (key_bits + 10) / 11;
    const int digit_bits = (key_bits + passes - 1) / passes;
    const size_t bins = size_t(1) << digit_bits;
    const size_t chunks = (n + k_range_search_chunk - 1) / k_range_search_chunk;
    std::vector<uint32_t> offset(chunks * bins);  // [chunk][bin]: where the chunk writes that bin
    scratch.resize(n);
    uint64_t* from = items.data();
    uint64_t* to = scratch.data();
    for (int pass = 0; pass < passes; ++pass) {
        const int shift = 32 + pass * digit_bits;
        const uint64_t mask = bins - 1;
        for_each_chunk(n, [&](size_t begin, size_t end) {
            uint32_t* count = offset.data() + (begin / k_range_search_chunk) * bins;
            std::fill(count, count + bins, 0u);
            for (size_t i = begin; i < end; ++i) ++count[(from[i] >> shift) & mask];
        });
        // Bin-major, chunk-minor: a bin's items from earlier chunks come first, which keeps the sort stable.
        uint32_t running = 0;
        for (size_t bin = 0; bin < bins; ++bin)
            for (size_t c = 0; c < chunks; ++c) {
                const uint32_t count = offset[c * bins + bin];
                offset[c * bins + bin] = running;
                running += count;
            }
        for_each_chunk(n, [&](size_t begin, size_t end) {
            uint32_t* next = offset.data() + (begin / k_range_search_chunk) * bins;
            for (size_t i = begin; i < end; ++i) to[next[(from[i] >> shift) & mask]++] = from[i];
        });
        std::swap(from, to);
    }
    if (from != items.data()) items.swap(scratch);
}

}  // namespace neumann
