// The connection of two subpath vertices against its closed form: between points on two facing
// diffuse planes, beta_q (a_q / pi) cos_q cos_p / d^2 (a_p / pi) beta_p, and zero behind a blocker.
#include "render_helpers.h"

#include "integrators/subpath.h"

using namespace neumann;
using namespace neumann::test;

namespace {

// A floor (albedo 0.5) facing a ceiling (albedo 0.8) one unit above; `blocked` adds a panel
// between them.
std::string facing_planes(bool blocked) {
    std::string blocker = blocked ? R"(,{"type": "quad", "material": "floor",
        "vertices": [[-1, 0.5, -1], [2, 0.5, -1], [2, 0.5, 2], [-1, 0.5, 2]]})" : "";
    return R"({
      "camera": {"position": [0.5, 0.5, -1.3], "look_at": [0.5, 0.5, 0], "fov": 40, "resolution": [8, 8]},
      "materials": {"floor": {"type": "diffuse", "albedo": 0.5}, "ceiling": {"type": "diffuse", "albedo": 0.8}},
      "shapes": [
        {"type": "quad", "material": "floor", "vertices": [[0, 0, 0], [1, 0, 0], [1, 0, 1], [0, 0, 1]]},
        {"type": "quad", "material": "ceiling", "vertices": [[0, 1, 0], [0, 1, 1], [1, 1, 1], [1, 1, 0]]})" +
           blocker + R"(
      ],
      "lights": [{"type": "point", "position": [0.5, 0.9, 0.5], "intensity": 1}]})";
}

PathVertex vertex_below(const Scene& scene, Vec3f from, Vec3f d, const Spectrum& beta) {
    SurfaceHit hit;
    Ray ray{from, d};
    EXPECT_TRUE(scene.intersect(ray, hit));
    return make_surface_vertex(scene, hit, d, beta);
}

}  // namespace

TEST(Subpath, ConnectionOfFacingDiffusePlanesIsTheClosedForm) {
    auto scene = scene_from_json(facing_planes(false));
    ASSERT_TRUE(scene);
    // A light vertex on the floor (reached going down) and a camera vertex on the ceiling.
    PathVertex qs = vertex_below(*scene, {0.3f, 0.9f, 0.4f}, {0, -1, 0}, Spectrum(2.0f));
    PathVertex pt = vertex_below(*scene, {0.7f, 0.1f, 0.6f}, {0, 1, 0}, Spectrum(3.0f));
    uint64_t rays = 0;
    Spectrum L = connect_vertices(*scene, qs, pt, rays);
    EXPECT_EQ(rays, 1u) << "one shadow ray";
    const double d2 = 0.4 * 0.4 + 1.0 + 0.2 * 0.2, cos_q = 1 / std::sqrt(d2), cos_p = cos_q;
    const double expected = 2 * (0.5 / pi) * cos_q * cos_p / d2 * (0.8 / pi) * 3;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(L[c], expected, 1e-5 * expected) << "channel " << c;
    // Symmetric in the geometry: swapping the roles gives the same value for these BSDFs.
    Spectrum L_swapped = connect_vertices(*scene, pt, qs, rays);
    EXPECT_NEAR(L_swapped[0], expected, 1e-5 * expected);
}

TEST(Subpath, BlockedConnectionIsZero) {
    auto scene = scene_from_json(facing_planes(true));
    ASSERT_TRUE(scene);
    PathVertex qs = vertex_below(*scene, {0.3f, 0.4f, 0.4f}, {0, -1, 0}, Spectrum(1.0f));
    PathVertex pt = vertex_below(*scene, {0.7f, 0.6f, 0.6f}, {0, 1, 0}, Spectrum(1.0f));
    uint64_t rays = 0;
    EXPECT_TRUE(connect_vertices(*scene, qs, pt, rays).is_black());
    EXPECT_EQ(rays, 1u);
}
