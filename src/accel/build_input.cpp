// Filters the input triangles once for all builders (degenerate, non-finite, out of range).
#include "accel/build_input.h"

namespace neumann::detail {

std::vector<uint32_t> usable_triangles(const TriangleInput& in, size_t& skipped) {
    const size_t n = in.triangle_count();
    std::vector<uint32_t> out;
    out.reserve(n);
    skipped = 0;
    for (size_t i = 0; i < n; ++i) {
        const uint32_t* idx = &in.indices[3 * i];
        if (idx[0] >= in.positions.size() || idx[1] >= in.positions.size() || idx[2] >= in.positions.size() ||
            triangle_is_degenerate(in.positions[idx[0]], in.positions[idx[1]], in.positions[idx[2]])) {
            ++skipped;
            continue;
        }
        out.push_back(uint32_t(i));
    }
    return out;
}

}  // namespace neumann::detail
