// The MIS weights of all strategies that can sample a path sum to 1 (Veach 1997, eq. 9.3),
// checked on random paths through glossy, glass and diffuse vertices, ending on area, point,
// environment and directional lights. It also checks that the densities a random walk stores agree
// with the ones recomputed from the geometry. Negative control: dropping the power on the light
// half of the ratio walk breaks the sum.
#include "bdpt_helpers.h"

using namespace neumann;
using namespace neumann::test;

namespace {

struct SumCheck {
    int paths = 0;
    double max_error = 0;          // of the sum of the weights
    double max_walk_mismatch = 0;  // s = 1 weight from the walk's densities vs recomputed
};

SumCheck check_sums(const Scene& scene, const BdptTestHooks* hooks, int samples) {
    SumCheck out;
    Sampler sampler(SamplerKind::Independent, 1, 77);
    Pcg32 rng(12345, 678);
    std::vector<PathVertex> cam(8);
    for (int i = 0; i < samples; ++i) {
        int x = int(rng.next_bounded(uint32_t(scene.camera.width()))), y = int(rng.next_bounded(uint32_t(scene.camera.height())));
        sampler.start_pixel_sample(x, y, i);
        Ray ray = scene.camera.generate_ray({float(x) + rng.next_float(), float(y) + rng.next_float()}, {0.5f, 0.5f});
        uint64_t rays = 0;
        int nc = generate_camera_subpath(scene, ray, sampler, 7, cam.data(), rays);
        for (int t = 2; t <= nc; ++t) {
            const PathVertex& pt = cam[size_t(t - 1)];
            if (pt.type != VertexType::Surface || !pt.connectible()) continue;
            float pick = 0;
            int li = scene.light_sampler.sample(rng.next_float(), pick);
            LightSample ls = sample_Li(scene.lights[size_t(li)], pt.p, {rng.next_float(), rng.next_float()});
            if (!(ls.pdf_w > 0)) continue;
            PathVertex lv;
            lv.type = VertexType::Light;
            lv.p = ls.p_light;
            lv.light = li;
            lv.infinite = is_infinite_light(scene.lights[size_t(li)]);
            lv.ng = lv.infinite ? -ls.wi : ls.n_light;
            lv.pdf_fwd = pdf_light_origin(scene, lv, pt);
            std::vector<PathVertex> full{lv};
            for (int k = t - 1; k >= 0; --k) full.push_back(cam[size_t(k)]);
            std::vector<float> w = strategy_weights(scene, full, 2, hooks);
            double sum = 0;
            for (float v : w) sum += v;
            out.max_error = std::max(out.max_error, std::abs(sum - 1));
            float w_walk = mis_weight(scene, {}, std::span<const PathVertex>(cam.data(), size_t(t)), &lv, 1, t, 2, hooks);
            out.max_walk_mismatch = std::max(out.max_walk_mismatch, double(std::abs(w_walk - w[1])) / std::max(1e-3f, w[1]));
            ++out.paths;
        }
    }
    return out;
}

}  // namespace

TEST(BdptMis, WeightsOfAllStrategiesSumToOne) {
    for (const std::string& json : {small_cornell("area"), small_cornell("point"), small_cornell("spot"), env_scene()}) {
        auto scene = scene_from_json(json);
        ASSERT_TRUE(scene);
        SumCheck c = check_sums(*scene.scene, nullptr, 300);
        EXPECT_GT(c.paths, 200);
        EXPECT_LT(c.max_error, 2e-3) << "weights must sum to 1";
        EXPECT_LT(c.max_walk_mismatch, 2e-3) << "stored and recomputed densities disagree";
        BdptTestHooks broken;
        broken.light_side_mis_power = 1;
        SumCheck b = check_sums(*scene.scene, &broken, 300);
        EXPECT_GT(b.max_error, 0.05) << "the broken heuristic must not sum to 1";
    }
}

TEST(BdptMis, BalanceHeuristicAlsoSumsToOne) {
    auto scene = scene_from_json(small_cornell("area"));
    ASSERT_TRUE(scene);
    Sampler sampler(SamplerKind::Independent, 1, 5);
    // Power 1 through the public function: the same walk must stay normalised.
    std::vector<PathVertex> cam(6);
    int checked = 0;
    for (int i = 0; i < 200; ++i) {
        sampler.start_pixel_sample(i % 24, i / 24 % 24, i);
        Ray ray = scene.scene->camera.generate_ray({float(i % 24) + 0.5f, float(i / 24 % 24) + 0.5f}, {0.5f, 0.5f});
        uint64_t rays = 0;
        int nc = generate_camera_subpath(*scene.scene, ray, sampler, 6, cam.data(), rays);
        if (nc < 3 || !cam[size_t(nc - 1)].is_light()) continue;
        std::vector<PathVertex> full;
        for (int k = nc - 1; k >= 0; --k) full.push_back(cam[size_t(k)]);
        double sum = 0;
        for (float v : strategy_weights(*scene.scene, full, 1)) sum += v;
        EXPECT_NEAR(sum, 1.0, 2e-3);
        ++checked;
    }
    EXPECT_GT(checked, 3) << "too few camera paths found the emitter";
}
