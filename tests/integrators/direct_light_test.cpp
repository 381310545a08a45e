// Next-event estimation against its closed form: a point light above a diffuse floor sends
// beta (a / pi) cos I / d^2 (a delta light: weight 1, no density to divide by), none when blocked.
#include "render_helpers.h"

#include "integrators/direct_light.h"

using namespace neumann;
using namespace neumann::test;

namespace {

std::string lit_floor(bool blocked) {
    std::string blocker = blocked ? R"(,{"type": "quad", "material": "floor",
        "vertices": [[-1, 0.5, -1], [2, 0.5, -1], [2, 0.5, 2], [-1, 0.5, 2]]})" : "";
    return R"({
      "camera": {"position": [0.5, 0.5, -1.3], "look_at": [0.5, 0.5, 0], "fov": 40, "resolution": [8, 8]},
      "materials": {"floor": {"type": "diffuse", "albedo": 0.5}},
      "shapes": [{"type": "quad", "material": "floor", "vertices": [[0, 0, 0], [1, 0, 0], [1, 0, 1], [0, 0, 1]]})" +
           blocker + R"(],
      "lights": [{"type": "point", "position": [0.5, 0.9, 0.5], "intensity": 2}]})";
}

Spectrum direct_at_floor(const Scene& scene, Vec3f from, uint64_t& rays) {
    Ray ray{from, {0, -1, 0}};
    SurfaceHit hit;
    EXPECT_TRUE(scene.intersect(ray, hit));
    SurfaceBsdf bsdf(scene, hit);
    Spectrum L(0.0f);
    add_direct_light(scene, hit, bsdf, -ray.d, Spectrum(3.0f), 0.3f, {0.6f, 0.2f}, L, rays);
    return L;
}

}  // namespace

TEST(DirectLight, PointLightOverDiffuseFloorIsTheClosedForm) {
    auto scene = scene_from_json(lit_floor(false));
    ASSERT_TRUE(scene);
    uint64_t rays = 0;
    Spectrum L = direct_at_floor(*scene.scene, {0.3f, 0.2f, 0.4f}, rays);
    EXPECT_EQ(rays, 1u) << "one shadow ray";
    const double d2 = 0.2 * 0.2 + 0.9 * 0.9 + 0.1 * 0.1, cos_theta = 0.9 / std::sqrt(d2);
    const double expected = 3 * (0.5 / pi) * cos_theta * 2 / d2;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(L[c], expected, 1e-5 * expected) << "channel " << c;
}

TEST(DirectLight, HiddenLightAddsNothing) {
    auto scene = scene_from_json(lit_floor(true));
    ASSERT_TRUE(scene);
    uint64_t rays = 0;
    EXPECT_TRUE(direct_at_floor(*scene.scene, {0.3f, 0.2f, 0.4f}, rays).is_black());
    EXPECT_EQ(rays, 1u);
}
