// AVX2 8-wide BVH traversal: the plain entry points of the kernel in bvh_kernel_avx2.h.
#include "accel/bvh_kernel_avx2.h"

namespace neumann::detail {

bool bvh8_intersect_avx2(const Bvh8& bvh, const Ray& ray, Hit& hit) { return bvh_avx2::traverse<false>(bvh, ray, hit); }
bool bvh8_occluded_avx2(const Bvh8& bvh, const Ray& ray) {
    Hit unused;
    return bvh_avx2::traverse<true>(bvh, ray, unused);
}

}  // namespace neumann::detail
