// AVX2 kD-tree traversal: the loop of kdtree_traverse.h with the 8-wide watertight block test of
// tri_block_avx2.h, compiled with AVX2 code generation.
#include "accel/kdtree_traverse.h"
#include "accel/tri_block_avx2.h"

namespace neumann::detail {
namespace {

template <bool AnyHit>
bool traverse(const KdTree& kd, const Ray& ray, Hit& hit) {
    if (!ray_is_traceable(ray)) return false;
    const RayShear8 shear8{RayShear(ray)};
    const TriBlock8* blocks = kd.blocks.data();
    return kd_traverse<AnyHit>(kd, ray, hit, [&](uint32_t first, uint32_t count, float& best, Hit& h) {
        bool any = false;
        for (uint32_t b = first; b < first + count; ++b) {
            if (intersect_block_avx2<AnyHit>(blocks[b], shear8, ray.tmin, best, h)) {
                if constexpr (AnyHit) return true;
                any = true;
            }
        }
        return any;
    });
}

}  // namespace

bool kd_intersect_avx2(const KdTree& kd, const Ray& ray, Hit& hit) { return traverse<false>(kd, ray, hit); }

bool kd_occluded_avx2(const KdTree& kd, const Ray& ray) {
    Hit unused;
    return traverse<true>(kd, ray, unused);
}

}  // namespace neumann::detail
