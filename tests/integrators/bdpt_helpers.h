// Helpers for the light-tracing and BDPT tests: small scenes, K-run block statistics and a
// two-sample agreement test whose error bars come from the spread between independent runs.
#pragma once
#include "render_helpers.h"

#include "integrators/bdpt.h"
#include "integrators/light_tracer.h"

namespace neumann::test {

/// A 24x24 Cornell box: diffuse walls, a Phong sphere, a glass sphere (smooth, or rough with
/// rough = true); `light` is the emitter: "area" (ceiling quad), "point" or "spot". Path tracing
/// cannot render caustics of a delta light through a smooth dielectric, so scenes compared with it
/// under point and spot lights take the rough glass.
inline std::string small_cornell(const std::string& light, bool rough = false, int res = 24) {
    std::string emitter;
    std::string lights = "[]";
    if (light == "area")
        emitter = R"(,{"type": "quad", "material": "white", "emission": [12, 10, 8],
          "vertices": [[0.35, 0.999, 0.35], [0.65, 0.999, 0.35], [0.65, 0.999, 0.65], [0.35, 0.999, 0.65]]})";
    else if (light == "point")
        lights = R"([{"type": "point", "position": [0.5, 0.85, 0.5], "intensity": [2, 1.6, 1.2]}])";
    else if (light == "spot")
        lights = R"([{"type": "spot", "position": [0.5, 0.95, 0.5], "direction": [0, -1, 0], "angle": 50, "falloff_start": 30, "intensity": 3}])";
    return R"({
      "camera": {"position": [0.5, 0.5, -1.3], "look_at": [0.5, 0.5, 0], "fov": 40, "resolution": [)" +
           std::to_string(res) + "," + std::to_string(res) + R"(]},
      "sampler": {"type": "independent"},
      "materials": {
        "white": {"type": "diffuse", "albedo": 0.75}, "red": {"type": "diffuse", "albedo": [0.7, 0.1, 0.1]},
        "green": {"type": "diffuse", "albedo": [0.1, 0.6, 0.1]},
        "glossy": {"type": "phong", "diffuse": 0.3, "specular": 0.5, "exponent": 30},
        "glass": {"type": "dielectric", "ior": 1.5)" + std::string(rough ? R"(, "roughness": 0.3)" : "") + R"(}
      },
      "shapes": [
        {"type": "quad", "material": "white", "vertices": [[0, 0, 0], [1, 0, 0], [1, 0, 1], [0, 0, 1]]},
        {"type": "quad", "material": "white", "vertices": [[0, 1, 0], [0, 1, 1], [1, 1, 1], [1, 1, 0]]},
        {"type": "quad", "material": "white", "vertices": [[0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]},
        {"type": "quad", "material": "red", "vertices": [[0, 0, 0], [0, 0, 1], [0, 1, 1], [0, 1, 0]]},
        {"type": "quad", "material": "green", "vertices": [[1, 0, 0], [1, 1, 0], [1, 1, 1], [1, 0, 1]]},
        {"type": "sphere", "center": [0.3, 0.2, 0.6], "radius": 0.2, "material": "glossy"},
        {"type": "sphere", "center": [0.72, 0.18, 0.35], "radius": 0.17, "material": "glass"})" +
           emitter + R"(
      ],
      "lights": )" + lights + "}";
}

/// A floor with a diffuse, a Phong and a rough glass sphere under a constant environment and a
/// directional light (an infinite light with a density and a delta one).
inline std::string env_scene(int res = 24) {
    return R"({
      "camera": {"position": [0, 2.2, 3.2], "look_at": [0, 0.3, 0], "fov": 35, "resolution": [)" +
           std::to_string(res) + "," + std::to_string(res) + R"(]},
      "sampler": {"type": "independent"},
      "materials": {"floor": {"type": "diffuse", "albedo": 0.6}, "red": {"type": "diffuse", "albedo": [0.7, 0.2, 0.2]},
        "glossy": {"type": "phong", "diffuse": 0.3, "specular": 0.5, "exponent": 30}, "glass": {"type": "dielectric", "ior": 1.5, "roughness": 0.2}},
      "shapes": [
        {"type": "quad", "material": "floor", "vertices": [[-2, 0, -2], [-2, 0, 2], [2, 0, 2], [2, 0, -2]]},
        {"type": "sphere", "center": [-0.8, 0.4, 0], "radius": 0.4, "material": "red"},
        {"type": "sphere", "center": [0.1, 0.4, -0.4], "radius": 0.4, "material": "glossy"},
        {"type": "sphere", "center": [0.8, 0.35, 0.5], "radius": 0.35, "material": "glass"}
      ],
      "lights": [{"type": "environment", "radiance": [0.6, 0.7, 0.9]},
                 {"type": "directional", "direction": [-0.4, -1, -0.3], "irradiance": [2, 1.8, 1.5]}]
    })";
}

