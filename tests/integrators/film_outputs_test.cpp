// What the render driver adds to every integrator's image: the firefly clamp, crop windows and the
// per-pixel layers of the EXR (alpha, albedo, normal, depth, variance).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "film/film.h"
#include "integrators/render_helpers.h"
#include "integrators/splat_recorder.h"

using namespace neumann;
using namespace neumann::test;

namespace {

// A diffuse floor seen from above with a tiny, very bright sphere emitter just over it: the
// emitter and the floor under it give samples far above any reasonable clamp.
const char* bright_emitter_scene = R"({
  "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov": 40, "resolution": [32, 32]},
  "sampler": {"type": "independent"},
  "materials": {"grey": {"type": "diffuse", "albedo": 0.5}},
  "shapes": [
    {"type": "quad", "vertices": [[-2, -2, 0], [2, -2, 0], [2, 2, 0], [-2, 2, 0]], "material": "grey"},
    {"type": "sphere", "center": [0.3, 0.2, 0.08], "radius": 0.03, "material": "grey", "emission": 20000}
  ]
})";

RenderResult render_with(const LoadedScene& scene, const std::string& integrator, const RenderOptions& opt) {
    auto integ = make_integrator(integrator);
    EXPECT_TRUE(integ != nullptr) << integrator;
    return integ->render(*scene.scene, opt);
}

float max_component(const Image& img) {
    float m = 0;
    for (const Spectrum& p : img.pixels) m = std::max(m, p.max_component());
    return m;
}

double total(const Image& img) {
    double s = 0;
    for (const Spectrum& p : img.pixels) s += double(p.r) + p.g + p.b;
    return s;
}

}  // namespace

TEST(Clamp, ScalesDownToTheLimitKeepingTheHue) {
    const Spectrum c = clamp_max_component({8, 4, 1}, 2);
    EXPECT_EQ(c.r, 2.0f);
    EXPECT_FLOAT_EQ(c.g, 1.0f);
    EXPECT_FLOAT_EQ(c.b, 0.25f);
    const Spectrum same = clamp_max_component({0.5f, 3, 1}, 0);  // 0 = off
    EXPECT_EQ(same.g, 3.0f);
    EXPECT_EQ(clamp_max_component({1, 1, 1}, 2).r, 1.0f);  // below the limit: unchanged
}

TEST(Clamp, PathTracedPixelsStayAtOrBelowTheLimit) {
    auto scene = scene_from_json(bright_emitter_scene);
    ASSERT_TRUE(scene);
    RenderOptions opt = options_for(scene);
    opt.spp = 4;
    opt.max_depth = 3;
    const float limit = 4;
    const RenderResult free = render_with(scene, "path", opt);
    EXPECT_GT(max_component(free.image), 10 * limit) << "the scene must have samples above the limit";
    opt.clamp = limit;
    const RenderResult clamped = render_with(scene, "path", opt);
    EXPECT_LE(max_component(clamped.image), limit);
    EXPECT_GT(max_component(clamped.image), 0.5f * limit);
}

TEST(Clamp, LightPathSplatsAreClampedOneByOne) {
    // A splat is clamped, not a pixel: several light paths may land on one pixel, so light tracing
    // and BDPT pixels can still exceed the limit; what must hold is that each splat is at most it.
    SplatRecorder rec;
    rec.begin({0, 0, 4, 4}, 1, 1, 2.0f);
    rec.next_sample();
    rec.add({1.5f, 1.5f}, {10, 5, 1});
    rec.add({1.5f, 1.5f}, {10, 5, 1}, 1);  // a strategy image: not clamped
    rec.finish();
    Film image(4, 4), strategy(4, 4);
    Film* films[] = {&image, &strategy};
    rec.apply_sample(0, films, 2);
    EXPECT_EQ(image.develop().at(1, 1).r, 2.0f);
    EXPECT_FLOAT_EQ(image.develop().at(1, 1).g, 1.0f);
    EXPECT_EQ(strategy.develop().at(1, 1).r, 10.0f);

    // End to end: the clamp takes energy out of the fireflies of light tracing and BDPT.
    auto scene = scene_from_json(bright_emitter_scene);
    ASSERT_TRUE(scene);
    for (const char* integrator : {"light", "bdpt"}) {
        RenderOptions opt = options_for(scene);
        opt.spp = 4;
        opt.max_depth = 3;
        const RenderResult free = render_with(scene, integrator, opt);
        opt.clamp = 4;
        const RenderResult clamped = render_with(scene, integrator, opt);
        EXPECT_LT(max_component(clamped.image), 0.5f * max_component(free.image)) << integrator;
        EXPECT_LT(total(clamped.image), 0.9 * total(free.image)) << integrator;
    }
}

namespace {

double window_total(const Image& img, const CropWindow& w) {
    double s = 0;
    for (int y = w.y0; y < w.y1; ++y)
        for (int x = w.x0; x < w.x1; ++x) s += double(img.at(x, y).r) + img.at(x, y).g + img.at(x, y).b;
    return s;
}

}  // namespace

TEST(Crop, PathTracedCropIsBitForBitThatWindowOfTheFullRender) {
    auto scene = scene_from_json(bright_emitter_scene);
    ASSERT_TRUE(scene);
    RenderOptions opt = options_for(scene);
    opt.spp = 3;
    opt.max_depth = 3;
    const RenderResult full = render_with(scene, "path", opt);
    opt.crop = {5, 3, 29, 22};  // not aligned with the 16-pixel tiles
    const RenderResult crop = render_with(scene, "path", opt);
    ASSERT_EQ(crop.image.width, 24);
    ASSERT_EQ(crop.image.height, 19);
    EXPECT_EQ(crop.samples, 24u * 19u * 3u);
    for (int y = 0; y < 19; ++y)
        for (int x = 0; x < 24; ++x)
            for (int c = 0; c < 3; ++c)
                ASSERT_EQ(crop.image.at(x, y)[c], full.image.at(x + 5, y + 3)[c]) << x << "," << y;
}

