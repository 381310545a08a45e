// Scalar kD-tree traversal: the loop of kdtree_traverse.h with the scalar block test, for
// baseline x86-64.
#include "accel/kdtree_traverse.h"

namespace neumann::detail {
namespace {

template <bool AnyHit>
bool traverse(const KdTree& kd, const Ray& ray, Hit& hit) {
    if (!ray_is_traceable(ray)) return false;
    const RayShear shear(ray);
    const TriBlock8* blocks = kd.blocks.data();
    return kd_traverse<AnyHit>(kd, ray, hit, [&](uint32_t first, uint32_t count, float& best, Hit& h) {
        bool any = false;
        for (uint32_t b = first; b < first + count; ++b) {
            if (intersect_block_scalar<AnyHit>(blocks[b], shear, ray.tmin, best, h)) {
                if constexpr (AnyHit) return true;
                any = true;
            }
        }
        return any;
    });
}

}  // namespace

bool kd_intersect_scalar(const KdTree& kd, const Ray& ray, Hit& hit) { return traverse<false>(kd, ray, hit); }

bool kd_occluded_scalar(const KdTree& kd, const Ray& ray) {
    Hit unused;
    return traverse<true>(kd, ray, unused);
}

}  // namespace neumann::detail
