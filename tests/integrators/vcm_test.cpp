// Vertex connection and merging and bidirectional photon mapping against closed forms and BDPT.
// The closed sphere of photon_test.cpp: every pixel sees Le (1 - rho^(n+1)) / (1 - rho) at max
// depth n, and a merge ball centred on the wall cuts exactly pi r^2 of it, so merging is unbiased
// there at every radius and the MIS weights of all techniques must sum to one for the sum to hold.
#include <gtest/gtest.h>

#include <cmath>

#include "bdpt_helpers.h"
#include "integrators/bdpt.h"
#include "integrators/vcm/vcm.h"
#include "render_helpers.h"

namespace neumann {
namespace {

using test::Estimate;
using test::image_estimate;
using test::params_of;

constexpr float kLe = 0.5f, kRho = 0.6f;
double series(int n) { return kLe * (1 - std::pow(double(kRho), n + 1)) / (1 - kRho); }

// Twelve runs and four standard errors: Student's t with 11 degrees of freedom exceeds 4 with
// probability 0.002, so the dozen comparisons below fail by chance with a probability near 2 %.
// One light path per pixel and iteration: 40 x 40 pixels give enough of them.
constexpr int kRuns = 12, kSpp = 32;

LoadedScene closed_sphere() {
    LoadedScene scene = test::scene_from_json(test::closed_emitting_sphere_json(kLe, kRho));
    CameraDesc d = scene.scene->camera.desc();
    d.width = d.height = 40;
    scene.scene->camera = Camera(d);
    return scene;
}

void expect_series(const Estimate& e, double expected, const std::string& what) {
    EXPECT_LE(std::abs(e.mean - expected), 4 * e.se + 1e-6 * expected) << what << ": mean " << e.mean << " expected " << expected << " se " << e.se;
    EXPECT_LE(e.se, 0.005 * expected) << what << ": too noisy to be a test (se " << e.se << ")";
}

TEST(VcmClosedSphere, EveryModeAndRadiusGivesTheSeries) {
    auto scene = closed_sphere();
    ASSERT_TRUE(scene);
    // Up to a tenth of the sphere's radius. Farther out the merged light vertex and the camera
    // vertex are visibly different points on the curved wall, and the merging weights, which take
    // them for one, no longer sum to one with the others: 0.5 % too bright at 0.3 (docs/vcm.md).
    for (float radius : {0.01f, 0.03f, 0.1f}) {
        for (const std::string name : {"vcm", "bpm"}) {
            auto integ = make_integrator(name, params_of(name, {{"radius", radius}}));
            const Estimate e = image_estimate(scene, *integ, kSpp, 5, kRuns, 600);
            expect_series(e, series(5), name + " radius " + std::to_string(radius));
        }
    }
    // Connections only: BDPT's estimator with Georgiev's recursive weights.
    auto vc = make_integrator("vcm", params_of("vcm", {{"merging", false}}));
    expect_series(image_estimate(scene, *vc, kSpp, 5, kRuns, 610), series(5), "vcm without merging");
}

TEST(VcmClosedSphere, MaxDepthCountsScatteringEvents) {
    auto scene = closed_sphere();
    ASSERT_TRUE(scene);
    for (int n : {0, 1, 2}) {
        for (const std::string name : {"vcm", "bpm"}) {
            auto integ = make_integrator(name, params_of(name, {{"radius", 0.1f}}));
            const Estimate e = image_estimate(scene, *integ, kSpp, n, kRuns, 620);
            expect_series(e, series(n), name + " depth " + std::to_string(n));
            if (n > 0) {
                EXPECT_GT(std::abs(e.mean - series(n + 1)), 6 * e.se) << name << " depth " << n;
            }
        }
    }
}

TEST(VcmClosedSphere, BrokenWeightsAndNormalisationAreRejected) {
    auto scene = closed_sphere();
    ASSERT_TRUE(scene);
    const ParamSet p = params_of("vcm", {{"radius", 0.1f}});
    VcmIntegrator scaled(p, false);
    scaled.test_hooks.merge_scale = 1.25f;  // merged light counted a quarter too strong
    VcmIntegrator weights(p, false);
    weights.test_hooks.drop_vm_in_dvc = true;  // the merging term missing from one partial weight
    for (VcmIntegrator* broken : {&scaled, &weights}) {
        const Estimate e = image_estimate(scene, *broken, kSpp, 5, kRuns, 630);
        EXPECT_GT(std::abs(e.mean - series(5)), 5 * e.se) << "a broken estimator must be seen: mean " << e.mean;
    }
}

TEST(VcmCornell, AgreesWithBdptEverywhere) {
    // The box with a glossy and a glass sphere: merging, connections and their weights in every
    // region (behind glass, on the glossy sphere, in its caustic), against BDPT block by block. The
    // radius is that of a fine render (the default, two pixels wide, is a fifth of the box here).
    auto scene = test::scene_from_json(test::small_cornell("area", false, 20));
    ASSERT_TRUE(scene);
    const int w = scene.scene->camera.width(), h = scene.scene->camera.height();
    const std::vector<bool> all(size_t(w * h), true);
    constexpr int depth = 5, runs = 8, blocks = 4;
    BdptIntegrator bdpt;
    const test::BlockStats ref = test::block_stats(scene, bdpt, 64, depth, runs, blocks, all, 640);
    for (const auto& [name, values] : std::vector<std::pair<std::string, std::vector<std::pair<std::string, ParamValue>>>>{
             {"vcm", {{"radius", 0.02f}}}, {"bpm", {{"radius", 0.02f}}}, {"vcm", {{"merging", false}}}}) {
        auto integ = make_integrator(name, params_of(name, values));
        const test::BlockStats st = test::block_stats(scene, *integ, 64, depth, runs, blocks, all, 650);
        const test::Agreement g = test::compare(st, ref);
        const std::string what = name + (values.size() == 1 && values[0].first == "merging" ? " without merging" : "");
        EXPECT_TRUE(test::agrees(g)) << what << ": " << test::describe(g);
        EXPECT_LT(g.image_rel_se, 0.02) << what << ": too noisy to be a test";
    }
}

}  // namespace
}  // namespace neumann

