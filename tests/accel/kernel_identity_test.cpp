// The BVH kernels (scalar, AVX2, AVX-512, whichever this CPU runs) return the same hits bit for
// bit: same hit/miss, t, primitive and barycentrics, ray by ray, and the same any-hit answer; the
// AVX2 and AVX-512 kernels also visit the same nodes and triangles. An image therefore does not
// depend on the kernel the CPU picked. Agreement with the brute-force oracle is
// accel_agreement_test.cpp's job; this suite is about the kernels agreeing with each other where
// the oracle's tolerance would let them differ: ties between coincident triangles, rays through
// shared edges and vertices (the double-precision fallback), rays from inside closed meshes.
#include "accel_test_util.h"

#include <bit>
#include <cstring>
#include "accel/cpu_features.h"

using namespace neumann;
using namespace neumann::test;

namespace {

struct Kernel {
    const char* simd;  // NEU_ACCEL_SIMD value
    detail::SimdLevel level;
};

std::vector<Kernel> kernels_of_this_cpu() {
    std::vector<Kernel> k = {{"scalar", detail::SimdLevel::Scalar}};
    if (detail::cpu_simd_level() >= detail::SimdLevel::Avx2) k.push_back({"avx2", detail::SimdLevel::Avx2});
    if (detail::cpu_simd_level() >= detail::SimdLevel::Avx512) k.push_back({"avx512", detail::SimdLevel::Avx512});
    return k;
}

std::unique_ptr<Accel> build_with(const Kernel& k, const Mesh& m) {
    const char* outer = std::getenv("NEU_ACCEL_SIMD");
    const std::string saved = outer ? outer : "";
    setenv("NEU_ACCEL_SIMD", k.simd, 1);
    auto a = build_accel(AccelKind::Bvh, m.input());
    EXPECT_EQ(detail::simd_level(), k.level) << "NEU_ACCEL_SIMD=" << k.simd << " did not select its kernel";
    if (outer) setenv("NEU_ACCEL_SIMD", saved.c_str(), 1); else unsetenv("NEU_ACCEL_SIMD");
    return a;
}

/// Every triangle twice, on the same vertices: closest hits tie in t and the kernels'
/// tie-breaking is what picks the primitive.
Mesh with_coincident_copies(Mesh m) {
    m.name += "+copies";
    const size_t n = m.indices.size();
    for (size_t i = 0; i < n; ++i) m.indices.push_back(m.indices[i]);
    return m;
}

std::vector<Ray> rays_for(const Mesh& m, uint64_t seed) {
    std::vector<Ray> rays = random_rays(m, 3000, seed);
    Pcg32 rng = Pcg32::stream(seed, 9);
    const Bounds3f b = m.bounds();
    for (int i = 0; i < 1500; ++i) {
        // Exactly at vertices and edge midpoints: the AVX kernels' edge fallback in double.
        const uint32_t t = rng.next_bounded(uint32_t(m.triangles()));
        const Vec3f p0 = m.positions[m.indices[3 * t]], p1 = m.positions[m.indices[3 * t + 1]];
        const Vec3f o = random_in(rng, {b.lo - b.diagonal(), b.hi + b.diagonal()});
        rays.push_back({o, (i % 2 ? p0 : (p0 + p1) * 0.5f) - o});
        // From inside the bounds, in a random direction, sometimes clipped.
        Ray r{random_in(rng, b), random_direction(rng)};
        if (i % 3 == 0) r.tmax = 0.1f * length(b.diagonal());
        rays.push_back(r);
    }
    return rays;
}

uint32_t bits(float x) { return std::bit_cast<uint32_t>(x); }

struct Answers {
    std::vector<uint8_t> hit, any;
    std::vector<Hit> hits;
    TraversalCounts closest_counts, any_counts;
};

Answers trace(const Accel& a, const std::vector<Ray>& rays) {
    Answers r;
    for (const Ray& ray : rays) {
        Hit h;
        r.hit.push_back(a.intersect(ray, h));
        r.hits.push_back(r.hit.back() ? h : Hit{});
        r.any.push_back(a.occluded(ray));
        Hit hc;
        const bool bc = a.intersect_counted(ray, hc, r.closest_counts);
        EXPECT_EQ(bc, bool(r.hit.back()));
        if (bc) {
            EXPECT_EQ(bits(hc.t), bits(h.t));
        }
        EXPECT_EQ(a.occluded_counted(ray, r.any_counts), bool(r.any.back()));
    }
    return r;
}

/// The number of rays whose answers differ in any bit; the first difference goes to `first`.
size_t differences(const Answers& x, const Answers& y, const std::vector<Ray>& rays, std::string& first) {
    size_t bad = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
        const Hit &a = x.hits[i], &b = y.hits[i];
        const bool same = x.hit[i] == y.hit[i] && x.any[i] == y.any[i] &&
                          (!x.hit[i] || (bits(a.t) == bits(b.t) && a.prim == b.prim && bits(a.u) == bits(b.u) &&
                                         bits(a.v) == bits(b.v)));
        if (same) continue;
        if (bad++ == 0) {
            char buf[400];
            const Ray& r = rays[i];
            std::snprintf(buf, sizeof buf,
                          "ray %zu o=(%a,%a,%a) d=(%a,%a,%a) [%a,%a]: hit %d/%d t %a/%a prim %u/%u u %a/%a v %a/%a any %d/%d", i,
                          r.o.x, r.o.y, r.o.z, r.d.x, r.d.y, r.d.z, r.tmin, r.tmax, x.hit[i], y.hit[i], a.t, b.t, a.prim,
                          b.prim, a.u, b.u, a.v, b.v, x.any[i], y.any[i]);
            first = buf;
        }
    }
    return bad;
}

