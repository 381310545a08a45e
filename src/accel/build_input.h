// Shared front end of every build: which input triangles are usable (finite, in range, non-zero
// area), their bounds, and the SAH constants the builders agree on.
#pragma once
#include <vector>
#include "accel/accel.h"
#include "geometry/triangle.h"

namespace neumann::detail {

/// Vertex k of triangle prim; the caller has checked the indices.
inline const Vec3f& tri_vertex(const TriangleInput& in, uint32_t prim, int k) {
    return in.positions[in.indices[3 * size_t(prim) + k]];
}

inline Bounds3f tri_bounds(const TriangleInput& in, uint32_t prim) {
    Bounds3f b;
    for (int k = 0; k < 3; ++k) b.extend(tri_vertex(in, prim, k));
    return b;
}

/// Indices of the triangles a structure may store; the rest are counted in `skipped`.
std::vector<uint32_t> usable_triangles(const TriangleInput& in, size_t& skipped);

/// SAH cost of a finished tree (traversal 1, one per triangle test, areas relative to the root):
/// the number reported in AccelStats::sah_cost for every structure.
inline double sah_relative(double area, double root_area) { return root_area > 0 ? area / root_area : 0; }

}  // namespace neumann::detail
