// AVX2 traversal of the 8-wide BVH: one pass of eight slab tests per node with the near and far
// rows chosen by the ray octant, nearest-first order by entry distance, a stack of (node, distance)
// so entries farther than the current hit are dropped, and the SIMD watertight test on leaf blocks.
// The kernel is a template over a pack of counters (traversal_counter.h): bvh_traverse_avx2.cpp
// instantiates it without counting, bvh_traverse_counted_avx2.cpp with counting, in a translation
// unit of its own, so that the counting copy leaves the inlining of the plain one as it was.
#pragma once
#include <immintrin.h>
#include "accel/bvh_wide.h"
#include "accel/cull_bound.h"
#include "accel/traversal_counter.h"
#include "accel/tri_block_avx2.h"

namespace neumann::detail {
// Internal to each including translation unit, as the kernel was when it lived in one file.
namespace bvh_avx2 {
namespace {

struct Entry {
    int32_t node;
    float t;
};

template <bool AnyHit, class... Counter>
bool traverse(const Bvh8& bvh, const Ray& ray, Hit& hit, const Counter&... count) {
    if (!ray_is_traceable(ray) || bvh.nodes.empty()) return false;
    const RayShear shear(ray);
    const RayShear8 shear8(shear);
    const __m256 ox = _mm256_set1_ps(ray.o.x), oy = _mm256_set1_ps(ray.o.y), oz = _mm256_set1_ps(ray.o.z);
    const __m256 ix = _mm256_set1_ps(1.0f / ray.d.x), iy = _mm256_set1_ps(1.0f / ray.d.y),
                 iz = _mm256_set1_ps(1.0f / ray.d.z);
    const int nx = std::signbit(ray.d.x) ? 1 : 0, ny = std::signbit(ray.d.y) ? 3 : 2, nz = std::signbit(ray.d.z) ? 5 : 4;
    const int fx = nx ^ 1, fy = ny ^ 1, fz = nz ^ 1;
    const __m256 tmin8 = _mm256_set1_ps(ray.tmin);
    const __m256 scale8 = _mm256_set1_ps(k_tfar_scale);
    const unsigned far_last = AnyHit ? bvh8_far_side_last(ray.d) : 0;
    float tmax = ray.tmax;
    // Boxes are culled against tmax widened by the slack, set again whenever a hit narrows tmax.
    __m256 tmax8 = _mm256_set1_ps(widened_tmax(tmax));
    bool found = false;
    Entry stack[k_bvh8_stack];
    int sp = 0;
    int32_t cur = 0;
    for (;;) {
        if (!bvh8_is_leaf(cur)) {
            const Bvh8Node& n = bvh.nodes[size_t(cur)];
            (count.node(), ...);
            (count.boxes(bvh8_child_count(n)), ...);
            // _mm256_max_ps(a, acc) returns acc when a is NaN (0 * inf on a zero-direction axis).
            __m256 tn = _mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n.b[nz]), oz), iz), tmin8);
            tn = _mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n.b[ny]), oy), iy), tn);
            tn = _mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n.b[nx]), ox), ix), tn);
            __m256 tf = _mm256_min_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n.b[fz]), oz), iz), tmax8);
            tf = _mm256_min_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n.b[fy]), oy), iy), tf);
            tf = _mm256_min_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n.b[fx]), ox), ix), tf);
            unsigned mask = unsigned(_mm256_movemask_ps(_mm256_cmp_ps(tn, _mm256_mul_ps(tf, scale8), _CMP_LE_OQ)));
            if (mask == 0) goto pop;
            if ((mask & (mask - 1)) == 0) {  // one child: no sorting, no stack
                cur = n.child[__builtin_ctz(mask)];
                continue;
            }
            alignas(32) float td[8];
            _mm256_store_ps(td, tn);
            if constexpr (AnyHit) {
                // Any hit: no sorting by distance (measured slower for shadow rays); the child on
                // the far side of the node's split enters first, the others go onto the stack.
                const int first = bvh8_first_lane(mask, bvh8_enter_last(bvh, cur, far_last));
                for (mask &= ~(1u << first); mask; mask &= mask - 1) {
                    const int i = __builtin_ctz(mask);
                    stack[sp++] = {n.child[i], td[i]};
                }
                cur = n.child[first];
                continue;
            } else {
                // Two children, the most common case: the farther onto the stack, the nearer
                // next, without the round trip through the stack (a tie goes to the later lane,
                // as in the insertion sort below).
                const int i0 = __builtin_ctz(mask);
                const unsigned rest = mask & (mask - 1);
                if ((rest & (rest - 1)) == 0) {
                    const int i1 = __builtin_ctz(rest);
                    const int32_t c0 = n.child[i0], c1 = n.child[i1];
                    const float t0 = td[i0], t1 = td[i1];
                    const bool first_nearer = t0 < t1;
                    stack[sp++] = first_nearer ? Entry{c1, t1} : Entry{c0, t0};
                    cur = first_nearer ? c0 : c1;
                    continue;
                }
                // Push in decreasing distance so the nearest is popped next; insertion sort on the
                // stack top, typically three or four entries.
                const int base = sp;
                for (; mask; mask &= mask - 1) {
                    const int i = __builtin_ctz(mask);
                    const Entry e{n.child[i], td[i]};
                    int j = sp++;
                    while (j > base && stack[j - 1].t < e.t) { stack[j] = stack[j - 1]; --j; }
                    stack[j] = e;
                }
                cur = stack[--sp].node;
                continue;
            }
        }
        {
            const uint32_t first = bvh8_leaf_first(cur), blocks = bvh8_leaf_count(cur);
            (count.node(), ...);
            for (uint32_t b = 0; b < blocks; ++b) {
                (count.block(bvh.blocks[first + b]), ...);
                if (intersect_block_avx2<AnyHit>(bvh.blocks[first + b], shear8, ray.tmin, tmax, hit)) {
                    if constexpr (AnyHit) return true;
                    found = true;
                    tmax8 = _mm256_set1_ps(widened_tmax(tmax));
                }
            }
        }
    pop:
        for (const float cull = cull_bound(tmax);;) {
            if (sp == 0) return found;
            const Entry e = stack[--sp];
            if (AnyHit || e.t <= cull) { cur = e.node; break; }
        }
    }
}

}  // namespace
}  // namespace bvh_avx2
}  // namespace neumann::detail
