// Unit tests of the watertight ray/triangle test (geometry/triangle.h) on the cases that break
// naive tests: shared edges and vertices, zero direction components, [tmin, tmax], degeneracy.
#include <gtest/gtest.h>
#include "geometry/triangle.h"
#include <vector>
#include "math/rng.h"

using namespace neumann;

namespace {

bool hit(const Ray& r, Vec3f a, Vec3f b, Vec3f c, TriangleHit* out = nullptr) {
    TriangleHit h;
    const bool ok = intersect_triangle(r, a, b, c, h);
    if (ok && out) *out = h;
    return ok;
}

const Vec3f A{0, 0, 0}, B{1, 0, 0}, C{0, 1, 0};

}  // namespace

TEST(Triangle, BarycentricsAndDistance) {
    TriangleHit h;
    Ray r{{0.25f, 0.5f, 2}, {0, 0, -1}};
    ASSERT_TRUE(hit(r, A, B, C, &h));
    EXPECT_FLOAT_EQ(h.t, 2.0f);
    EXPECT_FLOAT_EQ(h.u, 0.25f);  // weight of B
    EXPECT_FLOAT_EQ(h.v, 0.5f);   // weight of C
    // Direction not unit length: t is in units of |d|.
    r.d = {0, 0, -4};
    ASSERT_TRUE(hit(r, A, B, C, &h));
    EXPECT_FLOAT_EQ(h.t, 0.5f);
    // Both windings hit (no backface culling).
    EXPECT_TRUE(hit(r, A, C, B));
}

TEST(Triangle, SharedEdgeAndVertexAreNeverMissed) {
    // A closed fan of seven triangles around an off-grid centre: rays through the centre vertex
    // and through points of the shared spokes must hit at least one triangle, every time.
    const Vec3f centre{0.3f, 0.2f, 0.1f};
    std::vector<Vec3f> ring;
    for (int i = 0; i < 7; ++i) {
        const float a = two_pi * (float(i) + 0.13f * float(i % 3)) / 7;
        ring.push_back({std::cos(a) * 1.3f, std::sin(a) * 0.9f, 0.05f * float(i % 2)});
    }
    Pcg32 rng(7, 11);
    int misses = 0;
    for (int i = 0; i < 20000; ++i) {
        const int spoke = int(rng.next_bounded(7));
        const float s = i % 4 == 0 ? 0.0f : rng.next_float();
        const Vec3f target = centre * (1 - s) + ring[size_t(spoke)] * s;
        Vec3f o{4 * rng.next_float() - 2, 4 * rng.next_float() - 2, 0.5f + 3 * rng.next_float()};
        if (i % 3 == 0) o.z = -o.z;
        const Ray r{o, target - o};
        bool any = false;
        for (int k = 0; k < 7; ++k) any |= hit(r, centre, ring[size_t(k)], ring[size_t((k + 1) % 7)]);
        misses += !any;
    }
    EXPECT_EQ(misses, 0);
}

TEST(Triangle, ZeroDirectionComponents) {
    // Axis-parallel rays: two of three direction components are exactly zero.
    EXPECT_TRUE(hit({{0.2f, 0.2f, 5}, {0, 0, -1}}, A, B, C));
    EXPECT_TRUE(hit({{0.2f, 0.2f, -5}, {0, 0, 1}}, A, B, C));
    const Vec3f p{0, 0, 0}, q{0, 0, 1}, s{0, 1, 0};  // triangle in the x = 0 plane
    EXPECT_TRUE(hit({{-3, 0.2f, 0.2f}, {1, 0, 0}}, p, q, s));
    EXPECT_FALSE(hit({{-3, 0.2f, 0.2f}, {0, 1, 0}}, p, q, s));  // parallel to the plane
    // Ray in the plane of the triangle: no hit (zero determinant), no NaN.
    EXPECT_FALSE(hit({{-1, 0.3f, 0}, {1, 0, 0}}, A, B, C));
}

TEST(Triangle, HonoursTminTmax) {
    Ray r{{0.25f, 0.25f, 2}, {0, 0, -1}};
    r.tmax = 1.999f;
    EXPECT_FALSE(hit(r, A, B, C));
    r.tmax = 2.0f;
    EXPECT_TRUE(hit(r, A, B, C));  // inclusive
    r.tmin = 2.001f;
    r.tmax = infinity;
    EXPECT_FALSE(hit(r, A, B, C));
    r = {{0.25f, 0.25f, 0}, {0, 0, -1}};  // origin on the surface, t = 0
    EXPECT_TRUE(hit(r, A, B, C));
    r.tmin = 1e-4f;
    EXPECT_FALSE(hit(r, A, B, C));
}

TEST(Triangle, DegenerateAndNonFinite) {
    const Ray r{{0.0f, 0.0f, 1}, {0, 0, -1}};
    EXPECT_FALSE(hit(r, A, A, A));                    // a point
    EXPECT_FALSE(hit(r, {-1, 0, 0}, A, {1, 0, 0}));   // a segment through the ray
    const float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_FALSE(hit(r, {nan, 0, 0}, B, C));
    EXPECT_TRUE(triangle_is_degenerate(A, A, B));
    EXPECT_TRUE(triangle_is_degenerate({nan, 0, 0}, B, C));
    EXPECT_TRUE(triangle_is_degenerate({infinity, 0, 0}, B, C));
    EXPECT_FALSE(triangle_is_degenerate(A * 1e-20f, B * 1e-20f, C * 1e-20f));  // tiny but valid
    EXPECT_FALSE(triangle_is_degenerate(A, B, C));
    // Rays that cannot be traced.
    EXPECT_FALSE(hit({{nan, 0, 1}, {0, 0, -1}}, A, B, C));
    EXPECT_FALSE(hit({{0.1f, 0.1f, 1}, {0, 0, 0}}, A, B, C));
    EXPECT_FALSE(hit({{0.1f, 0.1f, 1}, {0, infinity, -1}}, A, B, C));
    EXPECT_FALSE(hit({{0.1f, 0.1f, 1}, {0, 0, -1}, 0, nan}, A, B, C));
}

TEST(Triangle, TinyAndHugeTriangles) {
    EXPECT_TRUE(hit({{0.2e-20f, 0.2e-20f, 1}, {0, 0, -1}}, A * 1e-20f, B * 1e-20f, C * 1e-20f));
    EXPECT_TRUE(hit({{0.2e15f, 0.2e15f, 1}, {0, 0, -1}}, A * 1e15f, B * 1e15f, C * 1e15f));
}
