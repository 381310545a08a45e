// Any-hit traversal enters the child on the far side of a node's split first (bvh8_far_side_last):
// a shadow ray leaves the surface it starts on through the boxes around that surface, and what can
// block it lies farther along. Checked on a scene and its mirror image, so that the lane order of
// the children (fixed by the build) favours one of the two rays and not the other.
#include <gtest/gtest.h>

#include "accel/bvh_wide.h"
#include "accel/cpu_features.h"
#include "test_meshes.h"

namespace neumann {
namespace {

using test::Mesh;

/// A comb of 512 teeth across the x axis (triangles in the planes x = const for x in [-1, 1],
/// each beside the axis but with a box around it) and a wall of two triangles across the axis at
/// x = wall_x.
Mesh comb_and_wall(float wall_x) {
    Mesh m{"comb+wall"};
    for (int k = 0; k < 512; ++k) {
        const float x = -1 + (float(k) + 0.5f) / 256;
        const uint32_t i = uint32_t(m.positions.size());
        m.positions.insert(m.positions.end(), {Vec3f{x, -1, 1}, Vec3f{x, 1, 1}, Vec3f{x, 1, -0.5f}});
        m.indices.insert(m.indices.end(), {i, i + 1, i + 2});
    }
    const uint32_t i = uint32_t(m.positions.size());
    m.positions.insert(m.positions.end(), {Vec3f{wall_x, -2, -2}, Vec3f{wall_x, 2, -2}, Vec3f{wall_x, 2, 2}, Vec3f{wall_x, -2, 2}});
    m.indices.insert(m.indices.end(), {i, i + 1, i + 2, i, i + 2, i + 3});
    return m;
}

/// Triangle tests of one any-hit query: a ray along the axis, from the comb's middle to a point
/// past the wall, through the boxes of half the teeth.
uint64_t triangles_tested(float wall_x, const char* simd) {
    setenv("NEU_ACCEL_SIMD", simd, 1);
    const Mesh m = comb_and_wall(wall_x);
    auto accel = build_accel(AccelKind::Bvh, m.input());
    unsetenv("NEU_ACCEL_SIMD");
    const float dir = wall_x > 0 ? 1.0f : -1.0f;
    const Ray ray{{0, 0, 0}, {dir, 0, 0}, 0.0f, 2 * std::abs(wall_x)};
    TraversalCounts counts;
    EXPECT_TRUE(accel->occluded_counted(ray, counts)) << "the wall blocks the ray";
    EXPECT_TRUE(accel->occluded(ray));
    return counts.triangles;
}

TEST(AnyHitOrder, FarSideBitsFollowTheDirection) {
    // Bit 2a: the split's second child lies above the first along axis a; bit 2a + 1: below.
    EXPECT_EQ(detail::bvh8_far_side_last({1, 0, 0}), 0b000001u);
    EXPECT_EQ(detail::bvh8_far_side_last({-1, 0, 0}), 0b000010u);
    EXPECT_EQ(detail::bvh8_far_side_last({0, 2, -3}), 0b100100u);
    EXPECT_EQ(detail::bvh8_far_side_last({0, 0, 0}), 0u);
}

TEST(AnyHitOrder, TheBlockerOnTheFarSideIsTestedFirstWhicheverWayTheRayRuns) {
    for (const char* simd : {"scalar", "avx2", "avx512"}) {
        const std::string s = simd;
        const detail::SimdLevel level = s == "scalar" ? detail::SimdLevel::Scalar
                                        : s == "avx2" ? detail::SimdLevel::Avx2 : detail::SimdLevel::Avx512;
        if (detail::cpu_simd_level() < level) continue;
        // The wall's two triangles alone. Entering the comb first tests the teeth along the ray
        // as well.
        EXPECT_EQ(triangles_tested(10, simd), 2u) << simd << ", the ray going +x";
        EXPECT_EQ(triangles_tested(-10, simd), 2u) << simd << ", the ray going -x";
    }
}

}  // namespace
}  // namespace neumann
