// Unit tests of the watertight ray/triangle test (geometry/triangle.h) on the cases that break
// naive tests: shared edges and vertices, zero direction components, [tmin, tmax], degeneracy.
#include <gtest/gtest.h>
#include "geometry/triangle.h"
#include <cmath>
#include <cstdlib>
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
    // Origin on the surface: t = 0 is not certainly positive, so the ray does not hit the
    // surface it starts on, even with tmin = 0 (nor with tmin < 0: t must be positive).
    r = {{0.25f, 0.25f, 0}, {0, 0, -1}};
    EXPECT_FALSE(hit(r, A, B, C));
    r.tmin = -1.0f;
    EXPECT_FALSE(hit(r, A, B, C));
    // The bound is the rounding error of this ray's arithmetic, not a fixed epsilon: here every
    // step is exact, so a surface 1e-9 in front is hit and one 1e-9 behind is not.
    r = {{0.25f, 0.25f, 1e-9f}, {0, 0, -1}};
    EXPECT_TRUE(hit(r, A, B, C));
    r = {{0.25f, 0.25f, -1e-9f}, {0, 0, -1}};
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

namespace {

/// t of the ray's intersection with the triangle's plane, in double (a reference far more
/// accurate than the float test it checks).
double plane_t_double(const Ray& r, Vec3f p0, Vec3f p1, Vec3f p2) {
    const double e1[3] = {double(p1.x) - p0.x, double(p1.y) - p0.y, double(p1.z) - p0.z};
    const double e2[3] = {double(p2.x) - p0.x, double(p2.y) - p0.y, double(p2.z) - p0.z};
    const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    const double w[3] = {double(p0.x) - r.o.x, double(p0.y) - r.o.y, double(p0.z) - r.o.z};
    return (n[0] * w[0] + n[1] * w[1] + n[2] * w[2]) / (n[0] * r.d.x + n[1] * r.d.y + n[2] * r.d.z);
}

}  // namespace

TEST(Triangle, HitsAreCertainlyInFrontOfTheOrigin) {
    // Rays leave points on (in float: next to) random triangles of every scale, in random
    // directions of random length. Whenever the test reports a hit, the exact plane distance must
    // be positive. Without the error bound on t about half of these rays hit the triangle they
    // leave, and over a hundred of them a plane that lies behind the origin.
    Pcg32 rng = Pcg32::stream(0x7e57, 0);
    int hits = 0, control_misses = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        const float scale = std::pow(10.0f, rng.next_float() * 8 - 4);
        const Vec3f centre = Vec3f{rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f} * (scale * 10);
        const auto vertex = [&] {
            return centre + Vec3f{rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f} * scale;
        };
        const Vec3f p0 = vertex(), p1 = vertex(), p2 = vertex();
        const float b1 = 0.1f + rng.next_float() * 0.3f, b2 = 0.1f + rng.next_float() * 0.3f;
        const Vec3f o = p0 * (1 - b1 - b2) + p1 * b1 + p2 * b2;
        const float length_scale = std::pow(10.0f, rng.next_float() * 4 - 2);
        const Vec3f d = Vec3f{rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f} * length_scale;
        const Ray r{o, d};
        TriangleHit h;
        if (intersect_triangle(r, p0, p1, p2, h)) {
            ++hits;
            EXPECT_GT(plane_t_double(r, p0, p1, p2), 0.0) << "trial " << trial << ": reported t = " << h.t;
        }
        // Control: the bound must not swallow real hits. From 1e-3 of the triangle's size above
        // the same point, a ray back towards the surface hits it.
        const Vec3f n = normalize(cross(p1 - p0, p2 - p0));
        if (!intersect_triangle({o + n * (scale * 1e-3f), -n * length_scale}, p0, p1, p2, h)) ++control_misses;
    }
    // The hits left are of a plane that lies, exactly, just in front of the rounded origin.
    EXPECT_LT(hits, 400);
    EXPECT_EQ(control_misses, 0);
}

TEST(Triangle, SponzaSelfIntersectionRegression) {
    // Two diffuse bounce rays from the Sponza benchmark whose float t for a neighbouring triangle
    // came out positive (3.9e-6, 1.8e-5) while the plane lies behind the origin (exact t -3.4e-5,
    // -1.0e-5); which structure reported the hit depended on its box culling.
    const auto hex = [](const char* s) { return std::strtof(s, nullptr); };
    const Ray r0{{hex("0x1.8e1362p+1"), hex("0x1.f4961p+3"), hex("-0x1.369754p+1")},
                 {hex("0x1.89f0cp-1"), hex("0x1.1c6e0ep-1"), hex("0x1.42d42p-2")}};
    EXPECT_FALSE(hit(r0, {hex("0x1.5a78cp+3"), hex("0x1.f44412p+3"), hex("-0x1.3591c4p+1")},
                     {hex("0x1.5aba4ap+3"), hex("0x1.f495fep+3"), hex("-0x1.3697f2p+1")},
                     {hex("0x1.da7b0cp-8"), hex("0x1.f495fep+3"), hex("-0x1.3697f2p+1")}));
    const Ray r1{{hex("0x1.4675a6p+1"), hex("0x1.ec9d08p+3"), hex("-0x1.425e72p+1")},
                 {hex("0x1.67811ap-1"), hex("-0x1.16c92ep-1"), hex("0x1.d5cdfep-2")}};
    EXPECT_FALSE(hit(r1, {hex("0x1.9c9f94p+2"), hex("0x1.e7255cp+3"), hex("-0x1.425e9ap+1")},
                     {hex("0x1.c824b4p+2"), hex("0x1.e7255cp+3"), hex("-0x1.425e9ap+1")},
                     {hex("0x1.da7b0cp-8"), hex("0x1.efc93p+3"), hex("-0x1.425e9ap+1")}));
}
