// Helpers for integrator tests: load a scene from JSON text, render K independent seeds, and
// summarise regions with a mean and a standard error estimated from the spread between runs.
#pragma once
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/parallel.h"
#include "integrators/integrator.h"
#include "integrators/params.h"
#include "integrators/registry.h"
#include "scene_file/scene_file.h"
#include "stat/seed.h"

namespace neumann::test {

/// A scene and its settings; tests render through options_for() so that a scene's "sampler" and
/// "film" blocks reach the integrator as they do in the app.
inline LoadedScene scene_from_json(const std::string& text) {
    Diagnostics diag;
    LoadedScene loaded = load_scene_from_string(text, "test.json", NEU_SOURCE_DIR, diag);
    EXPECT_TRUE(loaded) << diag.to_string();
    return loaded;
}

/// The render options of the scene's settings (spp, seed, depth, sampler, filter).
inline RenderOptions options_for(const LoadedScene& loaded) { return render_options(loaded.settings); }

inline RenderResult render(const LoadedScene& scene, const std::string& integrator, int spp, uint64_t seed, int max_depth) {
    auto integ = make_integrator(integrator);
    EXPECT_TRUE(integ != nullptr) << integrator;
    RenderOptions opt = options_for(scene);
    opt.spp = spp;
    opt.seed = seed;
    opt.max_depth = max_depth;
    return integ->render(*scene.scene, opt);
}

/// The integrator with its defaults, but a bootstrap of 10 000 samples where it has one (the
/// Metropolis integrators) and the cost view's path mode: for the tests of properties every integrator shares (bit-identity,
/// checkpoints), where the default's 100 000 would only add time.
inline std::unique_ptr<Integrator> make_quick_integrator(const std::string& name) {
    const IntegratorEntry* e = find_integrator(name);
    if (!e) return nullptr;
    ParamSet p(e->params());
    for (const ParamDecl& d : e->params())
        if (d.name == "bootstrap") p.set("bootstrap", 10000);
    // The cost view counts whole path walks, which depend on the samples everywhere, not only the
    // camera rays (whose counts on a few triangles hardly change with the seed).
    if (name == "cost") p.set("path", true);
    return e->make(p);
}

/// A floor, a diffuse and a glass sphere, an area light and a point light at 24 x 20 pixels: every
/// integrator splats, gathers or runs chains in most pixels (the scene of the tests of what every
/// integrator shares: bit-identity, Ctrl-C, checkpoints).
inline const char* every_integrator_scene_json() {
    return R"({
  "camera": {"position": [0, 1, 3], "look_at": [0, 0.3, 0], "fov": 40, "resolution": [24, 20]},
  "sampler": {"type": "independent"},
  "materials": {"m": {"type": "diffuse", "albedo": 0.7}, "g": {"type": "dielectric", "ior": 1.5}},
  "shapes": [{"type": "quad", "material": "m", "vertices": [[-2, 0, -2], [-2, 0, 2], [2, 0, 2], [2, 0, -2]]},
             {"type": "sphere", "center": [-0.5, 0.4, 0], "radius": 0.4, "material": "m"},
             {"type": "sphere", "center": [0.5, 0.4, 0.2], "radius": 0.35, "material": "g"},
             {"type": "quad", "material": "m", "emission": 4,
              "vertices": [[-0.3, 2, -0.3], [0.3, 2, -0.3], [0.3, 2, 0.3], [-0.3, 2, 0.3]]}],
  "lights": [{"type": "point", "position": [0.5, 1.5, 0.5], "intensity": 3}]})";
}

struct Estimate {
    double mean = 0;
    double se = 0;  // standard error of mean, from the spread of K independent runs
    int runs = 0;
};

/// Mean of channel c over the pixels where mask(x, y) holds, in K runs with seeds 1..K;
/// the standard error comes from the between-run variance (valid for any estimator).
inline Estimate region_estimate(const LoadedScene& scene, const std::string& integrator, int spp, int max_depth, int runs,
                                const std::function<bool(int, int)>& mask, int channel = -1,
                                uint64_t seed_base = 1000) {
    std::vector<double> means;
    for (int k = 0; k < runs; ++k) {
        RenderResult r = render(scene, integrator, spp, stat::test_seed(seed_base) + uint64_t(k), max_depth);
        EXPECT_EQ(r.invalid_samples, 0u);
        double sum = 0;
        size_t n = 0;
        for (int y = 0; y < r.image.height; ++y)
            for (int x = 0; x < r.image.width; ++x) {
                if (!mask(x, y)) continue;
                const Spectrum& v = r.image.at(x, y);
                sum += channel < 0 ? double(v.average()) : double(v[channel]);
                ++n;
            }
        EXPECT_GT(n, 0u);
        means.push_back(sum / double(std::max<size_t>(n, 1)));
    }
    Estimate e;
    e.runs = runs;
    for (double m : means) e.mean += m;
    e.mean /= runs;
    double var = 0;
    for (double m : means) var += (m - e.mean) * (m - e.mean);
    var /= std::max(1, runs - 1);
    e.se = std::sqrt(var / runs);
    return e;
}

