// Many-light integrators (vpl, lightcuts) against closed forms, against a brute-force sum over the
// same virtual lights, and against path tracing.
//
// Inside a closed sphere of radius R whose wall emits Le on both sides and reflects rho, any two
// wall points x, y see each other with cos_x = cos_y = d / (2R), so the geometry term of every
// connection is G = cos cos / d^2 = 1 / (4R^2), whatever the two points: every VPL, origin and
// light point sends the same light per unit weight to every receiver, and a camera at the centre
// sees Le (1 - rho^(n+1)) / (1 - rho) at max depth n. A clamp below 1/4 (R = 1) bites on every
// connection and removes exactly the share 1 - 4 clamp of every VPL term; compensation must put it
// back. Lightcuts there is exact too (every light of a class carries the same weight), which tests
// its normalisation; elsewhere it is compared pixel by pixel with the brute-force sum of `vpl`
// over the same set (same seed: the same light paths, light points and camera paths).
#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "bdpt_helpers.h"
#include "integrators/many_lights/light_tree.h"
#include "integrators/many_lights/lightcuts.h"
#include "integrators/many_lights/vpl.h"
#include "integrators/params.h"
#include "integrators/path.h"
#include "integrators/registry.h"
#include "render_helpers.h"

namespace neumann {
namespace {

using test::Estimate;

constexpr float kLe = 0.5f, kRho = 0.6f;

double series(int n) { return kLe * (1 - std::pow(double(kRho), n + 1)) / (1 - kRho); }

ParamSet params_of(const std::string& name, const std::vector<std::pair<std::string, ParamValue>>& values) {
    const IntegratorEntry* e = find_integrator(name);
    EXPECT_TRUE(e != nullptr) << name;
    ParamSet p(e->params());
    for (const auto& [k, v] : values) p.set(k, v);
    return p;
}

double image_mean(const Image& im) {
    double sum = 0;
    for (const Spectrum& v : im.pixels) sum += v.average();
    return sum / double(im.pixels.size());
}

/// Whole-image mean and its standard error over `runs` independent seeds.
Estimate image_estimate(const LoadedScene& scene, const Integrator& integ, int spp, int max_depth, int runs,
                        uint64_t seed_base) {
    std::vector<double> means;
    for (int k = 0; k < runs; ++k) {
        RenderOptions opt = test::options_for(scene);
        opt.spp = spp;
        opt.seed = stat::test_seed(seed_base) + uint64_t(k);
        opt.max_depth = max_depth;
        const RenderResult r = integ.render(*scene.scene, opt);
        EXPECT_EQ(r.invalid_samples, 0u);
        means.push_back(image_mean(r.image));
    }
    Estimate e;
    e.runs = runs;
    for (double m : means) e.mean += m;
    e.mean /= runs;
    double var = 0;
    for (double m : means) var += (m - e.mean) * (m - e.mean);
    e.se = std::sqrt(var / (runs - 1) / runs);
    return e;
}

// Sixteen runs of 8 passes of 256 light paths each, and a limit of 4 standard errors (Student's t
// with 15 degrees of freedom exceeds 4 with probability 0.0012 per comparison).
constexpr int kSpp = 8, kRuns = 16, kPaths = 256;

void expect_series(const Estimate& e, double expected, const std::string& what) {
    EXPECT_LE(std::abs(e.mean - expected), 4 * e.se + 1e-6 * expected)
        << what << ": mean " << e.mean << " expected " << expected << " se " << e.se;
    EXPECT_LE(e.se, 0.004 * expected) << what << ": too noisy to be a test (se " << e.se << ")";
}

/// The closed sphere at 8 x 8 pixels: the image mean's noise comes from the light sets, which
/// every pixel shares, so more pixels would cost time and hardly shrink it.
LoadedScene closed_sphere() {
    LoadedScene scene = test::scene_from_json(test::closed_emitting_sphere_json(kLe, kRho));
    if (scene) {
        CameraDesc d = scene.scene->camera.desc();
        d.width = d.height = 8;
        scene.scene->camera = Camera(d);
    }
    return scene;
}

TEST(ManyLightsClosedSphere, VplGivesTheSeriesAtEveryDepth) {
    auto scene = closed_sphere();
    ASSERT_TRUE(scene);
    const std::vector<std::pair<std::string, std::vector<int>>> cases = {{"nee", {0, 1, 2, 5}}, {"vpl", {1, 2, 5}}, {"points", {1, 5}}};
    for (const auto& [direct, depths] : cases)
        for (int n : depths) {
            VplIntegrator vpl(params_of("vpl", {{"light_paths", kPaths}, {"direct", direct}}));
            const Estimate e = image_estimate(scene, vpl, kSpp, n, kRuns, 600 + uint64_t(n));
            expect_series(e, series(n), "vpl direct " + direct + " depth " + std::to_string(n));
            // The neighbouring depths are far outside the error bars: one event too many or too few fails.
            if (n > 0) {
                EXPECT_GT(std::abs(e.mean - series(n + 1)), 6 * e.se) << direct << " depth " << n;
                EXPECT_GT(std::abs(e.mean - series(n - 1)), 6 * e.se) << direct << " depth " << n;
            }
        }
}

TEST(ManyLightsClosedSphere, LightcutsGivesTheSeries) {
    auto scene = closed_sphere();
    ASSERT_TRUE(scene);
    for (const auto& [direct, n] : std::vector<std::pair<std::string, int>>{{"nee", 5}, {"points", 2}, {"vpl", 5}}) {
        LightcutsIntegrator lc(params_of("lightcuts", {{"light_paths", kPaths}, {"direct", direct}}));
        const Estimate e = image_estimate(scene, lc, kSpp, n, kRuns, 620 + uint64_t(n));
        expect_series(e, series(n), "lightcuts direct " + direct + " depth " + std::to_string(n));
    }
}

TEST(ManyLightsClosedSphere, ClampOnlyDarkensAndCompensationRestores) {
    auto scene = closed_sphere();
    ASSERT_TRUE(scene);
    constexpr float clamp = 0.125f;  // half of G = 1/4: every VPL term loses half
    for (const std::string direct : {"nee", "vpl"}) {
        VplIntegrator clamped(params_of("vpl", {{"light_paths", kPaths}, {"clamp", clamp}, {"direct", direct}}));
        const Estimate c = image_estimate(scene, clamped, kSpp, 5, kRuns, 640);
        EXPECT_LT(c.mean, series(5) - 5 * c.se) << direct << ": a clamp that bites must darken (mean " << c.mean << ")";
        // What it removes is known: half of every term the light set carries.
        const double removed = 0.5 * (direct == "nee" ? series(5) - series(1) : series(5) - series(0));
        EXPECT_LE(std::abs(c.mean - (series(5) - removed)), 4 * c.se + 1e-6) << direct << ": clamped mean " << c.mean;

        VplIntegrator compensated(params_of(
            "vpl", {{"light_paths", kPaths}, {"clamp", clamp}, {"compensate", true}, {"direct", direct}}));
        const Estimate e = image_estimate(scene, compensated, kSpp, 5, kRuns, 650);
        expect_series(e, series(5), "vpl clamped and compensated, direct " + direct);
        // And at a depth where the compensation's own recursion is cut short by max_depth.
        const int n = direct == "nee" ? 2 : 1;
        const Estimate d = image_estimate(scene, compensated, kSpp, n, kRuns, 660 + uint64_t(n));
        expect_series(d, series(n), "compensated, direct " + direct + " depth " + std::to_string(n));
    }
    LightcutsIntegrator lc(params_of("lightcuts", {{"light_paths", kPaths}, {"clamp", clamp}, {"compensate", true}}));
    expect_series(image_estimate(scene, lc, kSpp, 5, kRuns, 670), series(5), "lightcuts clamped and compensated");
}

TEST(ManyLightsClosedSphere, WrongVplThroughputIsRejected) {
    // The same test with every VPL's throughput a quarter too large must fail.
    auto scene = closed_sphere();
    ASSERT_TRUE(scene);
    VplIntegrator broken(params_of("vpl", {{"light_paths", kPaths}}));
    broken.test_hooks.vpl_weight_scale = 1.25f;
    const Estimate e = image_estimate(scene, broken, kSpp, 5, kRuns, 680);
    EXPECT_GT(std::abs(e.mean - series(5)), 5 * e.se) << "a wrong throughput must be seen: mean " << e.mean;
    LightcutsIntegrator broken_lc(params_of("lightcuts", {{"light_paths", kPaths}}));
    broken_lc.test_hooks.vpl_weight_scale = 1.25f;
    const Estimate l = image_estimate(scene, broken_lc, kSpp, 5, kRuns, 690);
    EXPECT_GT(std::abs(l.mean - series(5)), 5 * l.se) << "lightcuts: a wrong throughput must be seen: mean " << l.mean;
}

// ---------------------------------------------------------------- lightcuts against brute force

/// The small Cornell box with both spheres diffuse (white): no glossy or delta surface anywhere.
std::string diffuse_cornell(int res) {
    std::string json = test::small_cornell("area", false, res);
    json = std::regex_replace(json, std::regex(R"re("material": "(glossy|glass)")re"), R"("material": "white")");
    EXPECT_EQ(json.find(R"("material": "glass")"), std::string::npos);
    return json;
}

double stat_of(const RenderResult& r, const std::string& key) {
    for (const auto& [k, v] : r.extra_stats)
        if (k == key) return v;
    ADD_FAILURE() << "no statistic " << key;
    return 0;
}

struct CutComparison {
    double worst = 0;     // largest |lightcuts - brute force| / brute force over the pixels
    double mean_rel = 0;  // its mean over the pixels
    double brute_rays = 0, cut_rays = 0, cut_size = 0;  // shadow rays per receiver, clusters per cut
};

/// Lightcuts at each threshold against the brute-force sum of `vpl` over the same virtual lights
/// (the same seed: the same light paths, light points and camera paths), pixel by pixel.
std::vector<CutComparison> compare_with_brute_force(const LoadedScene& scene, const std::vector<float>& thresholds,
                                                    int spp, int paths, uint64_t seed) {
    const std::vector<std::pair<std::string, ParamValue>> common = {{"light_paths", paths},
                                                                    {"direct", std::string("points")}};
    RenderOptions opt = test::options_for(scene);
    opt.spp = spp;
    opt.seed = stat::test_seed(seed);
    opt.max_depth = 5;
    const RenderResult a = VplIntegrator(params_of("vpl", common)).render(*scene.scene, opt);
    EXPECT_EQ(a.invalid_samples, 0u);
    std::vector<CutComparison> out;
    for (float threshold : thresholds) {
        auto p = common;
        p.emplace_back("threshold", threshold);
        const RenderResult b = LightcutsIntegrator(params_of("lightcuts", p)).render(*scene.scene, opt);
        EXPECT_EQ(b.invalid_samples, 0u);
        CutComparison c;
        size_t n = 0;
        for (size_t i = 0; i < a.image.pixels.size(); ++i) {
            const double ref = a.image.pixels[i].average(), got = b.image.pixels[i].average();
            if (!(ref > 0)) continue;
            const double rel = std::abs(got - ref) / ref;
            c.worst = std::max(c.worst, rel);
            c.mean_rel += rel;
            ++n;
        }
        EXPECT_EQ(n, a.image.pixels.size()) << "every pixel of the box sees light";
        c.mean_rel /= double(std::max<size_t>(n, 1));
        c.brute_rays = stat_of(a, "shadow_rays_per_receiver");
        c.cut_rays = stat_of(b, "shadow_rays_per_receiver");
        c.cut_size = stat_of(b, "mean_cut_size");
        out.push_back(c);
    }
    return out;
}

/// For receivers seen by the camera, every cluster's bound is at least the sum of the unshadowed
/// contributions of its lights (computed one light at a time, summed up the tree).
void expect_bounds_hold(const LoadedScene& scene, float clamp, int max_depth, uint64_t seed, int& checked) {
    const Scene& sc = *scene.scene;
    VirtualLightTracing t;
    t.paths = 1024;
    t.seed = seed;
    t.max_events = max_depth - 1;
    t.direct = DirectLight::Points;
    t.light_points = 64;
    VirtualLightSet set;
    trace_virtual_lights(sc, t, set);
    LightTree tree;
    build_light_tree(sc, set, set.lights.size(), seed, tree);
    ASSERT_EQ(tree.nodes.size(), 2 * set.lights.size() - (tree.directional_root >= 0 ? 2 : 1));
    const int w = sc.camera.width(), h = sc.camera.height();
    std::vector<double> sums(tree.nodes.size());
    int violations = 0;
    for (int y = 0; y < h; y += 3)
        for (int x = 0; x < w; x += 3) {
            SurfaceHit hit;
            const Ray ray = sc.camera.generate_ray({float(x) + 0.5f, float(y) + 0.5f}, {0.5f, 0.5f});
            if (!sc.intersect(ray, hit)) continue;
            const SurfaceBsdf bsdf(sc, hit);
            const ReceiverBound rb(hit, bsdf, -ray.d);
            // Children come after their parents: sum from the back.
            for (size_t i = tree.nodes.size(); i-- > 0;) {
                const LightTreeNode& nd = tree.nodes[i];
                if (nd.left < 0) {
                    Ray shadow;
                    sums[i] = connect_unshadowed(sc, set, set.lights[nd.rep], hit, bsdf, -ray.d, clamp, shadow).average();
                } else {
                    sums[i] = sums[size_t(nd.left)] + sums[size_t(nd.right)];
                }
                if (nd.left < 0) continue;  // a single light is never bounded: the cut evaluates it
                const bool directional = tree.directional_root >= 0 && int32_t(i) >= tree.directional_root;
                const float bound = cluster_bound(nd, directional, rb, clamp);
                ++checked;
                if (!(double(bound) >= sums[i] * (1 - 1e-4))) {
                    if (violations++ < 5) ADD_FAILURE() << "node " << i << " bound " << bound << " below its lights' sum " << sums[i];
                }
            }
        }
    EXPECT_EQ(violations, 0);
}

TEST(Lightcuts, ClusterBoundsHoldEverywhere) {
    auto scene = test::scene_from_json(diffuse_cornell(24));
    ASSERT_TRUE(scene);
    int checked = 0;
    expect_bounds_hold(scene, 0, 5, 730, checked);
    expect_bounds_hold(scene, 4, 5, 731, checked);
    EXPECT_GT(checked, 100000);
}

TEST(Lightcuts, StaysWithinItsThresholdOfTheBruteForceSum) {
    // Each pixel averages 32 cuts over 32 light sets (one per pass); a single cut may stray further
    // (docs/many_lights.md: the bound holds per cluster, and a cut has hundreds).
    auto scene = test::scene_from_json(diffuse_cornell(16));
    ASSERT_TRUE(scene);
    const std::vector<CutComparison> c = compare_with_brute_force(scene, {0.02f, 0.5f}, 32, 512, 700);
    ASSERT_EQ(c.size(), 2u);
    EXPECT_LE(c[0].worst, 0.02) << "mean relative difference " << c[0].mean_rel;
    EXPECT_LE(c[0].mean_rel, 0.005);
    EXPECT_LT(c[0].cut_rays, 0.25 * c[0].brute_rays) << "a cut must cost far fewer shadow rays than the whole set";
    EXPECT_GT(c[0].cut_size, 10.0);
    // The same comparison sees a coarse cut: it has the power to find an error of the threshold's size.
    EXPECT_GT(c[1].worst, 0.04) << "a threshold of 50 % must leave pixels off by more than 4 %";
    EXPECT_LT(c[1].cut_size, c[0].cut_size);
}

// ---------------------------------------------------------------- the Cornell box against path tracing

TEST(ManyLightsCornell, CompensatedVplAgreesWithPathTracing) {
    auto scene = test::scene_from_json(diffuse_cornell(16));
    ASSERT_TRUE(scene);
    const std::vector<bool> mask = test::light_tracing_visible(*scene.scene);
    constexpr int depth = 5, runs = 12, blocks = 4;
    PathIntegrator path;
    const test::BlockStats ref = test::block_stats(scene, path, 256, depth, runs, blocks, mask, 710);
    // A clamp that bites in the corners (G reaches thousands there), compensated.
    VplIntegrator vpl(params_of("vpl", {{"light_paths", 256}, {"clamp", 4.0f}, {"compensate", true}}));
    const test::BlockStats st = test::block_stats(scene, vpl, 12, depth, runs, blocks, mask, 720);
    const test::Agreement g = test::compare(st, ref);
    EXPECT_TRUE(test::agrees(g)) << test::describe(g);
    EXPECT_LT(g.image_rel_se, 0.01) << "too noisy to be a test";
}

TEST(ManyLightsCornell, LightsAsPointsAgreeWithPathTracing) {
    // Direct light from the scene's lights as points: an environment split into directions and a
    // directional light (the environment scene, depth 1), and a spot light with its VPLs (the
    // diffuse box lit by a spot, depth 3), by brute force and by lightcuts.
    std::string spot = test::small_cornell("spot", false, 16);
    spot = std::regex_replace(spot, std::regex(R"re("material": "(glossy|glass)")re"), R"("material": "white")");
    const std::vector<std::pair<std::string, int>> scenes = {{test::env_scene(16), 1}, {spot, 3}};
    for (const auto& [json, depth] : scenes) {
        auto scene = test::scene_from_json(json);
        ASSERT_TRUE(scene);
        const std::vector<bool> mask = test::light_tracing_visible(*scene.scene);
        PathIntegrator path;
        const test::BlockStats ref = test::block_stats(scene, path, 256, depth, 12, 4, mask, 730);
        for (const std::string name : {"vpl", "lightcuts"}) {
            auto integ = make_integrator(name, params_of(name, {{"light_paths", 256}, {"direct", std::string("points")}}));
            const test::BlockStats st = test::block_stats(scene, *integ, 8, depth, 12, 4, mask, 740);
            const test::Agreement g = test::compare(st, ref);
            EXPECT_TRUE(test::agrees(g)) << name << " depth " << depth << ": " << test::describe(g);
            EXPECT_LT(g.image_rel_se, 0.02) << name << ": too noisy to be a test";
        }
    }
}

TEST(ManyLights, StatisticsReportTheSetAndTheShadowRays) {
    auto scene = test::scene_from_json(diffuse_cornell(8));
    ASSERT_TRUE(scene);
    RenderOptions opt = test::options_for(scene);
    opt.spp = 2;
    opt.max_depth = 4;
    for (const std::string name : {"vpl", "lightcuts"}) {
        auto integ = make_integrator(name, params_of(name, {{"light_paths", 100}}));
        const RenderResult r = integ->render(*scene.scene, opt);
        EXPECT_EQ(stat_of(r, "light_paths"), 200) << name;
        EXPECT_GT(stat_of(r, "vpls_per_pass"), 50) << name;
        EXPECT_GT(stat_of(r, "shadow_rays_per_pixel"), 0) << name;
        if (name == "lightcuts") {
            EXPECT_GT(stat_of(r, "mean_cut_size"), 1) << name;
        }
    }
}

}  // namespace
}  // namespace neumann
