// What both builds do first: find the usable (finite) points, their bounds and where each lands
// among them, in parallel over fixed chunks so that nothing depends on the thread count.
#pragma once
#include <algorithm>
#include <cstddef>
#include <vector>
#include "core/parallel.h"
#include "math/bounds.h"
#include "range_search/stored_point.h"

namespace neumann {

/// Points per task in the builds' parallel loops; fixed, so chunking is the same for any thread count.
inline constexpr size_t k_range_search_chunk = 16384;

/// The largest point count a structure accepts: indices are 32-bit.
inline constexpr size_t k_range_search_max_points = 0xffffffffu;

/// Runs body(begin, end) over [0, count) in chunks of k_range_search_chunk, in parallel.
template <class Body> void for_each_chunk(size_t count, Body&& body) {
    const size_t chunks = (count + k_range_search_chunk - 1) / k_range_search_chunk;
    parallel_for(0, int64_t(chunks), [&](int64_t c) {
        const size_t begin = size_t(c) * k_range_search_chunk;
        body(begin, std::min(count, begin + k_range_search_chunk));
    });
}

/// The points whose three coordinates are finite (NaN and infinite ones are skipped by every
/// build: no finite query is within a finite radius of them).
struct FinitePoints {
    Bounds3f bounds;   ///< of the finite points; empty when there are none
    size_t count = 0;  ///< how many points are finite
    /// Per chunk of the input, the number of finite points in the chunks before it.
    std::vector<size_t> first_of_chunk;
};

FinitePoints find_finite_points(const Vec3f* positions, size_t count);

/// Calls write(slot, i) for every finite point i, where slot is its rank among the finite points
/// in input order; in parallel.
template <class Write>
void for_each_finite_point(const Vec3f* positions, size_t count, const FinitePoints& finite, Write&& write) {
    for_each_chunk(count, [&](size_t begin, size_t end) {
        size_t slot = finite.first_of_chunk[begin / k_range_search_chunk];
        for (size_t i = begin; i < end; ++i)
            if (is_finite(positions[i])) write(slot++, i);
    });
}

}  // namespace neumann
