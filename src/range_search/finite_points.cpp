#include "range_search/finite_points.h"

namespace neumann {

FinitePoints find_finite_points(const Vec3f* positions, size_t count) {
    const size_t chunks = (count + k_range_search_chunk - 1) / k_range_search_chunk;
    std::vector<Bounds3f> bounds(chunks);
    FinitePoints finite;
    finite.first_of_chunk.assign(chunks, 0);
    for_each_chunk(count, [&](size_t begin, size_t end) {
        const size_t c = begin / k_range_search_chunk;
        size_t n = 0;
        for (size_t i = begin; i < end; ++i) {
            if (!is_finite(positions[i])) continue;
            bounds[c].extend(positions[i]);
            ++n;
        }
        finite.first_of_chunk[c] = n;
    });
    // Chunk counts become the counts before each chunk; min and max are exact in any order.
    for (size_t c = 0; c < chunks; ++c) {
        const size_t n = finite.first_of_chunk[c];
        finite.first_of_chunk[c] = finite.count;
        finite.count += n;
        finite.bounds.extend(bounds[c]);
    }
    return finite;
}

}  // namespace neumann
