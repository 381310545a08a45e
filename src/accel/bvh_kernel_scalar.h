// Scalar traversal of the 8-wide BVH, the fallback for CPUs without AVX2. Same algorithm as the
// AVX2 kernel (bvh_traverse_avx2.cpp): octant-selected slabs, NaN-tolerant min/max, children
// visited nearest first, stack entries carry their entry distance so stale ones are skipped.
// The kernel is a template over a pack of counters (traversal_counter.h): bvh_traverse_scalar.cpp
// instantiates it without counting, bvh_traverse_counted_scalar.cpp with counting, in a translation
// unit of its own, so that the counting copy leaves the inlining of the plain one as it was.
#pragma once
#include "accel/bvh_wide.h"
#include "accel/cull_bound.h"
#include "accel/traversal_counter.h"

namespace neumann::detail {
// Internal to each including translation unit, as the kernel was when it lived in one file.
namespace bvh_scalar {
namespace {

// min/max that ignore a NaN first argument (0 * inf when the origin lies on a slab of a
// zero-direction axis): the slab then does not constrain the interval, which is conservative.
inline float max_keep(float a, float acc) { return a > acc ? a : acc; }
inline float min_keep(float a, float acc) { return a < acc ? a : acc; }

struct Entry {
    int32_t node;
    float t;
};

template <bool AnyHit, class... Counter>
bool traverse(const Bvh8& bvh, const Ray& ray, Hit& hit, const Counter&... count) {
    if (!ray_is_traceable(ray) || bvh.nodes.empty()) return false;
    const RayShear shear(ray);
    const Vec3f inv{1.0f / ray.d.x, 1.0f / ray.d.y, 1.0f / ray.d.z};
    const int near_row[3] = {std::signbit(ray.d.x) ? 1 : 0, std::signbit(ray.d.y) ? 3 : 2, std::signbit(ray.d.z) ? 5 : 4};
    const int far_row[3] = {near_row[0] ^ 1, near_row[1] ^ 1, near_row[2] ^ 1};
    const unsigned far_last = AnyHit ? bvh8_far_side_last(ray.d) : 0;
    float tmax = ray.tmax;
    bool found = false;
    Entry stack[k_bvh8_stack];
    int sp = 0;
    int32_t cur = 0;
    for (;;) {
        if (!bvh8_is_leaf(cur)) {
            const Bvh8Node& n = bvh.nodes[size_t(cur)];
            (count.node(), ...);
            (count.boxes(bvh8_child_count(n)), ...);
            Entry hits[8];
            int nh = 0;
            for (int i = 0; i < 8; ++i) {
                float tn = ray.tmin, tf = widened_tmax(tmax);
                for (int a = 2; a >= 0; --a) {
                    tn = max_keep((n.b[near_row[a]][i] - ray.o[a]) * inv[a], tn);
                    tf = min_keep((n.b[far_row[a]][i] - ray.o[a]) * inv[a], tf);
                }
                if (tn <= tf * k_tfar_scale) hits[nh++] = {n.child[i], tn};
            }
            if (nh == 0) goto pop;
            if constexpr (AnyHit) {
                // As the SIMD kernels: the child on the far side of the node's split first, the
                // others pushed in lane order.
                const int first = bvh8_enter_last(bvh, cur, far_last) ? nh - 1 : 0;
                for (int i = 0; i < nh; ++i)
                    if (i != first) stack[sp++] = hits[i];
                cur = hits[first].node;
                continue;
            }
            // Nearest first: sort by distance, push the far ones, descend into the nearest.
            for (int i = 1; i < nh; ++i)
                for (int j = i; j > 0 && hits[j].t > hits[j - 1].t; --j) std::swap(hits[j], hits[j - 1]);
            for (int i = 0; i < nh - 1; ++i) stack[sp++] = hits[i];
            cur = hits[nh - 1].node;
            continue;
        }
        {
            const uint32_t first = bvh8_leaf_first(cur), blocks = bvh8_leaf_count(cur);
            (count.node(), ...);
            for (uint32_t b = 0; b < blocks; ++b) {
                (count.block(bvh.blocks[first + b]), ...);
                if (intersect_block_scalar<AnyHit>(bvh.blocks[first + b], shear, ray.tmin, tmax, hit)) {
                    if constexpr (AnyHit) return true;
                    found = true;
                }
            }
        }
    pop:
        for (;;) {
            if (sp == 0) return found;
            const Entry e = stack[--sp];
            if (AnyHit || e.t <= cull_bound(tmax)) { cur = e.node; break; }
        }
    }
}

}  // namespace
}  // namespace bvh_scalar
}  // namespace neumann::detail
