// The Metropolis integrators (pssmlt, mmlt, erpt) against closed forms and against BDPT.
//
// The image of a Metropolis render is its normalisation b times the chains' relative
// distribution, so its mean is exactly the estimate of b: the closed sphere (every pixel sees the
// same series) checks b alone, the Cornell box checks b for every seed and the distribution region
// by region. A wrong b, MMLT's strategy choice not divided by its probability, or ERPT's deposits
// not matching its chain count, must fail. ERPT needs no b: its deposits carry the energy.
#include <gtest/gtest.h>

#include <cmath>

#include "bdpt_helpers.h"
#include "integrators/bdpt.h"
#include "integrators/mlt/erpt.h"
#include "integrators/mlt/mmlt.h"
#include "integrators/mlt/pssmlt.h"
#include "render_helpers.h"

namespace neumann {
namespace {

using test::Estimate;
using test::image_estimate;
using test::params_of;

constexpr float kLe = 0.5f, kRho = 0.6f;
double series(int n) { return kLe * (1 - std::pow(double(kRho), n + 1)) / (1 - kRho); }

LoadedScene closed_sphere() {
    LoadedScene scene = test::scene_from_json(test::closed_emitting_sphere_json(kLe, kRho));
    CameraDesc d = scene.scene->camera.desc();
    d.width = d.height = 24;
    scene.scene->camera = Camera(d);
    return scene;
}

double stat_of(const RenderResult& r, const std::string& key) {
    for (const auto& [k, v] : r.extra_stats)
        if (k == key) return v;
    ADD_FAILURE() << "no statistic " << key;
    return 0;
}

std::unique_ptr<MarkovChainIntegrator> make_chain(const std::string& name, int bootstrap) {
    const ParamSet p = params_of(name, {{"bootstrap", bootstrap}});
    if (name == "mmlt") return std::make_unique<MmltIntegrator>(p);
    return std::make_unique<PssmltIntegrator>(p);
}

// The live preview's stop button (RenderOptions::stop) in the chains' driver: set before the
// render, one pass still finishes and is the image; the render is not a cancelled one.
TEST(MltStop, StopFinishesThePassUnderWay) {
    auto scene = closed_sphere();
    ASSERT_TRUE(scene);
    auto integ = make_chain("pssmlt", 2000);
    RenderOptions opt = test::options_for(scene);
    opt.spp = 64;
    opt.max_depth = 3;
    std::atomic<bool> stop{true};
    opt.stop = &stop;
    const RenderResult r = integ->render(*scene.scene, opt);
    EXPECT_FALSE(r.cancelled);
    EXPECT_GT(r.spp, 0);
    EXPECT_LT(r.spp, 64);
    double sum = 0;
    for (const Spectrum& v : r.image.pixels) sum += v.r;
    EXPECT_GT(sum, 0.0);  // the finished pass reached the image
}

TEST(MltClosedSphere, EveryMethodAndDepthGivesTheSeries) {
    auto scene = closed_sphere();
    ASSERT_TRUE(scene);
    // Twelve runs and four standard errors (Student's t, 11 degrees of freedom: p = 0.002 each).
    for (const std::string name : {"pssmlt", "mmlt", "erpt"})
        for (int n : {0, 1, 3, 5}) {
            auto integ = name == "erpt" ? make_integrator(name, params_of(name, {{"bootstrap", 4000}, {"chain_length", 16}}))
                                        : std::unique_ptr<Integrator>(make_chain(name, 4000));
            const Estimate e = image_estimate(scene, *integ, 64, n, 12, 700);
            EXPECT_LE(std::abs(e.mean - series(n)), 4 * e.se + 1e-6 * series(n))
                << name << " depth " << n << ": mean " << e.mean << " expected " << series(n) << " se " << e.se;
            EXPECT_LE(e.se, 0.01 * series(n)) << name << ": too noisy to be a test";
            if (n > 0) {
                EXPECT_GT(std::abs(e.mean - series(n - 1)), 6 * e.se) << name << " depth " << n;
            }
        }
}

TEST(MltCornell, ImageMeanMatchesBdptForEverySeed) {
    // The box with a glossy and a glass sphere and an area light. Eight seeds of each method, each
    // within four of its own standard deviations (from the spread of the eight) of BDPT's mean, and
    // the standard error each render reports for its b close to that spread: the bound it states
    // is the error it has.
    auto scene = test::scene_from_json(test::small_cornell("area", false, 16));
    ASSERT_TRUE(scene);
    constexpr int depth = 5, runs = 8;
    BdptIntegrator bdpt;
    const Estimate ref = image_estimate(scene, bdpt, 256, depth, runs, 710);
    for (const std::string name : {"pssmlt", "mmlt"}) {
        auto integ = make_integrator(name);  // the default bootstrap: this is what it is sized for
        std::vector<double> means, reported;
        for (int k = 0; k < runs; ++k) {
            RenderOptions opt = test::options_for(scene);
            opt.spp = 256;
            opt.seed = stat::test_seed(720) + uint64_t(k);
            opt.max_depth = depth;
            const RenderResult r = integ->render(*scene.scene, opt);
            double sum = 0;
            for (const Spectrum& v : r.image.pixels) sum += v.average();
            means.push_back(sum / double(r.image.pixels.size()));
            reported.push_back(stat_of(r, "normalisation_relative_error"));
            EXPECT_EQ(r.invalid_samples, 0u) << name;
        }
        double m = 0, v = 0, rep = 0;
        for (int k = 0; k < runs; ++k) { m += means[size_t(k)]; rep += reported[size_t(k)]; }
        m /= runs;
        rep /= runs;
        for (double x : means) v += (x - m) * (x - m);
        const double sd = std::sqrt(v / (runs - 1));
        for (int k = 0; k < runs; ++k)
            EXPECT_LE(std::abs(means[size_t(k)] - ref.mean), 4 * std::sqrt(sd * sd + runs * ref.se * ref.se))
                << name << " seed " << k << ": mean " << means[size_t(k)] << ", BDPT " << ref.mean << " (sd " << sd << ")";
        // And their mean within four standard errors: a b off by a few percent fails here.
        EXPECT_LE(std::abs(m - ref.mean), 4 * std::sqrt(sd * sd / runs + ref.se * ref.se))
            << name << ": mean of the seeds " << m << ", BDPT " << ref.mean;
        EXPECT_LT(sd / m, 0.02) << name << ": too noisy to be a test (sd " << sd / m << ", reported " << rep << ")";
        // The reported relative error against the observed one: with eight runs the sample
        // deviation is within a factor 2 of the truth with probability above 99 %.
        EXPECT_GT(sd / m, 0.4 * rep) << name << ": the reported error of b is far larger than the real one";
        EXPECT_LT(sd / m, 2.5 * rep) << name << ": the reported error of b is far smaller than the real one";
    }
}

TEST(MltCornell, AgreesWithBdptRegionByRegion) {
    auto scene = test::scene_from_json(test::small_cornell("area", false, 16));
    ASSERT_TRUE(scene);
    const int w = scene.scene->camera.width(), h = scene.scene->camera.height();
    const std::vector<bool> all(size_t(w * h), true);
    constexpr int depth = 5, runs = 8, blocks = 4;
    BdptIntegrator bdpt;
    const test::BlockStats ref = test::block_stats(scene, bdpt, 256, depth, runs, blocks, all, 730);
    // pssmlt in both forms of its BDPT samples: the recursive weights (with Russian roulette, the
    // default) and the full-path ones.
    for (const std::string name : {"pssmlt", "pssmlt full_path", "mmlt", "erpt"}) {
        std::unique_ptr<Integrator> integ;
        if (name == "erpt") integ = make_integrator(name, params_of(name, {{"bootstrap", 20000}}));
        else if (name == "pssmlt full_path")
            integ = std::make_unique<PssmltIntegrator>(
                params_of("pssmlt", {{"bootstrap", 20000}, {"weights", std::string("full_path")}}));
        else integ = make_chain(name, 20000);
        const test::BlockStats st = test::block_stats(scene, *integ, 256, depth, runs, blocks, all, 740);
        const test::Agreement g = test::compare(st, ref);
        EXPECT_TRUE(test::agrees(g)) << name << ": " << test::describe(g);
        EXPECT_LT(g.image_rel_se, 0.02) << name << ": too noisy to be a test";
    }
    // Negative controls: b 4 % too large, MMLT's strategy choice left undivided, ERPT's deposits
    // 10 % too large for its number of chains.
    auto scaled = make_chain("pssmlt", 20000);
    scaled->test_hooks.normalisation_scale = 1.04;
    EXPECT_FALSE(test::agrees(test::compare(test::block_stats(scene, *scaled, 256, depth, runs, blocks, all, 740), ref)))
        << "a b 4 % too large must be seen";
    auto undivided = make_chain("mmlt", 20000);
    undivided->test_hooks.drop_strategy_count = true;
    EXPECT_FALSE(test::agrees(test::compare(test::block_stats(scene, *undivided, 256, depth, runs, blocks, all, 740), ref)))
        << "mmlt without the strategy count must be seen";
    ErptIntegrator heavy(params_of("erpt", {{"bootstrap", 20000}}));
    heavy.test_deposit_scale = 1.1;  // erpt is the noisiest of the three here: a larger error
    EXPECT_FALSE(test::agrees(test::compare(test::block_stats(scene, heavy, 256, depth, runs, blocks, all, 740), ref)))
        << "erpt depositing 10 % too much must be seen";
}

}  // namespace
}  // namespace neumann
