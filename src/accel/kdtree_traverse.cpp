// Scalar kD-tree traversal: the plain entry points of the kernel in kd_kernel_scalar.h.
#include "accel/kd_kernel_scalar.h"

namespace neumann::detail {

bool kd_intersect_scalar(const KdTree& kd, const Ray& ray, Hit& hit) { return kd_scalar::traverse<false>(kd, ray, hit); }

bool kd_occluded_scalar(const KdTree& kd, const Ray& ray) {
    Hit unused;
    return kd_scalar::traverse<true>(kd, ray, unused);
}

}  // namespace neumann::detail
