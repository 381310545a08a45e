// The connection of two subpath vertices against its closed form: between points on two facing
// diffuse planes, beta_q (a_q / pi) cos_q cos_p / d^2 (a_p / pi) beta_p, and zero behind a blocker.
#include "bdpt_helpers.h"

#include "integrators/subpath.h"
#include "samplers/pss_sampler.h"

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
    PathVertex qs = vertex_below(*scene.scene, {0.3f, 0.9f, 0.4f}, {0, -1, 0}, Spectrum(2.0f));
    PathVertex pt = vertex_below(*scene.scene, {0.7f, 0.1f, 0.6f}, {0, 1, 0}, Spectrum(3.0f));
    uint64_t rays = 0;
    Spectrum L = connect_vertices(*scene.scene, qs, pt, rays);
    EXPECT_EQ(rays, 1u) << "one shadow ray";
    const double d2 = 0.4 * 0.4 + 1.0 + 0.2 * 0.2, cos_q = 1 / std::sqrt(d2), cos_p = cos_q;
    const double expected = 2 * (0.5 / pi) * cos_q * cos_p / d2 * (0.8 / pi) * 3;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(L[c], expected, 1e-5 * expected) << "channel " << c;
    // Symmetric in the geometry: swapping the roles gives the same value for these BSDFs.
    Spectrum L_swapped = connect_vertices(*scene.scene, pt, qs, rays);
    EXPECT_NEAR(L_swapped[0], expected, 1e-5 * expected);
}

TEST(Subpath, BlockedConnectionIsZero) {
    auto scene = scene_from_json(facing_planes(true));
    ASSERT_TRUE(scene);
    PathVertex qs = vertex_below(*scene.scene, {0.3f, 0.4f, 0.4f}, {0, -1, 0}, Spectrum(1.0f));
    PathVertex pt = vertex_below(*scene.scene, {0.7f, 0.6f, 0.6f}, {0, 1, 0}, Spectrum(1.0f));
    uint64_t rays = 0;
    EXPECT_TRUE(connect_vertices(*scene.scene, qs, pt, rays).is_black());
    EXPECT_EQ(rays, 1u);
}

// ---- Primary-sample-space streams drive the same walks: replayed, a path comes back bit for bit;
// one number changed, it changes.

namespace {

bool same_vertices(const std::vector<PathVertex>& a, const std::vector<PathVertex>& b, int n) {
    for (int i = 0; i < n; ++i) {
        const PathVertex &u = a[size_t(i)], &v = b[size_t(i)];
        if (!(u.p == v.p) || u.pdf_fwd != v.pdf_fwd || u.pdf_rev != v.pdf_rev) return false;
        for (int c = 0; c < 3; ++c)
            if (u.beta[c] != v.beta[c]) return false;
    }
    return true;
}

}  // namespace

TEST(Subpath, PssLightSubpathReplaysExactlyAndChangesWhenMutated) {
    auto scene = scene_from_json(small_cornell("area"));
    ASSERT_TRUE(scene);
    int checked = 0;
    for (uint64_t seed = 1; seed <= 20; ++seed) {
        PssSampler pss(seed);
        std::vector<PathVertex> a(8), b(8), c(8);
        uint64_t rays = 0;
        const int na = generate_light_subpath(*scene.scene, pss, 8, a.data(), rays);
        if (na < 3) continue;
        const size_t used = pss.size();
        pss.start();
        const int nb = generate_light_subpath(*scene.scene, pss, 8, b.data(), rays);
        ASSERT_EQ(na, nb);
        EXPECT_EQ(pss.size(), used) << "a replay draws no new numbers";
        EXPECT_TRUE(same_vertices(a, b, na)) << "seed " << seed;
        // Number 3 is the first of the emitted direction (after the light choice and the point).
        pss.set(3, pss.value(3) < 0.5f ? pss.value(3) + 0.4f : pss.value(3) - 0.4f);
        pss.start();
        const int nc = generate_light_subpath(*scene.scene, pss, 8, c.data(), rays);
        EXPECT_TRUE(a[0].p == c[0].p) << "the light point does not depend on the direction";
        EXPECT_FALSE(same_vertices(a, c, std::min(na, nc))) << "seed " << seed << ": the mutation changed nothing";
        ++checked;
    }
    EXPECT_GT(checked, 10);
}

TEST(Subpath, BdptSampleFromPssStreamsReplaysExactly) {
    auto scene = scene_from_json(small_cornell("area"));
    ASSERT_TRUE(scene);
    auto bdpt_sample = [&](PssStreams& pss) {
        pss.start();
        SampleStreams streams{pss.camera, pss.light, pss.connection};
        std::vector<PathVertex> cam(7), lig(6);
        uint64_t rays = 0;
        const Vec2f film = streams.camera.get_2d();
        Ray ray = scene.scene->camera.generate_ray({film.x * 24, film.y * 24}, streams.camera.get_2d());
        const int nc = generate_camera_subpath(*scene.scene, ray, streams.camera, 7, cam.data(), rays);
        const int nl = generate_light_subpath(*scene.scene, streams.light, 6, lig.data(), rays);
        std::vector<float> out;
        for (int t = 1; t <= nc; ++t)
            for (int s = 0; s <= nl; ++s) {
                if ((s == 1 && t == 1) || s + t < 2) continue;
                Vec2f raster;
                float w = 0;
                Spectrum L = connect_bdpt(*scene.scene, std::span<const PathVertex>(lig.data(), size_t(nl)),
                                          std::span<const PathVertex>(cam.data(), size_t(nc)), s, t, streams.connection,
                                          raster, w, rays);
                out.push_back(L[0] * w);
            }
        return out;
    };
    int nonzero = 0;
    for (uint64_t seed = 1; seed <= 20; ++seed) {
        PssStreams pss(seed);
        std::vector<float> first = bdpt_sample(pss), again = bdpt_sample(pss);
        EXPECT_EQ(first, again) << "seed " << seed;
        for (float v : first) nonzero += v > 0;
    }
    EXPECT_GT(nonzero, 10) << "too few contributions to be a test";
}
