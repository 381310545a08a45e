// AVX2 kD-tree traversal: the plain entry points of the kernel in kd_kernel_avx2.h.
#include "accel/kd_kernel_avx2.h"

namespace neumann::detail {

bool kd_intersect_avx2(const KdTree& kd, const Ray& ray, Hit& hit) { return kd_avx2::traverse<false>(kd, ray, hit); }

bool kd_occluded_avx2(const KdTree& kd, const Ray& ray) {
    Hit unused;
    return kd_avx2::traverse<true>(kd, ray, unused);
}

}  // namespace neumann::detail
