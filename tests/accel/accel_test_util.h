// The structures under test (each BVH kernel separately) and the comparison against the oracle.
#pragma once
#include <gtest/gtest.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ostream>
#include <set>
#include <string>
#include "accel/accel.h"
#include "accel/cpu_features.h"
#include "test_meshes.h"

namespace neumann::test {

struct Subject {
    AccelKind kind;
    const char* simd;  // value for NEU_ACCEL_SIMD during the build ("" = best available)
    const char* label;  // test-name suffix: letters, digits and '_' only (gtest_discover_tests)
};

// Failure messages print the configuration instead of the struct's bytes (which hold pointers,
// so they changed from run to run).
inline void PrintTo(const Subject& s, std::ostream* os) {
    *os << s.label << " (--accel " << accel_kind_name(s.kind) << ", NEU_ACCEL_SIMD=" << (*s.simd ? s.simd : "best") << ")";
}

/// Name generator for INSTANTIATE_TEST_SUITE_P over subjects(): "bvh_scalar", "kdtree", ...
inline std::string subject_name(const ::testing::TestParamInfo<Subject>& info) { return info.param.label; }

inline std::vector<Subject> subjects(bool with_embree = true) {
    // "bvh" is the default kernel; every kernel the CPU supports is also named on its own.
    std::vector<Subject> s = {{AccelKind::Bvh, "", "bvh"},
                              {AccelKind::Bvh, "scalar", "bvh_scalar"}};
    if (detail::cpu_simd_level() >= detail::SimdLevel::Avx2) s.push_back({AccelKind::Bvh, "avx2", "bvh_avx2"});
    if (detail::cpu_simd_level() >= detail::SimdLevel::Avx512) s.push_back({AccelKind::Bvh, "avx512", "bvh_avx512"});
    s.insert(s.end(), {{AccelKind::BvhSpatialSplits, "", "sbvh"},
                              {AccelKind::KdTree, "", "kdtree"},
                              {AccelKind::KdTree, "scalar", "kdtree_scalar"}});
#if defined(NEU_HAVE_EMBREE)
    if (with_embree) s.push_back({AccelKind::Embree, "", "embree"});
#endif
    return s;
}

inline std::unique_ptr<Accel> build_subject(const Subject& s, const TriangleInput& in) {
    // Restore what the environment held (NEU_ACCEL_SIMD=scalar for the whole run must stay set).
    const char* outer = std::getenv("NEU_ACCEL_SIMD");
    const std::string saved = outer ? outer : "";
    if (*s.simd) setenv("NEU_ACCEL_SIMD", s.simd, 1);
    auto a = build_accel(s.kind, in);
    // The kernel this build selected (the structures read the same level at each build): on a CPU
    // without AVX2 "bvh" and "kdtree" test the scalar kernel, and the output must say so.
    detail::SimdLevel level = detail::simd_level();
    if (s.kind == AccelKind::KdTree) level = std::min(level, detail::SimdLevel::Avx2);  // no AVX-512 kD-tree kernel
    const char* kernel = detail::simd_level_name(level);
    if (outer) setenv("NEU_ACCEL_SIMD", saved.c_str(), 1); else unsetenv("NEU_ACCEL_SIMD");
    if (s.kind == AccelKind::Bvh || s.kind == AccelKind::BvhSpatialSplits || s.kind == AccelKind::KdTree) {
        static std::set<std::string> named;
        if (named.insert(s.label).second) {
            std::printf("subject %s: %s kernel%s\n", s.label, kernel,
                        !*s.simd && std::string(kernel) == "scalar" ? " (no AVX2 on this CPU: the SIMD kernels are not tested)" : "");
            ::testing::Test::RecordProperty(std::string("kernel_") + s.label, kernel);
        }
    }
    return a;
}

struct Agreement {
    size_t rays = 0, hits = 0, mismatches = 0, any_hit_disagreements = 0;
    std::string first_failure;
};

/// Closest hits must match the oracle: same hit/miss and |dt| <= 1e-4 t (a different primitive is
/// accepted only at the same t, a tie). Any hit must agree with closest hit on hit/miss.
inline Agreement compare(const Accel& oracle, const Accel& subject, const std::vector<Ray>& rays) {
    Agreement a;
    for (const Ray& r : rays) {
        Hit ho, hs;
        const bool bo = oracle.intersect(r, ho), bs = subject.intersect(r, hs);
        ++a.rays;
        a.hits += bo;
        bool bad = bo != bs;
        if (bo && bs) {
            const float tol = 1e-4f * std::max(std::abs(ho.t), 1e-30f);
            bad = std::abs(ho.t - hs.t) > tol;
            if (!bad && ho.prim == hs.prim) bad = std::abs(ho.u - hs.u) > 1e-3f || std::abs(ho.v - hs.v) > 1e-3f;
        }
        if (bad) {
            if (a.mismatches++ == 0) {
                char buf[320];
                std::snprintf(buf, sizeof buf, "ray o=(%g,%g,%g) d=(%g,%g,%g) [%g,%g]: oracle %d t=%g prim=%u, %s %d t=%g prim=%u",
                              r.o.x, r.o.y, r.o.z, r.d.x, r.d.y, r.d.z, r.tmin, r.tmax, bo, ho.t, ho.prim,
                              subject.name(), bs, hs.t, hs.prim);
                a.first_failure = buf;
            }
        }
        if (subject.occluded(r) != bs) ++a.any_hit_disagreements;
    }
    return a;
}

}  // namespace neumann::test
