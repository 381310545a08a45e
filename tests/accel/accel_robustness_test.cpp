// Watertightness of closed meshes (also far from the origin), NaN/Inf rays, garbage triangles,
// and thread-count independence of the parallel builds.
#include "accel_test_util.h"

#include <chrono>
#include "core/parallel.h"
#include "geometry/triangle.h"

using namespace neumann;
using namespace neumann::test;

namespace {

/// Rays from interior points aimed exactly at every vertex and edge midpoint of a closed mesh.
std::vector<Ray> rays_at_vertices_and_edges(const Mesh& m, const std::vector<Vec3f>& origins) {
    std::vector<Ray> rays;
    for (const Vec3f& o : origins) {
        for (const Vec3f& p : m.positions) rays.push_back({o, p - o});
        for (size_t t = 0; t < m.triangles(); ++t)
            for (int k = 0; k < 3; ++k) {
                const Vec3f a = m.positions[m.indices[3 * t + k]], b = m.positions[m.indices[3 * t + (k + 1) % 3]];
                rays.push_back({o, (a + b) * 0.5f - o});
            }
    }
    return rays;
}

template <class ClosestHit>
size_t count_escapes(const std::vector<Ray>& rays, ClosestHit&& closest) {
    size_t misses = 0;
    for (const Ray& r : rays) {
        Hit h;
        if (!closest(r, h)) ++misses;
    }
    return misses;
}

struct ClosedCase {
    Mesh mesh;
    std::vector<Ray> rays;
};

std::vector<ClosedCase> closed_cases() {
    std::vector<ClosedCase> out;
    for (const Vec3f offset : {Vec3f{0, 0, 0}, Vec3f{148376, 1234, -223423}}) {
        for (int which = 0; which < 2; ++which) {
            Mesh m = which == 0 ? icosphere(3) : uv_sphere(24, 32);
            m.translate(offset);
            const std::vector<Vec3f> origins = {offset, offset + Vec3f{0.3f, -0.2f, 0.1f}, offset + Vec3f{-0.1f, 0.5f, -0.45f}};
            out.push_back({m, rays_at_vertices_and_edges(m, origins)});
        }
    }
    return out;
}

}  // namespace

class Watertight : public ::testing::TestWithParam<Subject> {};

TEST_P(Watertight, RaysFromInsideNeverEscape) {
    for (const ClosedCase& c : closed_cases()) {
        auto a = build_subject(GetParam(), c.mesh.input());
        const size_t closest = count_escapes(c.rays, [&](const Ray& r, Hit& h) { return a->intersect(r, h); });
        const size_t any = count_escapes(c.rays, [&](const Ray& r, Hit&) { return a->occluded(r); });
        EXPECT_EQ(closest, 0u) << c.mesh.name << " at " << c.mesh.positions[0].x << ", " << c.rays.size() << " rays";
        EXPECT_EQ(any, 0u) << c.mesh.name << " (any hit)";
    }
}

INSTANTIATE_TEST_SUITE_P(All, Watertight, ::testing::ValuesIn(subjects(/*with_embree=*/false)), subject_name);

// Negative control: the same rays and counter catch a test that treats points on an edge as
// outside (the classic non-watertight choice), and a plain Moller-Trumbore in float.
TEST(WatertightControl, NonWatertightTestsLeak) {
    auto leaky_edge = [](const Ray& r, const Vec3f& p0, const Vec3f& p1, const Vec3f& p2) {
        const RayShear s(r);
        const Vec3f a = p0 - s.o, b = p1 - s.o, c = p2 - s.o;
        const float ax = a[s.kx] - s.sx * a[s.kz], ay = a[s.ky] - s.sy * a[s.kz];
        const float bx = b[s.kx] - s.sx * b[s.kz], by = b[s.ky] - s.sy * b[s.kz];
        const float cx = c[s.kx] - s.sx * c[s.kz], cy = c[s.ky] - s.sy * c[s.kz];
        const float u = cx * by - cy * bx, v = ax * cy - ay * cx, w = bx * ay - by * ax;
        return (u > 0 && v > 0 && w > 0) || (u < 0 && v < 0 && w < 0);  // edges count as outside
    };
    auto moller = [](const Ray& r, const Vec3f& p0, const Vec3f& p1, const Vec3f& p2) {
        const Vec3f e1 = p1 - p0, e2 = p2 - p0, pv = cross(r.d, e2);
        const float det = dot(e1, pv);
        if (det == 0) return false;
        const float inv = 1 / det;
        const Vec3f tv = r.o - p0;
        const float u = dot(tv, pv) * inv;
        if (u < 0 || u > 1) return false;
        const Vec3f qv = cross(tv, e1);
        const float v = dot(r.d, qv) * inv;
        if (v < 0 || u + v > 1) return false;
        return dot(e2, qv) * inv >= 0;
    };
    size_t leaks_edge = 0, leaks_moller = 0;
    for (const ClosedCase& c : closed_cases()) {
        const Mesh& m = c.mesh;
        auto brute = [&](auto&& test) {
            return count_escapes(c.rays, [&](const Ray& r, Hit&) {
                for (size_t t = 0; t < m.triangles(); ++t)
                    if (test(r, m.positions[m.indices[3 * t]], m.positions[m.indices[3 * t + 1]], m.positions[m.indices[3 * t + 2]]))
                        return true;
                return false;
            });
        };
        leaks_edge += brute(leaky_edge);
        leaks_moller += brute(moller);
    }
    EXPECT_GT(leaks_edge, 0u);
    EXPECT_GT(leaks_moller, 0u);
}

class Robustness : public ::testing::TestWithParam<Subject> {};

