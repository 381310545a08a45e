// Names of the structures and the one factory behind accel.h; also the run-time SIMD choice.
#include "accel/accel.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include "accel/brute_force.h"
#include "accel/bvh_wide.h"
#include "accel/cpu_features.h"
#include "accel/kdtree.h"

namespace neumann {

namespace detail {
std::unique_ptr<Accel> build_embree(const TriangleInput& input, const AccelOptions& options);

SimdLevel cpu_simd_level() {
    SimdLevel best = SimdLevel::Scalar;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) best = SimdLevel::Avx2;
    // The AVX-512 kernels are compiled with F, VL, DQ and BW (src/CMakeLists.txt).
    if (best == SimdLevel::Avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
        __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw"))
        best = SimdLevel::Avx512;
#endif
    return best;
}

SimdLevel simd_level() {
    SimdLevel best = cpu_simd_level();
    // Any other value (unset, empty, misspelt) leaves the default: a typo must not switch kernels.
    SimdLevel cap = k_default_simd_cap;
    if (const char* env = std::getenv("NEU_ACCEL_SIMD")) {
        if (std::strcmp(env, "scalar") == 0) cap = SimdLevel::Scalar;
        else if (std::strcmp(env, "avx2") == 0) cap = SimdLevel::Avx2;
        else if (std::strcmp(env, "avx512") == 0) cap = SimdLevel::Avx512;
    }
    return std::min(best, cap);
}

const char* simd_level_name(SimdLevel level) {
    return level == SimdLevel::Avx512 ? "avx512" : level == SimdLevel::Avx2 ? "avx2" : "scalar";
}
}  // namespace detail

namespace {
struct KindName { AccelKind kind; const char* name; };
constexpr KindName k_names[] = {{AccelKind::BruteForce, "bruteforce"}, {AccelKind::Bvh, "bvh"},
                                {AccelKind::BvhSpatialSplits, "bvh-sbvh"}, {AccelKind::KdTree, "kdtree"},
                                {AccelKind::Embree, "embree"}};
}  // namespace

bool Accel::intersect_counted(const Ray& ray, Hit& hit, TraversalCounts&) const { return intersect(ray, hit); }
bool Accel::occluded_counted(const Ray& ray, TraversalCounts&) const { return occluded(ray); }

bool parse_accel_kind(const std::string& name, AccelKind& out) {
    for (const auto& k : k_names)
        if (name == k.name) { out = k.kind; return true; }
    return false;
}

const char* accel_kind_name(AccelKind kind) {
    for (const auto& k : k_names)
        if (k.kind == kind) return k.name;
    return "unknown";
}

std::unique_ptr<Accel> build_accel(AccelKind kind, const TriangleInput& input, const AccelOptions& options) {
    switch (kind) {
        case AccelKind::BruteForce: return detail::build_brute_force(input, options);
        case AccelKind::Bvh: return detail::build_wide_bvh(input, options, /*spatial_splits=*/false);
        case AccelKind::BvhSpatialSplits: return detail::build_wide_bvh(input, options, /*spatial_splits=*/true);
        case AccelKind::KdTree: return detail::build_kdtree(input, options);
        case AccelKind::Embree:
#if defined(NEU_HAVE_EMBREE)
            return detail::build_embree(input, options);
#else
            return nullptr;
#endif
    }
    return nullptr;
}

}  // namespace neumann
