// Light tracing, BDPT and path tracing agree per 4x4 image block on a Cornell box with glossy and
// glass spheres (area, point and spot light) and on an open scene under an environment and a
// directional light (docs/TESTING.md). Each estimate's error bar comes from K = 16 independent runs
// (seeds), so it is valid for splatted estimators too. Light tracing is compared only on pixels it
// can see (no emitter, no delta surface, no sky at the first hit). Negative controls: a splat scale
// off by (1 + 1/width), an MIS weight whose light-side ratios lost their power and light paths
// without the shading-normal adjoint factor must be rejected.
#include "bdpt_helpers.h"

#include "integrators/path.h"

using namespace neumann;
using namespace neumann::test;

namespace {

constexpr int kRuns = 16, kBlocks = 4;

struct Case {
    std::string name;
    std::string json;
    int spp_path, spp_light, spp_bdpt;
    bool bdpt_splat_control;  // t = 1 carries enough weight here for a 4% splat error to show
};

std::vector<Case> cases() {
    return {{"cornell-area", small_cornell("area"), 64, 32, 16, true},
            {"cornell-point", small_cornell("point", true), 32, 32, 8, true},
            {"cornell-spot", small_cornell("spot", true), 32, 32, 8, false},
            // The light paths carry little of the environment scene: it takes 512 spp to bring the
            // light tracer's error bar well below the splat control's slip (see below).
            {"environment", env_scene(), 32, 512, 8, false}};
}

constexpr int kDepth = 5;

}  // namespace

TEST(Agreement, LightTracerMatchesPathTracerWhereItCanSee) {
    for (const Case& c : cases()) {
        auto scene = scene_from_json(c.json);
        ASSERT_TRUE(scene);
        auto mask = light_tracing_visible(*scene.scene);
        PathIntegrator path;
        LightTracerIntegrator light;
        BlockStats ref = block_stats(scene, path, c.spp_path, kDepth, kRuns, kBlocks, mask, 100);
        BlockStats lt = block_stats(scene, light, c.spp_light, kDepth, kRuns, kBlocks, mask, 200);
        Agreement g = compare(lt, ref);
        EXPECT_TRUE(agrees(g)) << c.name << ": " << describe(g);
        // The between-run estimate of the light tracer's standard error itself scatters by about
        // 20 % (heavy-tailed splats), so the noise bound leaves that room.
        EXPECT_LT(g.image_rel_se, 0.02) << c.name << ": too noisy to be a test";
        // Negative control: every splat scaled by (1 + 1/W), the classic normalisation slip, in
        // every scene. The test must have the power to see it: the slip is at least five standard
        // errors of the whole-image mean (a noisier run fails rather than skipping the control).
        const float slip = 1.0f / float(scene.scene->camera.width());
        EXPECT_LT(5 * g.image_rel_se, slip) << c.name << ": too noisy for the splat control";
        LightTracerIntegrator broken;
        broken.test_hooks.splat_scale = 1 + slip;
        Agreement gb = compare(block_stats(scene, broken, c.spp_light, kDepth, kRuns, kBlocks, mask, 200), ref);
        EXPECT_FALSE(agrees(gb)) << c.name << " (splat x(1+1/W) must be rejected): " << describe(gb);
    }
}

TEST(Agreement, BdptMatchesPathTracerEverywhere) {
    for (const Case& c : cases()) {
        auto scene = scene_from_json(c.json);
        ASSERT_TRUE(scene);
        std::vector<bool> all(size_t(scene.scene->camera.width() * scene.scene->camera.height()), true);
        PathIntegrator path;
        BdptIntegrator bdpt;
        BlockStats ref = block_stats(scene, path, c.spp_path, kDepth, kRuns, kBlocks, all, 300);
        BlockStats bd = block_stats(scene, bdpt, c.spp_bdpt, kDepth, kRuns, kBlocks, all, 400);
        Agreement g = compare(bd, ref);
        EXPECT_TRUE(agrees(g)) << c.name << ": " << describe(g);
        EXPECT_LT(g.image_rel_se, 0.015) << c.name << ": too noisy to be a test";
        BdptIntegrator broken;
        broken.test_hooks.light_side_mis_power = 1;  // power dropped on one half of the ratio walk
        Agreement gb = compare(block_stats(scene, broken, c.spp_bdpt, kDepth, kRuns, kBlocks, all, 400), ref);
        EXPECT_FALSE(agrees(gb)) << c.name << " (MIS power dropped on the light side must be rejected): " << describe(gb);
        if (!c.bdpt_splat_control) continue;
        BdptIntegrator broken_splat;
        broken_splat.test_hooks.splat_scale = 1 + 1.0f / float(scene.scene->camera.width());
        Agreement gs = compare(block_stats(scene, broken_splat, c.spp_bdpt, kDepth, kRuns, kBlocks, all, 400), ref);
        EXPECT_FALSE(agrees(gs)) << c.name << " (splat x(1+1/W) must be rejected): " << describe(gs);
    }
}

