// Scalar kD-tree traversal: the loop of kdtree_traverse.h with the scalar block test, for
// baseline x86-64.
// The kernel is a template over a pack of counters (traversal_counter.h): kdtree_traverse.cpp
// instantiates it without counting, kdtree_traverse_counted.cpp with counting, in a translation
// unit of its own, so that the counting copy leaves the inlining of the plain one as it was.
#pragma once
#include "accel/kdtree_traverse.h"
#include "accel/traversal_counter.h"

namespace neumann::detail {
// Internal to each including translation unit, as the kernel was when it lived in one file.
namespace kd_scalar {
namespace {

template <bool AnyHit, class... Counter>
bool traverse(const KdTree& kd, const Ray& ray, Hit& hit, const Counter&... counter) {
    if (!ray_is_traceable(ray)) return false;
    const RayShear shear(ray);
    const Vec3f inv{1.0f / ray.d.x, 1.0f / ray.d.y, 1.0f / ray.d.z};
    const TriBlock8* blocks = kd.blocks.data();
    const float* near[3];
    const float* far[3];
    for (int a = 0; a < 3; ++a) {
        near[a] = std::signbit(ray.d[a]) ? kd.box_hi[a].data() : kd.box_lo[a].data();
        far[a] = std::signbit(ray.d[a]) ? kd.box_lo[a].data() : kd.box_hi[a].data();
    }
    return kd_traverse<AnyHit>(kd, ray, hit, [&](uint32_t first, uint32_t count, float cell_tmin, float cell_tmax,
                                                 float& best, Hit& h) {
        bool any = false;
        (counter.boxes(count), ...);
        for (uint32_t b = first; b < first + count; ++b) {
            float tn = cell_tmin, tf = kd_box_tfar(cell_tmax, best);
            for (int a = 0; a < 3; ++a) {
                // NaN (origin on a slab of a zero-direction axis) leaves the interval as it was.
                const float t_near = (near[a][b] - ray.o[a]) * inv[a], t_far = (far[a][b] - ray.o[a]) * inv[a];
                tn = t_near > tn ? t_near : tn;
                tf = t_far < tf ? t_far : tf;
            }
            if (!(tn <= tf * k_kd_box_scale)) continue;
            (counter.block(blocks[b]), ...);
            if (intersect_block_scalar<AnyHit>(blocks[b], shear, ray.tmin, best, h)) {
                if constexpr (AnyHit) return true;
                any = true;
            }
        }
        return any;
    }, counter...);
}

}  // namespace
}  // namespace kd_scalar
}  // namespace neumann::detail