TEST_P(Robustness, NanAndInfRaysMiss) {
    const Mesh m = icosphere(2);
    auto a = build_subject(GetParam(), m.input());
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = infinity;
    const std::vector<Ray> bad = {
        {{nan, 0, 0}, {0, 0, 1}},  {{0, 0, 0}, {nan, 0, 1}},   {{0, 0, 0}, {0, 0, 1}, nan, inf},
        {{0, 0, 0}, {0, 0, 1}, 0, nan}, {{inf, 0, 0}, {1, 0, 0}}, {{0, 0, 0}, {inf, 1, 0}},
        {{0, 0, 0}, {0, 0, 0}},     {{-inf, -inf, -inf}, {1, 1, 1}}, {{0, 0, 0}, {nan, nan, nan}},
        {{0, 0, 0}, {0, 0, 1}, 0, -inf}, {{0, 0, 0}, {0, 0, 1}, -inf, -inf}, {{0, nan, 0}, {0, 0, 1}, nan, nan},
    };
    const auto t0 = std::chrono::steady_clock::now();
    for (const Ray& r : bad) {
        Hit h;
        EXPECT_FALSE(a->intersect(r, h));
        EXPECT_FALSE(a->occluded(r));
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
}

TEST_P(Robustness, GarbageTrianglesAreSkipped) {
    Mesh m = random_soup(500, 30);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    size_t garbage = 0;
    auto add = [&](Vec3f a, Vec3f b, Vec3f c, bool is_garbage) {
        const uint32_t base = uint32_t(m.positions.size());
        m.positions.insert(m.positions.end(), {a, b, c});
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2});
        garbage += is_garbage;
    };
    for (int i = 0; i < 50; ++i) {
        const float x = 0.25f * float(i);  // exact in float, so the collinear case is exactly collinear
        add({x, 0, 0}, {x, 0, 0}, {x, 0, 0}, true);                  // a point
        add({x, 0, 0}, {x + 1, 1, 1}, {x + 2, 2, 2}, true);          // collinear
        add({nan, 0, 0}, {x, 1, 0}, {x, 0, 1}, true);                // NaN vertex
        add({x, infinity, 0}, {x, 1, 0}, {x, 0, 1}, true);           // infinite vertex
    }
    m.indices.insert(m.indices.end(), {0, 1, uint32_t(m.positions.size() + 5)});  // index out of range
    ++garbage;
    // 1e5 copies of one valid triangle: no split separates them, the build must still finish.
    const uint32_t base = uint32_t(m.positions.size());
    m.positions.insert(m.positions.end(), {{0.4f, 0.5f, 0.5f}, {0.6f, 0.5f, 0.5f}, {0.5f, 0.6f, 0.5f}});
    for (int i = 0; i < 100000; ++i) m.indices.insert(m.indices.end(), {base, base + 1, base + 2});
    auto a = build_subject(GetParam(), m.input());
    ASSERT_TRUE(a);
    EXPECT_EQ(a->stats().skipped_triangles, garbage);
    auto oracle = build_accel(AccelKind::BruteForce, m.input());
    EXPECT_EQ(oracle->stats().skipped_triangles, garbage);
    std::vector<Ray> rays = random_rays(random_soup(500, 30), 200, 31);
    rays.push_back({{0.5f, 0.55f, 2}, {0, 0, -1}});  // straight at the stacked copies
    const Agreement g = compare(*oracle, *a, rays);
    if (GetParam().kind != AccelKind::Embree) {
        EXPECT_EQ(g.mismatches, 0u) << g.first_failure;
    }
    Hit h;
    ASSERT_TRUE(a->intersect(rays.back(), h));
    EXPECT_NEAR(h.t, 1.5f, 1e-5f);
    EXPECT_GE(h.prim, 500u + 201u);
}

INSTANTIATE_TEST_SUITE_P(All, Robustness, ::testing::ValuesIn(subjects()), subject_name);

// Parallel builds give the same tree as serial ones: same statistics and bit-identical hits.
TEST(ParallelBuild, SameTreeForAnyThreadCount) {
    const Mesh m = random_soup(24000, 40);  // above every parallel threshold
    const std::vector<Ray> rays = random_rays(m, 2000, 41);
    for (AccelKind kind : {AccelKind::Bvh, AccelKind::BvhSpatialSplits, AccelKind::KdTree}) {
        set_thread_count(1);
        auto serial = build_accel(kind, m.input());
        set_thread_count(2);
        auto parallel = build_accel(kind, m.input());
        set_thread_count(0);
        const AccelStats s = serial->stats(), p = parallel->stats();
        EXPECT_EQ(s.node_count, p.node_count) << accel_kind_name(kind);
        EXPECT_EQ(s.leaf_count, p.leaf_count) << accel_kind_name(kind);
        EXPECT_EQ(s.bytes, p.bytes) << accel_kind_name(kind);
        EXPECT_EQ(s.sah_cost, p.sah_cost) << accel_kind_name(kind);
        size_t differ = 0;
        for (const Ray& r : rays) {
            Hit a, b;
            const bool ha = serial->intersect(r, a), hb = parallel->intersect(r, b);
            differ += ha != hb || a.prim != b.prim || float_bits(a.t) != float_bits(b.t);
        }
        EXPECT_EQ(differ, 0u) << accel_kind_name(kind);
    }
}

TEST(AccelNames, RoundTrip) {
    for (AccelKind k : {AccelKind::BruteForce, AccelKind::Bvh, AccelKind::BvhSpatialSplits, AccelKind::KdTree, AccelKind::Embree}) {
        AccelKind parsed;
        ASSERT_TRUE(parse_accel_kind(accel_kind_name(k), parsed));
        EXPECT_EQ(parsed, k);
    }
    AccelKind unused;
    EXPECT_FALSE(parse_accel_kind("bhv", unused));
}