TEST(Crop, LightPathsOfACropKeepTheBrightnessOfTheFullRender) {
    // Light paths start from the crop's sample slots only, and their splats outside it are
    // dropped; the crop must still be as bright as that window of the full render.
    auto scene = scene_from_json(bright_emitter_scene);
    ASSERT_TRUE(scene);
    const CropWindow w{4, 6, 20, 22};
    for (const char* integrator : {"light", "bdpt"}) {
        RenderOptions opt = options_for(scene);
        opt.spp = 64;
        opt.max_depth = 1;
        opt.clamp = 50;  // tames the emitter's fireflies: the totals vary by about 1.5 % between seeds
        const RenderResult full = render_with(scene, integrator, opt);
        opt.crop = w;
        const RenderResult crop = render_with(scene, integrator, opt);
        const double expected = window_total(full.image, w);
        const double got = window_total(crop.image, {0, 0, w.width(), w.height()});
        EXPECT_NEAR(got / expected, 1.0, 0.1) << integrator;  // without the correction: 0.26
    }
}

namespace {

const std::vector<float>& layer(const RenderResult& r, const std::string& name) {
    for (const ImageChannel& c : r.layers)
        if (c.name == name) return c.values;
    ADD_FAILURE() << "no layer " << name;
    static const std::vector<float> none;
    return none;
}

}  // namespace

TEST(Layers, TheImageIsBitForBitTheSameWithAndWithoutLayers) {
    auto scene = scene_from_json(bright_emitter_scene);
    ASSERT_TRUE(scene);
    for (const char* integrator : {"path", "light", "bdpt", "ao"}) {
        RenderOptions opt = options_for(scene);
        opt.spp = 2;
        opt.max_depth = 3;
        const RenderResult plain = render_with(scene, integrator, opt);
        EXPECT_TRUE(plain.layers.empty());
        opt.layers = {true, true, true, true, true};
        const RenderResult with = render_with(scene, integrator, opt);
        EXPECT_EQ(with.layers.size(), 11u);
        ASSERT_EQ(plain.image.pixels.size(), with.image.pixels.size());
        for (size_t i = 0; i < plain.image.pixels.size(); ++i)
            for (int c = 0; c < 3; ++c) ASSERT_EQ(plain.image.pixels[i][c], with.image.pixels[i][c]) << integrator;
    }
}

TEST(Layers, VarianceIsZeroWhereTheImageIsConstantAndMatchesTheSpreadBetweenSeeds) {
    // A diffuse sphere in a uniform environment, independent samples: the background is exactly 1
    // in every sample; on the sphere each pixel's mean varies between seeds by what the variance
    // layer predicts from one run.
    auto scene = scene_from_json(R"({
      "camera": {"position": [0, 0, 2.2], "look_at": [0, 0, 0], "fov": 40, "resolution": [24, 24]},
      "sampler": {"type": "independent"},
      "materials": {"m": {"type": "diffuse", "albedo": 0.5}},
      "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}],
      "lights": [{"type": "environment", "radiance": 1}]
    })");
    ASSERT_TRUE(scene);
    const int spp = 4, runs = 16, w = 24;
    RenderOptions opt = options_for(scene);
    opt.spp = spp;
    opt.max_depth = 4;
    opt.layers.variance = true;
    opt.layers.alpha = true;
    std::vector<double> sum(size_t(w * w)), sum_sq(size_t(w * w)), predicted(size_t(w * w));
    for (int k = 0; k < runs; ++k) {
        opt.seed = neumann::stat::test_seed(77) + uint64_t(k);
        const RenderResult r = render_with(scene, "path", opt);
        const std::vector<float>& var = layer(r, "variance.G");
        const std::vector<float>& alpha = layer(r, "A");
        ASSERT_EQ(var.size(), size_t(w * w));
        for (size_t i = 0; i < var.size(); ++i) {
            if (alpha[i] == 0) { EXPECT_EQ(var[i], 0.0f) << "background pixel " << i; }
            const double v = r.image.pixels[i].g;
            sum[i] += v;
            sum_sq[i] += v * v;
            predicted[i] += var[i];
        }
    }
    // Averaged over the pixels fully on the sphere (alpha 1 in the last run is enough: it is
    // the same geometry every run).
    double between = 0, within = 0;
    int n = 0;
    for (int y = 0; y < w; ++y)
        for (int x = 0; x < w; ++x) {
            const double dx = x + 0.5 - w / 2.0, dy = y + 0.5 - w / 2.0;
            if (dx * dx + dy * dy > 0.6 * 0.6 * (w / 2.0) * (w / 2.0)) continue;
            const size_t i = size_t(y * w + x);
            const double m = sum[i] / runs;
            between += (sum_sq[i] - runs * m * m) / (runs - 1);
            within += predicted[i] / runs;
            ++n;
        }
    ASSERT_GT(n, 100);
    ASSERT_GT(within, 0);
    // About 5 % between test seeds; dividing by n instead of n - 1 gives 0.75.
    EXPECT_NEAR(within / between, 1.0, 0.15) << "predicted " << within / n << ", between seeds " << between / n;
}
