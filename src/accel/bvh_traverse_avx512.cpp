// AVX-512 8-wide BVH traversal: the plain entry points of the kernel in bvh_kernel_avx512.h.
#include "accel/bvh_kernel_avx512.h"

namespace neumann::detail {

bool bvh8_intersect_avx512(const Bvh8& bvh, const Ray& ray, Hit& hit) { return bvh_avx512::traverse<false>(bvh, ray, hit); }
bool bvh8_occluded_avx512(const Bvh8& bvh, const Ray& ray) {
    Hit unused;
    return bvh_avx512::traverse<true>(bvh, ray, unused);
}

}  // namespace neumann::detail