/// Pixels whose every sub-pixel ray reaches, first, a surface with a non-delta BSDF that is not an
/// emitter: what light tracing can see through a pinhole.
inline std::vector<bool> light_tracing_visible(const Scene& scene) {
    const int w = scene.camera.width(), h = scene.camera.height();
    std::vector<bool> mask(size_t(w) * size_t(h), true);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (float oy : {0.02f, 0.5f, 0.98f})
                for (float ox : {0.02f, 0.5f, 0.98f}) {
                    Ray r = scene.camera.generate_ray({float(x) + ox, float(y) + oy}, {0.5f, 0.5f});
                    SurfaceHit hit;
                    bool ok = scene.intersect(r, hit) && hit.light < 0 && !bsdf_is_delta(scene.bsdf_at(hit));
                    if (!ok) mask[size_t(y) * size_t(w) + size_t(x)] = false;
                }
    return mask;
}

/// Per-block means (blocks x blocks over the image, pixels where mask holds) of K runs.
struct BlockStats {
    int blocks = 0;
    std::vector<double> mean, se;  // per block (NaN where a block has no pixel)
    double image_mean = 0, image_se = 0;
};

inline BlockStats block_stats(const LoadedScene& scene, const Integrator& integ, int spp, int max_depth, int runs, int blocks,
                              const std::vector<bool>& mask, uint64_t seed_base) {
    const int w = scene.scene->camera.width(), h = scene.scene->camera.height();
    const int nb = blocks * blocks;
    std::vector<std::vector<double>> per_run(size_t(runs), std::vector<double>(size_t(nb + 1), 0));
    for (int k = 0; k < runs; ++k) {
        RenderOptions opt = options_for(scene);
        opt.spp = spp;
        opt.seed = stat::test_seed(seed_base) + uint64_t(k);
        opt.max_depth = max_depth;
        RenderResult r = integ.render(*scene.scene, opt);
        EXPECT_EQ(r.invalid_samples, 0u);
        std::vector<double> sum(size_t(nb + 1), 0);
        std::vector<int> cnt(size_t(nb + 1), 0);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                if (!mask[size_t(y) * size_t(w) + size_t(x)]) continue;
                int b = (y * blocks / h) * blocks + (x * blocks / w);
                double v = r.image.at(x, y).average();
                sum[size_t(b)] += v; cnt[size_t(b)]++;
                sum[size_t(nb)] += v; cnt[size_t(nb)]++;
            }
        for (int b = 0; b <= nb; ++b) per_run[size_t(k)][size_t(b)] = cnt[size_t(b)] ? sum[size_t(b)] / cnt[size_t(b)] : NAN;
    }
    BlockStats st;
    st.blocks = blocks;
    for (int b = 0; b <= nb; ++b) {
        double m = 0, v = 0;
        for (int k = 0; k < runs; ++k) m += per_run[size_t(k)][size_t(b)];
        m /= runs;
        for (int k = 0; k < runs; ++k) v += sqr(per_run[size_t(k)][size_t(b)] - m);
        double se = std::sqrt(v / (runs - 1) / runs);
        if (b < nb) { st.mean.push_back(m); st.se.push_back(se); }
        else { st.image_mean = m; st.image_se = se; }
    }
    return st;
}

/// Welch-style comparison of two block estimates: the sum of squared z over blocks (about
/// chi-square with one degree of freedom per block) and the largest |z|.
struct Agreement {
    double chi2 = 0, max_z = 0, image_z = 0;
    int blocks = 0;
    double max_rel_se = 0;
    double image_rel_se = 0;  // combined standard error of the whole-image means, relative
};

inline Agreement compare(const BlockStats& a, const BlockStats& b) {
    Agreement g;
    for (size_t i = 0; i < a.mean.size(); ++i) {
        if (std::isnan(a.mean[i]) || std::isnan(b.mean[i])) continue;
        double s = std::sqrt(sqr(a.se[i]) + sqr(b.se[i]));
        if (!(s > 0)) continue;
        double z = (a.mean[i] - b.mean[i]) / s;
        g.chi2 += z * z;
        g.max_z = std::max(g.max_z, std::abs(z));
        g.max_rel_se = std::max(g.max_rel_se, s / std::max(1e-12, std::abs(b.mean[i])));
        ++g.blocks;
    }
    g.image_z = (a.image_mean - b.image_mean) / std::sqrt(sqr(a.image_se) + sqr(b.image_se));
    g.image_rel_se = std::sqrt(sqr(a.image_se) + sqr(b.image_se)) / std::max(1e-12, std::abs(b.image_mean));
    return g;
}

/// Upper 0.1% point of chi-square with k degrees of freedom (Wilson-Hilferty approximation);
/// inflated by 1.25 because z from K = 16 runs follows Student's t (its square has mean 1.15) and
/// light-tracing estimates are heavy-tailed.
inline double chi2_limit(int k) {
    const double z = 3.09;  // upper 0.1% of the normal
    double c = 1 - 2.0 / (9 * k) + z * std::sqrt(2.0 / (9 * k));
    return 1.25 * k * c * c * c;
}

inline bool agrees(const Agreement& g) { return g.chi2 < chi2_limit(g.blocks) && g.max_z < 5 && std::abs(g.image_z) < 4; }

inline std::string describe(const Agreement& g) {
    return "chi2 " + std::to_string(g.chi2) + " (limit " + std::to_string(chi2_limit(g.blocks)) + ", " +
           std::to_string(g.blocks) + " blocks), max|z| " + std::to_string(g.max_z) + ", image z " +
           std::to_string(g.image_z) + ", max rel se " + std::to_string(g.max_rel_se) +
           ", image rel se " + std::to_string(g.image_rel_se);
}

}  // namespace neumann::test