void expect_identical_kernels(const Mesh& m, uint64_t seed) {
    const std::vector<Kernel> kernels = kernels_of_this_cpu();
    if (kernels.size() == 1) GTEST_SKIP() << "only the scalar kernel runs on this CPU";
    const std::vector<Ray> rays = rays_for(m, seed);
    std::vector<Answers> answers;
    for (const Kernel& k : kernels) answers.push_back(trace(*build_with(k, m), rays));
    size_t hits = 0;
    for (uint8_t h : answers[0].hit) hits += h;
    EXPECT_GT(hits, rays.size() / 4) << "too few hits for the comparison to mean much";
    for (size_t k = 1; k < kernels.size(); ++k) {
        std::string first;
        EXPECT_EQ(differences(answers[0], answers[k], rays, first), 0u)
            << m.name << ": scalar vs " << kernels[k].simd << ", first: " << first;
    }
    if (kernels.size() == 3) {
        // The two SIMD kernels visit the nodes in the same order and test the same blocks, so
        // their counts agree exactly.
        const Answers &a = answers[1], &b = answers[2];
        EXPECT_EQ(a.closest_counts.nodes, b.closest_counts.nodes) << m.name;
        EXPECT_EQ(a.closest_counts.boxes, b.closest_counts.boxes) << m.name;
        EXPECT_EQ(a.closest_counts.triangles, b.closest_counts.triangles) << m.name;
        EXPECT_EQ(a.any_counts.nodes, b.any_counts.nodes) << m.name;
        EXPECT_EQ(a.any_counts.triangles, b.any_counts.triangles) << m.name;
    }
}

}  // namespace

TEST(BvhKernelIdentity, RandomSoupWithTies) { expect_identical_kernels(with_coincident_copies(random_soup(3000, 41)), 42); }

TEST(BvhKernelIdentity, ClosedSpheres) {
    Mesh m = icosphere(4);
    m.translate({148376, 1234, -223423});  // far from the origin: large rounding in the shear
    expect_identical_kernels(m, 43);
    expect_identical_kernels(with_coincident_copies(uv_sphere(24, 32)), 44);
}

TEST(BvhKernelIdentity, StaircaseOfAxisAlignedQuads) { expect_identical_kernels(staircase(40), 45); }

TEST(BvhKernelIdentity, Teapot) {
    const std::string path = shared_scenes_dir() + "/teapot/teapot.obj";
    NEU_REQUIRE_SHARED_FILE(path);
    Mesh m;
    ASSERT_TRUE(read_obj(path, m)) << path << " is there but does not parse";
    expect_identical_kernels(m, 46);
}

TEST(BvhKernelSelection, EnvironmentCapsTheLevel) {
    const char* outer = std::getenv("NEU_ACCEL_SIMD");
    const std::string saved = outer ? outer : "";
    setenv("NEU_ACCEL_SIMD", "scalar", 1);
    EXPECT_EQ(detail::simd_level(), detail::SimdLevel::Scalar);
    setenv("NEU_ACCEL_SIMD", "avx2", 1);
    EXPECT_EQ(detail::simd_level(), std::min(detail::SimdLevel::Avx2, detail::cpu_simd_level()));
    setenv("NEU_ACCEL_SIMD", "avx512", 1);
    EXPECT_EQ(detail::simd_level(), detail::cpu_simd_level());  // a cap above the CPU is the CPU
    setenv("NEU_ACCEL_SIMD", "avx9", 1);  // not a level: the default, not "no cap"
    EXPECT_EQ(detail::simd_level(), std::min(detail::k_default_simd_cap, detail::cpu_simd_level()));
    unsetenv("NEU_ACCEL_SIMD");
    EXPECT_EQ(detail::simd_level(), std::min(detail::k_default_simd_cap, detail::cpu_simd_level()));
    EXPECT_STREQ(detail::simd_level_name(detail::SimdLevel::Avx512), "avx512");
    if (outer) setenv("NEU_ACCEL_SIMD", saved.c_str(), 1);
}
