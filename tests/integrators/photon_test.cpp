// Photon density estimation (photon, ppm, sppm) against closed forms and against BDPT.
//
// Inside a closed sphere whose wall emits Le on both sides and reflects rho, every pixel sees
// Le (1 - rho^(n+1)) / (1 - rho) at max depth n. A ball of radius r centred on the sphere's surface
// cuts from it a cap of area exactly pi r^2 (and the part within distance d < r has area pi d^2), so
// the photons a density estimate finds there are exactly as many as on a plane: every radius and
// every radial kernel gives the closed form without bias. A wrong 1/(pi r^2), photon count or power
// normalisation moves the result (the controls below).
#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "bdpt_helpers.h"
#include "integrators/bdpt.h"
#include "integrators/params.h"
#include "integrators/photon/photon.h"
#include "integrators/photon/photon_mapping.h"
#include "integrators/photon/sppm.h"
#include "integrators/registry.h"
#include "render_helpers.h"

namespace neumann {
namespace {

using test::Estimate;
using test::image_estimate;
using test::params_of;

constexpr float kLe = 0.5f, kRho = 0.6f;

double series(int n) { return kLe * (1 - std::pow(double(kRho), n + 1)) / (1 - kRho); }

struct SphereCase {
    std::string integrator;
    std::vector<std::pair<std::string, ParamValue>> params;
};

std::vector<SphereCase> sphere_cases(float radius) {
    return {{"sppm", {{"photons", 10000}, {"radius", radius}}},
            {"ppm", {{"photons", 10000}, {"radius", radius}}},
            {"photon", {{"photons", 80000}, {"radius", radius}, {"lookup", std::string("radius")}, {"gather_rays", 0}}}};
}

// --spp: iterations of ppm and sppm (8 x 10000 light paths), camera samples of photon (one map of
// 80000 light paths, read 8 times per pixel). Twelve runs and a limit of 4 standard errors: the
// twenty comparisons below then fail by chance with a probability of about 4 % together (Student's
// t with 11 degrees of freedom exceeds 4 with probability 0.002); the seeds are fixed, so this is
// the chance that a change which only reshuffles the random numbers trips them.
constexpr int kSphereSpp = 8, kSphereRuns = 12;

void expect_series(const Estimate& e, double expected, const std::string& what) {
    EXPECT_LE(std::abs(e.mean - expected), 4 * e.se + 1e-6 * expected) << what << ": mean " << e.mean << " expected " << expected << " se " << e.se;
    EXPECT_LE(e.se, 0.006 * expected) << what << ": too noisy to be a test (se " << e.se << ")";
}

TEST(PhotonClosedSphere, EveryRadiusGivesTheSeries) {
    auto scene = test::scene_from_json(test::closed_emitting_sphere_json(kLe, kRho));
    ASSERT_TRUE(scene);
    for (float radius : {0.01f, 0.1f, 0.3f})
        for (const SphereCase& c : sphere_cases(radius)) {
            auto integ = make_integrator(c.integrator, params_of(c.integrator, c.params));
            const Estimate e = image_estimate(scene, *integ, kSphereSpp, 5, kSphereRuns, 300);
            expect_series(e, series(5), c.integrator + " radius " + std::to_string(radius));
        }
}

TEST(PhotonClosedSphere, MaxDepthCountsScatteringEvents) {
    auto scene = test::scene_from_json(test::closed_emitting_sphere_json(kLe, kRho));
    ASSERT_TRUE(scene);
    for (int n : {0, 1, 2}) {
        for (const SphereCase& c : sphere_cases(0.1f)) {
            auto integ = make_integrator(c.integrator, params_of(c.integrator, c.params));
            const Estimate e = image_estimate(scene, *integ, kSphereSpp, n, kSphereRuns, 310);
            expect_series(e, series(n), c.integrator + " depth " + std::to_string(n));
            // The next term is far outside the error bars: a path one bounce too long or short fails.
            if (n > 0) {
                EXPECT_GT(std::abs(e.mean - series(n + 1)), 6 * e.se) << c.integrator << " depth " << n;
            }
        }
    }
}

TEST(PhotonClosedSphere, EveryKernelGivesTheSeries) {
    auto scene = test::scene_from_json(test::closed_emitting_sphere_json(kLe, kRho));
    ASSERT_TRUE(scene);
    for (const std::string kernel : {"cone", "epanechnikov"}) {
        auto integ = make_integrator("photon", params_of("photon", {{"photons", 80000}, {"radius", 0.2f},
                                                                      {"lookup", std::string("radius")},
                                                                      {"gather_rays", 0}, {"kernel", kernel}}));
        const Estimate e = image_estimate(scene, *integ, kSphereSpp, 5, kSphereRuns, 320);
        expect_series(e, series(5), "photon kernel " + kernel);
    }
}

TEST(PhotonClosedSphere, WrongNormalisationsAreRejected) {
    auto scene = test::scene_from_json(test::closed_emitting_sphere_json(kLe, kRho));
    ASSERT_TRUE(scene);
    const ParamSet p = params_of("sppm", {{"photons", 10000}, {"radius", 0.1f}});
    SppmIntegrator area(p, false);
    area.test_hooks.area_exponent = 1;  // 1 / (pi r) for 1 / (pi r^2)
    SppmIntegrator count(p, false);
    count.test_hooks.photon_count_scale = 1.25;  // a quarter too many light paths counted
    for (SppmIntegrator* broken : {&area, &count}) {
        const Estimate e = image_estimate(scene, *broken, kSphereSpp, 5, kSphereRuns, 330);
        EXPECT_GT(std::abs(e.mean - series(5)), 5 * e.se) << "a broken normalisation must be seen: mean " << e.mean;
    }
}

// ---------------------------------------------------------------- the Cornell box against BDPT

TEST(PhotonCornell, ProgressiveMethodsAgreeWithBdpt) {
    auto scene = test::scene_from_json(test::small_cornell("area", false, 20));
    ASSERT_TRUE(scene);
    const int w = scene.scene->camera.width(), h = scene.scene->camera.height();
    (void)w, (void)h;
    // Pixels that see a diffuse or glossy surface first: PPM's one fixed hit point per pixel makes
    // pixels on an emitter's edge or behind glass (reflected or refracted, fixed for all iterations)
    // a coin toss per run, which would bury the rest in noise.
    const std::vector<bool> mask = test::light_tracing_visible(*scene.scene);
    constexpr int depth = 5, runs = 6, blocks = 4;
    BdptIntegrator bdpt;
    const test::BlockStats ref = test::block_stats(scene, bdpt, 64, depth, runs, blocks, mask, 400);
    for (const std::string name : {"sppm", "ppm"}) {
        auto integ = make_integrator(name, params_of(name, {{"photons", 20000}}));
        const test::BlockStats st = test::block_stats(scene, *integ, 48, depth, runs, blocks, mask, 410);
        const test::Agreement g = test::compare(st, ref);
        EXPECT_TRUE(test::agrees(g)) << name << ": " << test::describe(g);
        EXPECT_LT(g.image_rel_se, 0.02) << name << ": too noisy to be a test";
    }
}

/// Mean squared error of the means of 4 x 4 blocks of the pixels of mask, relative to the
/// reference's.
double block_rel_mse(const Image& a, const Image& ref, const std::vector<bool>& mask) {
    constexpr int blocks = 4;
    double sa[blocks * blocks] = {}, sr[blocks * blocks] = {};
    int n[blocks * blocks] = {};
    for (int y = 0; y < ref.height; ++y)
        for (int x = 0; x < ref.width; ++x) {
            const size_t i = size_t(y) * size_t(ref.width) + size_t(x);
            if (!mask[i]) continue;
            const int b = (y * blocks / ref.height) * blocks + x * blocks / ref.width;
            sa[b] += a.pixels[i].average();
            sr[b] += ref.pixels[i].average();
            ++n[b];
        }
    double sum = 0;
    int used = 0;
    for (int b = 0; b < blocks * blocks; ++b) {
        if (n[b] == 0) continue;
        const double r = sr[b] / n[b], d = sa[b] / n[b] - r;
        sum += d * d / (r * r);
        ++used;
    }
    return sum / std::max(used, 1);
}

/// Pixels whose nine test rays all reach the same diffuse, non-emitting material: the radiance
/// changes little across them, so that one point stands for the whole pixel.
std::vector<bool> uniform_pixels(const Scene& scene) {
    const int w = scene.camera.width(), h = scene.camera.height();
    std::vector<bool> mask(size_t(w) * size_t(h), true);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            int material = -1;
            for (float oy : {0.02f, 0.5f, 0.98f})
                for (float ox : {0.02f, 0.5f, 0.98f}) {
                    const Ray r = scene.camera.generate_ray({float(x) + ox, float(y) + oy}, {0.5f, 0.5f});
                    SurfaceHit hit;
                    const bool ok = scene.intersect(r, hit) && hit.light < 0 && std::holds_alternative<Lambert>(scene.bsdf_at(hit)) &&
                                    (material < 0 || int(hit.material) == material);
                    if (!ok) mask[size_t(y) * size_t(w) + size_t(x)] = false;
                    else material = int(hit.material);
                }
        }
    return mask;
}

/// The small Cornell box without its spheres: nothing casts a shadow, so the radiance is smooth.
std::string empty_cornell(int res) {
    std::string json = test::small_cornell("area", false, res);
    for (const char* sphere : {R"(        {"type": "sphere", "center": [0.3, 0.2, 0.6], "radius": 0.2, "material": "glossy"},)",
                               R"(        {"type": "sphere", "center": [0.72, 0.18, 0.35], "radius": 0.17, "material": "glass"})"}) {
        const size_t at = json.find(sphere);
        EXPECT_NE(at, std::string::npos) << "small_cornell changed";
        if (at != std::string::npos) json.erase(at, std::string(sphere).size());
    }
    return std::regex_replace(json, std::regex(R"(,\s*,)"), ",");  // the commas around what was removed
}

void expect_error_falls(const LoadedScene& scene, const std::vector<bool>& mask, const std::string& name) {
    // Both bias (the radius) and noise fall with the iterations: with alpha = 2/3 the mean squared
    // error falls like N^(-2/3), by 2.5 from N to 4N; at least 1.6 is asked. The reference is a long
    // BDPT render, whose own error is far below the photon images'.
    RenderOptions opt = test::options_for(scene);
    opt.max_depth = 5;
    opt.seed = stat::test_seed(500);
    opt.spp = 1024;
    const Image ref = BdptIntegrator().render(*scene.scene, opt).image;
    auto integ = make_integrator(name, params_of(name, {{"photons", 20000}}));
    double mse[2];
    for (int k = 0; k < 2; ++k) {
        opt.spp = k == 0 ? 8 : 32;
        opt.seed = stat::test_seed(510);
        mse[k] = block_rel_mse(integ->render(*scene.scene, opt).image, ref, mask);
    }
    EXPECT_GE(mse[0] / mse[1], 1.6) << name << ": relative MSE " << mse[0] << " at 8 iterations, " << mse[1] << " at 32";
}

TEST(PhotonCornell, SppmErrorFallsWithIterations) {
    auto scene = test::scene_from_json(test::small_cornell("area", false, 20));
    ASSERT_TRUE(scene);
    expect_error_falls(scene, test::light_tracing_visible(*scene.scene), "sppm");
}

TEST(PhotonCornell, PpmErrorFallsWithIterations) {
    // PPM estimates the radiance at one fixed point per pixel, whose difference from the pixel's
    // mean never goes away: its convergence shows where the radiance hardly changes across a pixel
    // (diffuse walls without shadows, pixels that see one wall only).
    auto scene = test::scene_from_json(empty_cornell(24));
    ASSERT_TRUE(scene);
    expect_error_falls(scene, uniform_pixels(*scene.scene), "ppm");
}

TEST(PhotonCornell, PhotonMappingBiasShrinksWithThePhotonCount) {
    // Final gathering with k-nearest estimates (the defaults) on the box with its spheres: biased,
    // but the error against BDPT falls as the photons grow sixteenfold (the k nearest come closer).
    auto scene = test::scene_from_json(test::small_cornell("area", false, 20));
    ASSERT_TRUE(scene);
    const std::vector<bool> mask = test::light_tracing_visible(*scene.scene);
    RenderOptions opt = test::options_for(scene);
    opt.max_depth = 5;
    opt.seed = stat::test_seed(520);
    opt.spp = 1024;
    const Image ref = BdptIntegrator().render(*scene.scene, opt).image;
    double mse[2];
    for (int k = 0; k < 2; ++k) {
        auto integ = make_integrator("photon", params_of("photon", {{"photons", k == 0 ? 4000 : 64000}}));
        opt.spp = 16;
        opt.seed = stat::test_seed(530);
        mse[k] = block_rel_mse(integ->render(*scene.scene, opt).image, ref, mask);
    }
    EXPECT_GE(mse[0] / mse[1], 2.0) << "relative MSE " << mse[0] << " with 4000 light paths, " << mse[1] << " with 64000";
    EXPECT_LT(mse[1], 5e-3) << "the estimate must come within about 7 % of the reference per block";
}

}  // namespace
}  // namespace neumann
