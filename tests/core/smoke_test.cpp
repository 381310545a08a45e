#include <gtest/gtest.h>
#include "math/transform.h"
#include "math/rng.h"

using namespace neumann;

TEST(Transform, InverseRoundTrip) {
    Transform t = Transform::translate({1, 2, 3}) * Transform::rotate(33, {1, 1, 0}) * Transform::scale({2, 3, 4});
    Vec3f p{0.3f, -1.2f, 5.0f};
    Vec3f q = t.inverse().point(t.point(p));
    EXPECT_NEAR(q.x, p.x, 1e-5f);
    EXPECT_NEAR(q.y, p.y, 1e-5f);
    EXPECT_NEAR(q.z, p.z, 1e-5f);
}

// Known values, which a round trip cannot see (it holds for any invertible matrix).
void expect_vec(const Vec3f& got, const Vec3f& want, const char* what) {
    EXPECT_NEAR(got.x, want.x, 1e-6f) << what;
    EXPECT_NEAR(got.y, want.y, 1e-6f) << what;
    EXPECT_NEAR(got.z, want.z, 1e-6f) << what;
}

TEST(Transform, RotationTranslationAndScaleHaveTheirKnownValues) {
    // Right-handed rotation by +90 degrees about y: x -> -z, z -> x, y fixed.
    const Transform r = Transform::rotate(90, {0, 1, 0});
    expect_vec(r.vector({1, 0, 0}), {0, 0, -1}, "R_y(90) x");
    expect_vec(r.vector({0, 0, 1}), {1, 0, 0}, "R_y(90) z");
    expect_vec(r.point({0, 2, 0}), {0, 2, 0}, "R_y(90) y");
    expect_vec(Transform::rotate(90, {0, 0, 1}).vector({1, 0, 0}), {0, 1, 0}, "R_z(90) x");
    expect_vec(Transform::rotate(90, {1, 0, 0}).vector({0, 1, 0}), {0, 0, 1}, "R_x(90) y");
    // Translation moves points, not vectors or normals.
    const Transform t = Transform::translate({1, 2, 3});
    expect_vec(t.point({0.5f, 0, -1}), {1.5f, 2, 2}, "T point");
    expect_vec(t.vector({0.5f, 0, -1}), {0.5f, 0, -1}, "T vector");
    expect_vec(t.normal({0, 1, 0}), {0, 1, 0}, "T normal");
    // Non-uniform scale: points and vectors by S, normals by S^-T = diag(1/2, 1/4, 1): the normal
    // of the plane x + y = 1 (through (1, 0) and (0, 1), mapped to (2, 0) and (0, 4)) becomes
    // proportional to (1/2, 1/4, 0), and stays perpendicular to the mapped plane.
    const Transform s = Transform::scale({2, 4, 1});
    expect_vec(s.point({1, 1, 1}), {2, 4, 1}, "S point");
    expect_vec(s.vector({1, -1, 0}), {2, -4, 0}, "S vector");
    expect_vec(s.normal({1, 1, 0}), {0.5f, 0.25f, 0}, "S normal");
    EXPECT_NEAR(dot(s.normal({1, 1, 0}), s.vector({1, -1, 0})), 0.0f, 1e-6f);
    // A diagonal matrix is its own transpose; after a rotation the inverse alone would be wrong:
    // M = R_z(90) S(2, 1, 1) maps the tangent (1, -1, 0) to (1, 2, 0), the normal to R S^-1 n.
    const Transform rs = Transform::rotate(90, {0, 0, 1}) * Transform::scale({2, 1, 1});
    expect_vec(rs.vector({1, -1, 0}), {1, 2, 0}, "RS vector");
    expect_vec(rs.normal({1, 1, 0}), {-1, 0.5f, 0}, "RS normal");
    // Composition applies the right factor first: T * R moves the rotated point.
    expect_vec((t * r).point({1, 0, 0}), {1, 2, 2}, "T * R");
    expect_vec((r * t).point({1, 0, 0}), {3, 2, -2}, "R * T");
}

// The same checks reject a transform that is invertible but wrong (negative control): the
// transpose of the rotation (R_y(-90)) and normals transformed by S itself.
TEST(TransformControl, WrongTransformsFailTheKnownValues) {
    const Vec3f x_rot = Transform::rotate(-90, {0, 1, 0}).vector({1, 0, 0});
    EXPECT_GT(length(x_rot - Vec3f(0, 0, -1)), 1.0f);
    const Transform s = Transform::scale({2, 4, 1});
    const Vec3f n_by_s = s.vector({1, 1, 0});
    EXPECT_GT(length(n_by_s - Vec3f(0.5f, 0.25f, 0)), 1.0f);
    EXPECT_GT(std::abs(dot(n_by_s, s.vector({1, -1, 0}))), 1.0f);
}

TEST(Pcg32, StreamsDependOnKeysOnly) {
    Pcg32 a = Pcg32::stream(1, 7, 3), b = Pcg32::stream(1, 7, 3), c = Pcg32::stream(1, 7, 4);
    uint32_t x = a.next_u32();
    EXPECT_EQ(x, b.next_u32());
    EXPECT_NE(x, c.next_u32());
}
