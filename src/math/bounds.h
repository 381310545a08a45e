// Axis-aligned bounding boxes.
#pragma once
#include "math/vec.h"

namespace neumann {

struct Bounds3f {
    Vec3f lo{infinity, infinity, infinity};
    Vec3f hi{-infinity, -infinity, -infinity};

    bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
    void extend(const Vec3f& p) { lo = min(lo, p); hi = max(hi, p); }
    void extend(const Bounds3f& b) { lo = min(lo, b.lo); hi = max(hi, b.hi); }
    Vec3f diagonal() const { return hi - lo; }
    Vec3f center() const { return (lo + hi) * 0.5f; }
    float surface_area() const {
        if (empty()) return 0;
        Vec3f d = diagonal();
        return 2 * (d.x * d.y + d.y * d.z + d.z * d.x);
    }
    int max_extent() const { return max_dimension(diagonal()); }
    bool contains(const Vec3f& p) const {
        return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
    }
    static Bounds3f merge(const Bounds3f& a, const Bounds3f& b) { Bounds3f r = a; r.extend(b); return r; }
    static Bounds3f intersection(const Bounds3f& a, const Bounds3f& b) { return {max(a.lo, b.lo), min(a.hi, b.hi)}; }
};

}  // namespace neumann
