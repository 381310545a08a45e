// Scalar 8-wide BVH traversal (the fallback for CPUs without AVX2): the plain entry points of the kernel in bvh_kernel_scalar.h.
#include "accel/bvh_kernel_scalar.h"

namespace neumann::detail {

bool bvh8_intersect_scalar(const Bvh8& bvh, const Ray& ray, Hit& hit) { return bvh_scalar::traverse<false>(bvh, ray, hit); }
bool bvh8_occluded_scalar(const Bvh8& bvh, const Ray& ray) {
    Hit unused;
    return bvh_scalar::traverse<true>(bvh, ray, unused);
}

}  // namespace neumann::detail