TEST(Agreement, LightTracerAndBdptAgreeOnPointLightCausticsPathTracingCannotSee) {
    // A point light's caustic through smooth glass: no path-tracing strategy samples it (a delta
    // light seen through a delta BSDF), but light tracing and BDPT both do.
    auto scene = scene_from_json(small_cornell("point", false));
    ASSERT_TRUE(scene);
    auto mask = light_tracing_visible(*scene.scene);
    LightTracerIntegrator light;
    BdptIntegrator bdpt;
    BlockStats lt = block_stats(scene, light, 32, kDepth, kRuns, kBlocks, mask, 500);
    BlockStats bd = block_stats(scene, bdpt, 8, kDepth, kRuns, kBlocks, mask, 600);
    Agreement g = compare(bd, lt);
    EXPECT_TRUE(agrees(g)) << describe(g);
    // Small error bars per block as well as for the image: the caustic covers only a few blocks.
    EXPECT_LT(g.image_rel_se, 0.01) << "too noisy to be a test: " << describe(g);
    EXPECT_LT(g.max_rel_se, 0.05) << "too noisy to be a test: " << describe(g);
    // The caustic is really there: path tracing misses it and is rejected by the same test.
    PathIntegrator path;
    Agreement gp = compare(block_stats(scene, path, 32, kDepth, kRuns, kBlocks, mask, 700), lt);
    EXPECT_FALSE(agrees(gp)) << "path tracing should miss the caustic: " << describe(gp);
}

TEST(Agreement, LightTracerMatchesPathTracerOnInterpolatedNormals) {
    // The coarsest teapot (one quad per Bezier patch) has shading normals far from its geometric
    // ones: light paths need the adjoint correction in importance mode (docs/bdpt.md eq. 19). The
    // correction is unbounded where a facet is edge-on to the light but its shading normal is not,
    // so the light tracer's error bar has a heavy tail (0.8-2.5 % of the image over 23 seeds at
    // 48 spp), hence the loose noise bound; the control is rejected at block |z| 24-30 (64 spp).
    // At 3 subdivisions the facets are fine enough that a missing correction hid in the noise.
    auto scene = scene_from_json(R"({
      "camera": {"position": [0, 2.5, 5], "look_at": [0, 0.7, 0], "fov": 35, "resolution": [24, 24]},
      "sampler": {"type": "independent"},
      "materials": {"floor": {"type": "diffuse", "albedo": 0.5}, "tea": {"type": "diffuse", "albedo": 0.8}},
      "shapes": [{"type": "quad", "material": "floor", "vertices": [[-4, 0, -4], [-4, 0, 4], [4, 0, 4], [4, 0, -4]]},
                 {"type": "teapot", "subdivisions": 1, "material": "tea", "transform": {"scale": 0.5}}],
      "lights": [{"type": "point", "position": [1.5, 3, 2], "intensity": 8}]})");
    ASSERT_TRUE(scene);
    auto mask = light_tracing_visible(*scene.scene);
    PathIntegrator path;
    LightTracerIntegrator light;
    const int spp = 64;
    BlockStats ref = block_stats(scene, path, spp, 3, kRuns, kBlocks, mask, 900);
    Agreement g = compare(block_stats(scene, light, spp, 3, kRuns, kBlocks, mask, 800), ref);
    EXPECT_TRUE(agrees(g)) << describe(g);
    EXPECT_LT(g.image_rel_se, 0.03) << "too noisy to be a test: " << describe(g);
    // Negative control: light paths without the adjoint factor (their BSDF values and sampled
    // weights as in radiance mode) are rejected.
    LightTracerIntegrator broken;
    broken.test_hooks.drop_shading_normal_correction = true;
    Agreement gb = compare(block_stats(scene, broken, spp, 3, kRuns, kBlocks, mask, 800), ref);
    EXPECT_FALSE(agrees(gb)) << "light paths without the shading-normal correction must be rejected: " << describe(gb);
}

// The two forms of BDPT's weights, the recursive partial sums (the default, through VCM's
// connections) and the full-path walk over every vertex's densities: the same estimator, so the
// same image within error bars, block by block, with area, point and spot lights and glass.
TEST(BdptWeights, RecursiveAndFullPathFormsAgree) {
    for (const std::string light : {"area", "point", "spot"}) {
        auto scene = test::scene_from_json(test::small_cornell(light, false, 16));
        ASSERT_TRUE(scene);
        const int w = scene.scene->camera.width(), h = scene.scene->camera.height();
        const std::vector<bool> all(size_t(w * h), true);
        BdptIntegrator full;  // full-path weights
        auto recursive = make_integrator("bdpt");
        const test::BlockStats a = test::block_stats(scene, full, 64, 5, 8, 4, all, 810);
        const test::BlockStats b = test::block_stats(scene, *recursive, 64, 5, 8, 4, all, 820);
        const test::Agreement g = test::compare(b, a);
        EXPECT_TRUE(test::agrees(g)) << light << ": " << test::describe(g);
        EXPECT_LT(g.image_rel_se, 0.02) << light << ": too noisy to be a test";
    }
}