namespace neumann {
namespace {

TEST(VcmAndSppm, EveryLightTypeAgreesWithBdpt) {
    // Point and spot lights (delta positions), a directional light (delta direction) and a constant
    // environment (an infinite light with a density): light paths start from each, and the
    // weights' light densities differ for each. Pixels that see glass first are left out: through it
    // a caustic of a delta light is an L S D S E path, which merging finds and BDPT cannot.
    for (const auto& [what, json] : std::vector<std::pair<std::string, std::string>>{
             {"point", test::small_cornell("point", false, 16)},
             {"spot", test::small_cornell("spot", false, 16)},
             {"environment and directional", test::env_scene(16)}}) {
        auto scene = test::scene_from_json(json);
        ASSERT_TRUE(scene);
        const std::vector<bool> mask = test::light_tracing_visible(*scene.scene);
        constexpr int depth = 4, runs = 8, blocks = 2;
        BdptIntegrator bdpt;
        const test::BlockStats ref = test::block_stats(scene, bdpt, 64, depth, runs, blocks, mask, 700);
        for (const std::string name : {"vcm", "sppm"}) {
            auto integ = make_integrator(name, params_of(name, {{"radius", 0.02f}}));
            const test::BlockStats st = test::block_stats(scene, *integ, 64, depth, runs, blocks, mask, 710);
            const test::Agreement g = test::compare(st, ref);
            EXPECT_TRUE(test::agrees(g)) << name << ", " << what << ": " << test::describe(g);
        }
    }
}

}  // namespace
}  // namespace neumann

namespace neumann {
namespace {

TEST(VcmTechniques, ConnectionsAndMergingSumToTheImage) {
    // write_techniques' two images: each MIS-weighted part of what every pixel got, so that they
    // sum to the image; merging off leaves the merging image black.
    auto scene = test::scene_from_json(test::small_cornell("area", false, 16));
    ASSERT_TRUE(scene);
    RenderOptions opt = test::options_for(scene);
    opt.spp = 4;
    opt.max_depth = 5;
    auto total = [](const Image& im) {
        double s = 0;
        for (const Spectrum& p : im.pixels) s += p.average();
        return s;
    };
    for (const auto& [name, merging] : std::vector<std::pair<std::string, bool>>{{"vcm", true}, {"vcm", false}, {"bpm", true}}) {
        std::vector<std::pair<std::string, ParamValue>> values = {{"radius", 0.02f}};
        if (name == "vcm") values.push_back({"merging", merging});
        VcmIntegrator integ(params_of(name, values), name == "bpm");
        Image connections, merged;
        const RenderResult r = integ.render_with_techniques(*scene.scene, opt, connections, merged);
        ASSERT_EQ(connections.pixels.size(), r.image.pixels.size());
        for (size_t i = 0; i < r.image.pixels.size(); ++i)
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(connections.pixels[i][c] + merged.pixels[i][c], r.image.pixels[i][c],
                            1e-4f * (1 + r.image.pixels[i][c]))
                    << name << " pixel " << i;
        const std::string what = name + (merging ? "" : " without merging");
        // bpm's connections image holds the emitters seen directly or through delta bounces only.
        EXPECT_GT(total(connections), 0.2 * total(r.image)) << what;
        if (!merging) {
            EXPECT_EQ(total(merged), 0) << what;
        } else {
            EXPECT_GT(total(merged), 0) << what;
        }
    }
}

}  // namespace
}  // namespace neumann

namespace neumann {
namespace {

TEST(VcmThinLens, AgreesWithBdptThroughALens) {
    // A thin-lens camera (depth of field): light tracing must land lens points on the film, and
    // the camera's densities enter every weight. vcm and bpm against full-path BDPT, block by block.
    std::string json = test::small_cornell("area", false, 16);
    const std::string camera = R"("camera": {)";
    json.replace(json.find(camera), camera.size(), R"("camera": {"type": "thinlens", "aperture": 0.05, "focus_distance": 1.6, )");
    auto scene = test::scene_from_json(json);
    ASSERT_TRUE(scene);
    const int w = scene.scene->camera.width(), h = scene.scene->camera.height();
    const std::vector<bool> all(size_t(w * h), true);
    BdptIntegrator bdpt;  // full-path weights
    const test::BlockStats ref = test::block_stats(scene, bdpt, 64, 5, 8, 4, all, 830);
    for (const std::string name : {"vcm", "bpm"}) {
        auto integ = make_integrator(name, params_of(name, {{"radius", 0.02f}}));
        const test::Agreement g = test::compare(test::block_stats(scene, *integ, 64, 5, 8, 4, all, 840), ref);
        EXPECT_TRUE(test::agrees(g)) << name << ": " << test::describe(g);
        EXPECT_LT(g.image_rel_se, 0.03) << name << ": too noisy to be a test";
    }
}

}  // namespace
}  // namespace neumann
