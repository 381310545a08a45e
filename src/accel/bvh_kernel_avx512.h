// AVX-512 traversal of the 8-wide BVH. The slab arithmetic, the visiting order and the triangle
// test are those of the AVX2 kernel (bvh_kernel_avx2.h), so both return the same hits bit for bit;
// what AVX-512 changes is the bookkeeping between the tests: the eight slab results land in a mask
// register (AVX-512VL), `vpcompressd` packs the hit children and their entry distances into the
// low lanes in one step each, stored onto the stack as whole vectors, and the stack keeps nodes and distances in two arrays so the
// compressed stores need no interleaving. The kernel is a template over a pack of counters
// (traversal_counter.h), instantiated plain by bvh_traverse_avx512.cpp and counting by
// bvh_traverse_counted_avx512.cpp.
#pragma once
#include <immintrin.h>
#include "accel/bvh_wide.h"
#include "accel/cull_bound.h"
#include "accel/traversal_counter.h"
#include "accel/tri_block_avx512.h"

namespace neumann::detail {
// Internal to each including translation unit, as the other kernels are.
namespace bvh_avx512 {
namespace {

template <bool AnyHit, class... Counter>
bool traverse(const Bvh8& bvh, const Ray& ray, Hit& hit, const Counter&... count) {
    if (!ray_is_traceable(ray) || bvh.nodes.empty()) return false;
    const RayShear shear(ray);
    const RayShear8x shear8(shear);
    const __m256 ox = _mm256_set1_ps(ray.o.x), oy = _mm256_set1_ps(ray.o.y), oz = _mm256_set1_ps(ray.o.z);
    const __m256 ix = _mm256_set1_ps(1.0f / ray.d.x), iy = _mm256_set1_ps(1.0f / ray.d.y),
                 iz = _mm256_set1_ps(1.0f / ray.d.z);
    const int nx = std::signbit(ray.d.x) ? 1 : 0, ny = std::signbit(ray.d.y) ? 3 : 2, nz = std::signbit(ray.d.z) ? 5 : 4;
    const int fx = nx ^ 1, fy = ny ^ 1, fz = nz ^ 1;
    const __m256 tmin8 = _mm256_set1_ps(ray.tmin);
    const __m256 scale8 = _mm256_set1_ps(k_tfar_scale);
    const unsigned far_last = AnyHit ? bvh8_far_side_last(ray.d) : 0;
    float tmax = ray.tmax;
    bool found = false;
    // Room for one node's eight children past the top: the compressed children are stored as
    // whole vectors (compress into a register, then a plain store: the memory form of vpcompressd
    // is microcoded on AMD Zen 4, measured several times slower).
    alignas(32) int32_t stack_node[k_bvh8_stack + 8];
    alignas(32) float stack_t[k_bvh8_stack + 8];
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
            __m256 tf = _mm256_min_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n.b[fz]), oz), iz),
                                      _mm256_set1_ps(widened_tmax(tmax)));
            tf = _mm256_min_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n.b[fy]), oy), iy), tf);
            tf = _mm256_min_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(n.b[fx]), ox), ix), tf);
            const __mmask8 mask = _mm256_cmp_ps_mask(tn, _mm256_mul_ps(tf, scale8), _CMP_LE_OQ);
            if (mask == 0) goto pop;
            const __m256i children = _mm256_load_si256(reinterpret_cast<const __m256i*>(n.child));
            if ((mask & (mask - 1)) == 0) {  // one child: no sorting, no stack
                cur = n.child[__builtin_ctz(mask)];
                continue;
            }
            if constexpr (AnyHit) {
                // Any hit: no sorting, as in the AVX2 kernel. Descend into the child on the far
                // side of the node's split, push the others in lane order.
                const int first = bvh8_first_lane(unsigned(mask), bvh8_enter_last(bvh, cur, far_last));
                cur = n.child[first];
                const __mmask8 rest = __mmask8(mask & ~(1u << first));
                _mm256_storeu_si256(reinterpret_cast<__m256i*>(stack_node + sp), _mm256_maskz_compress_epi32(rest, children));
                sp += __builtin_popcount(rest);
                continue;
            } else {
                // The hit children and their distances onto the stack in lane order, then sorted
                // there in decreasing distance (a stable insertion sort, ties keep lane order as
                // in the AVX2 kernel), and the nearest popped. Mostly two to four entries.
                const int base = sp, k = __builtin_popcount(mask);
                _mm256_storeu_si256(reinterpret_cast<__m256i*>(stack_node + sp), _mm256_maskz_compress_epi32(mask, children));
                _mm256_storeu_ps(stack_t + sp, _mm256_maskz_compress_ps(mask, tn));
                sp += k;
                if (k == 2) {
                    if (stack_t[base] < stack_t[base + 1]) {
                        std::swap(stack_t[base], stack_t[base + 1]);
                        std::swap(stack_node[base], stack_node[base + 1]);
                    }
                } else {
                    for (int i = base + 1; i < sp; ++i) {
                        const float t = stack_t[i];
                        const int32_t c = stack_node[i];
                        int j = i;
                        for (; j > base && stack_t[j - 1] < t; --j) {
                            stack_t[j] = stack_t[j - 1];
                            stack_node[j] = stack_node[j - 1];
                        }
                        stack_t[j] = t;
                        stack_node[j] = c;
                    }
                }
                cur = stack_node[--sp];
                continue;
            }
        }
        {
            const uint32_t first = bvh8_leaf_first(cur), blocks = bvh8_leaf_count(cur);
            (count.node(), ...);
            // One block at a time: testing a leaf's two blocks sixteen lanes wide (two TriBlock8
            // rows joined) measured slower on primary rays on Zen 4, whose 512-bit operations take
            // two passes (docs/PERFORMANCE.md, "AVX-512 traversal kernel").
            for (uint32_t b = 0; b < blocks; ++b) {
                (count.block(bvh.blocks[first + b]), ...);
                if (intersect_block_avx512<AnyHit>(bvh.blocks[first + b], shear8, ray.tmin, tmax, hit)) {
                    if constexpr (AnyHit) return true;
                    found = true;
                }
            }
        }
    pop:
        for (;;) {
            if (sp == 0) return found;
            --sp;
            if (AnyHit || stack_t[sp] <= cull_bound(tmax)) {
                cur = stack_node[sp];
                break;
            }
        }
    }
}

}  // namespace
}  // namespace bvh_avx512
}  // namespace neumann::detail