/// The integrator's declared parameters with some of them set.
inline ParamSet params_of(const std::string& name, const std::vector<std::pair<std::string, ParamValue>>& values) {
    const IntegratorEntry* e = find_integrator(name);
    EXPECT_TRUE(e != nullptr) << name;
    ParamSet p(e->params());
    for (const auto& [k, v] : values) p.set(k, v);
    return p;
}

/// Whole-image mean and its standard error over `runs` independent seeds, for an integrator object.
inline Estimate image_estimate(const LoadedScene& scene, const Integrator& integ, int spp, int max_depth, int runs,
                               uint64_t seed_base) {
    std::vector<double> means;
    for (int k = 0; k < runs; ++k) {
        RenderOptions opt = options_for(scene);
        opt.spp = spp;
        opt.seed = stat::test_seed(seed_base) + uint64_t(k);
        opt.max_depth = max_depth;
        const RenderResult r = integ.render(*scene.scene, opt);
        EXPECT_EQ(r.invalid_samples, 0u) << integ.name() << " at depth " << max_depth << ", seed " << opt.seed;
        double sum = 0;
        for (const Spectrum& v : r.image.pixels) sum += v.average();
        means.push_back(sum / double(r.image.pixels.size()));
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

/// A closed cube [-1, 1]^3 whose six walls emit Le (both sides) and reflect rho, seen from inside:
/// radiance Le * sum_{k=0..n} rho^k everywhere at max depth n (docs/TESTING.md).
inline std::string closed_emitting_box_json(float Le, float rho) {
    std::string quads;
    const float c[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}};
    const int faces[6][4] = {{0, 1, 2, 3}, {4, 7, 6, 5}, {0, 4, 5, 1}, {3, 2, 6, 7}, {0, 3, 7, 4}, {1, 5, 6, 2}};
    for (int f = 0; f < 6; ++f) {
        quads += std::string(f ? "," : "") + R"({"type": "quad", "material": "wall", "emission": )" + std::to_string(Le) +
                 R"(, "two_sided": true, "vertices": [)";
        for (int k = 0; k < 4; ++k) {
            const float* p = c[faces[f][k]];
            quads += (k ? "," : "") + std::string("[") + std::to_string(p[0]) + "," + std::to_string(p[1]) + "," + std::to_string(p[2]) + "]";
        }
        quads += "]}";
    }
    return R"({
      "camera": {"position": [0.1, 0.2, 0.3], "look_at": [1, 0.5, -0.7], "fov": 90, "resolution": [16, 16]},
      "sampler": {"type": "independent"},
      "materials": {"wall": {"type": "diffuse", "albedo": )" + std::to_string(rho) + R"(}},
      "shapes": [)" + quads + "]}";
}

/// A closed unit sphere whose wall emits Le and reflects rho (diffuse), seen by a camera at its
/// centre: radiance Le * sum_{k=0..n} rho^k everywhere at max depth n when the wall emits on both
/// sides, 0 when it emits outward only (two_sided = false).
inline std::string closed_emitting_sphere_json(float Le, float rho, bool two_sided = true) {
    return R"({
      "camera": {"position": [0, 0, 0], "look_at": [0.6, -0.3, -1], "fov": 90, "resolution": [16, 16]},
      "sampler": {"type": "independent"},
      "materials": {"wall": {"type": "diffuse", "albedo": )" + std::to_string(rho) + R"(}},
      "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "wall", "emission": )" +
           std::to_string(Le) + R"(, "two_sided": )" + (two_sided ? "true" : "false") + "}]}";
}

/// |mean - expected| <= 3 SE, and SE small enough (relative) that a real error cannot hide in noise.
inline void expect_agrees(const Estimate& e, double expected, double max_relative_se, const std::string& what) {
    EXPECT_LE(std::abs(e.mean - expected), 3 * e.se + 1e-6 * std::abs(expected))
        << what << ": mean " << e.mean << " expected " << expected << " se " << e.se;
    EXPECT_LE(e.se, max_relative_se * std::abs(expected)) << what << ": too noisy to be a test (se " << e.se << ")";
}

}  // namespace neumann::test
