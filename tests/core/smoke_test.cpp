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

TEST(Pcg32, StreamsDependOnKeysOnly) {
    Pcg32 a = Pcg32::stream(1, 7, 3), b = Pcg32::stream(1, 7, 3), c = Pcg32::stream(1, 7, 4);
    uint32_t x = a.next_u32();
    EXPECT_EQ(x, b.next_u32());
    EXPECT_NE(x, c.next_u32());
}
