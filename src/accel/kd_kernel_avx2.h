// AVX2 kD-tree traversal: the loop of kdtree_traverse.h with the 8-wide watertight block test of
// tri_block_avx2.h, compiled with AVX2 code generation.
// The kernel is a template over a pack of counters (traversal_counter.h): kdtree_traverse_avx2.cpp
// instantiates it without counting, kdtree_traverse_counted_avx2.cpp with counting, in a translation
// unit of its own, so that the counting copy leaves the inlining of the plain one as it was.
#pragma once
#include "accel/kdtree_traverse.h"
#include "accel/tri_block_avx2.h"
#include "accel/traversal_counter.h"

namespace neumann::detail {
// Internal to each including translation unit, as the kernel was when it lived in one file.
namespace kd_avx2 {
namespace {

template <bool AnyHit, class... Counter>
bool traverse(const KdTree& kd, const Ray& ray, Hit& hit, const Counter&... counter) {
    if (!ray_is_traceable(ray)) return false;
    const RayShear8 shear8{RayShear(ray)};
    const TriBlock8* blocks = kd.blocks.data();
    const float* near[3];
    const float* far[3];
    __m256 o8[3], inv8[3];
    for (int a = 0; a < 3; ++a) {
        near[a] = std::signbit(ray.d[a]) ? kd.box_hi[a].data() : kd.box_lo[a].data();
        far[a] = std::signbit(ray.d[a]) ? kd.box_lo[a].data() : kd.box_hi[a].data();
        o8[a] = _mm256_set1_ps(ray.o[a]);
        inv8[a] = _mm256_set1_ps(1.0f / ray.d[a]);
    }
    const __m256 box_scale = _mm256_set1_ps(k_kd_box_scale);
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    return kd_traverse<AnyHit>(kd, ray, hit, [&](uint32_t first, uint32_t count, float cell_tmin, float cell_tmax,
                                                 float& best, Hit& h) {
        bool any = false;
        (counter.boxes(count), ...);
        // Eight block boxes per pass; max_ps/min_ps return their second operand when the first is
        // NaN (origin on a slab of a zero-direction axis), which leaves the interval as it was.
        for (uint32_t g = first; g < first + count; g += k_block_width) {
            __m256 tn = _mm256_set1_ps(cell_tmin), tf = _mm256_set1_ps(kd_box_tfar(cell_tmax, best));
            for (int a = 0; a < 3; ++a) {
                tn = _mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_loadu_ps(near[a] + g), o8[a]), inv8[a]), tn);
                tf = _mm256_min_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_loadu_ps(far[a] + g), o8[a]), inv8[a]), tf);
            }
            const __m256 enter = _mm256_cmp_ps(tn, _mm256_mul_ps(tf, box_scale), _CMP_LE_OQ);
            const __m256i in_leaf = _mm256_cmpgt_epi32(_mm256_set1_epi32(int(first + count - g)), lane);
            unsigned mask = unsigned(_mm256_movemask_ps(_mm256_and_ps(enter, _mm256_castsi256_ps(in_leaf))));
            while (mask) {
                const uint32_t b = g + uint32_t(__builtin_ctz(mask));
                mask &= mask - 1;
                (counter.block(blocks[b]), ...);
                if (intersect_block_avx2<AnyHit>(blocks[b], shear8, ray.tmin, best, h)) {
                    if constexpr (AnyHit) return true;
                    any = true;
                }
            }
        }
        return any;
    }, counter...);
}

}  // namespace
}  // namespace kd_avx2
}  // namespace neumann::detail
