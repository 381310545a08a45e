// A stable least-significant-digit radix sort of 64-bit items by their high 32 bits, in parallel
// over fixed chunks: the hash grid's counting sort of points by bucket without atomic
// increments, whose serialised random accesses dominated its build.
#pragma once
#include <cstdint>
#include <vector>

namespace neumann {

/// Sorts items by item >> 32 (only the low key_bits of that key, which must be 0 above them),
/// stably: items with equal keys keep their order. scratch is resized and used as the second
/// buffer. The result is the same for any thread count.
void radix_sort_by_high_word(std::vector<uint64_t>& items, std::vector<uint64_t>& scratch, int key_bits);

}  // namespace neumann
