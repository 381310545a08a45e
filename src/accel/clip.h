// Splitting a triangle's bounds at an axis-aligned plane: the boxes of the two parts, each
// clipped to the reference's current box. Used by spatial splits (SBVH) and kD-tree splits.
#pragma once
#include <cfloat>
#include "accel/build_input.h"

namespace neumann::detail {

/// Boxes of the parts of triangle v[0..2] on each side of the plane x[axis] = pos, intersected
/// with `current`. Intersection points are widened by their rounding so the boxes stay conservative.
inline void split_triangle_bounds(const Vec3f v[3], const Bounds3f& current, int axis, float pos, Bounds3f& left,
                                  Bounds3f& right) {
    left = right = Bounds3f();
    for (int e = 0; e < 3; ++e) {
        const Vec3f& a = v[e];
        const Vec3f& b = v[e == 2 ? 0 : e + 1];
        if (a[axis] <= pos) left.extend(a);
        if (a[axis] >= pos) right.extend(a);
        if ((a[axis] < pos && b[axis] > pos) || (a[axis] > pos && b[axis] < pos)) {
            const float t = (pos - a[axis]) / (b[axis] - a[axis]);
            Vec3f lo = a + (b - a) * t, hi = lo;
            for (int k = 0; k < 3; ++k) {
                const float slack = 4 * FLT_EPSILON * std::max(std::abs(a[k]), std::abs(b[k]));
                lo[k] -= slack;
                hi[k] += slack;
            }
            lo[axis] = hi[axis] = pos;
            left.extend(lo); left.extend(hi);
            right.extend(lo); right.extend(hi);
        }
    }
    left = Bounds3f::intersection(left, current);
    right = Bounds3f::intersection(right, current);
}

}  // namespace neumann::detail
