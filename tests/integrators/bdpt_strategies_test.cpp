// Each (s, t) strategy alone, unweighted, estimates the same image of the paths with s + t
// vertices (Veach 1997, 10.2): on a box with only diffuse surfaces every strategy can sample
// every path, so each strategy's image mean agrees with the MIS-weighted sum over the strategies
// of its length. Each comparison is paired (the difference of the two, run by run, over 32 runs,
// |z| < 4), and both sides and their difference must have a standard error of at most 1 % of the
// mean, so a strategy more than 4 % off cannot pass. Negative control: t = 1 splats scaled by 1.1
// must be rejected at every path length.
#include <algorithm>
#include <map>

#include "bdpt_helpers.h"

using namespace neumann;
using namespace neumann::test;

namespace {

// A diffuse box open at the front whose ceiling is the emitter. The walls stop short of each other
// and the spheres float: where two surfaces meet, the unweighted connection strategies (s, t >= 2)
// have infinite variance (the geometry term 1 / d^2 of two points close to a shared edge), and
// their error bars would mean nothing. The large emitter keeps s = 0 (hitting it by chance) precise.
std::string diffuse_box(int res) {
    return R"({
      "camera": {"position": [0.5, 0.5, -1.3], "look_at": [0.5, 0.5, 0], "fov": 40, "resolution": [)" +
           std::to_string(res) + "," + std::to_string(res) + R"(]},
      "sampler": {"type": "independent"},
      "materials": {"white": {"type": "diffuse", "albedo": 0.75}, "red": {"type": "diffuse", "albedo": [0.7, 0.1, 0.1]},
        "green": {"type": "diffuse", "albedo": [0.1, 0.6, 0.1]}, "grey": {"type": "diffuse", "albedo": 0.5}},
      "shapes": [
        {"type": "quad", "material": "white", "vertices": [[0.05, 0, 0.05], [0.95, 0, 0.05], [0.95, 0, 0.95], [0.05, 0, 0.95]]},
        {"type": "quad", "material": "white", "vertices": [[0.05, 0.05, 1], [0.95, 0.05, 1], [0.95, 0.95, 1], [0.05, 0.95, 1]]},
        {"type": "quad", "material": "red", "vertices": [[0, 0.05, 0.05], [0, 0.05, 0.95], [0, 0.95, 0.95], [0, 0.95, 0.05]]},
        {"type": "quad", "material": "green", "vertices": [[1, 0.05, 0.05], [1, 0.95, 0.05], [1, 0.95, 0.95], [1, 0.05, 0.95]]},
        {"type": "quad", "material": "white", "emission": [3, 2.5, 2],
         "vertices": [[0.05, 1, 0.05], [0.95, 1, 0.05], [0.95, 1, 0.95], [0.05, 1, 0.95]]},
        {"type": "sphere", "center": [0.35, 0.35, 0.6], "radius": 0.18, "material": "grey"},
        {"type": "sphere", "center": [0.7, 0.3, 0.35], "radius": 0.14, "material": "white"}
      ]})";
}

struct Series {
    std::vector<double> v;
    double mean() const { double m = 0; for (double x : v) m += x; return m / double(v.size()); }
    double se() const {
        double m = mean(), q = 0;
        for (double x : v) q += sqr(x - m);
        return std::sqrt(q / double(v.size() - 1) / double(v.size()));
    }
};

double image_mean(const Image& im) {
    double s = 0;
    for (const Spectrum& p : im.pixels) s += p.average();
    return s / double(im.pixels.size());
}

// 32 runs of 12x12 pixels at 160 spp: the noisiest strategy (s = 0 at five vertices, or a connection
// s, t >= 2) keeps its standard error near 0.5-0.7 % of the mean (16 seeds measured).
constexpr int kDepth = 3, kRuns = 32, kRes = 12, kSpp = 160;
constexpr double kMaxRelSe = 0.01, kMaxZ = 4;

// Per path length n, per run: every strategy's unweighted image mean and the weighted sum.
struct Runs {
    std::map<std::pair<int, int>, Series> unweighted;
    std::map<int, Series> weighted_sum;
};

Runs render_runs(const BdptIntegrator& bdpt, const LoadedScene& scene, int spp) {
    Runs out;
    for (int k = 0; k < kRuns; ++k) {
        RenderOptions opt = options_for(scene);
        opt.spp = spp;
        opt.max_depth = kDepth;
        opt.seed = neumann::stat::test_seed(900) + uint64_t(k);
        std::vector<StrategyImage> st;
        RenderResult r = bdpt.render_with_strategies(*scene.scene, opt, st);
        EXPECT_EQ(r.invalid_samples, 0u);
        std::map<int, double> wsum;
        for (const StrategyImage& si : st) {
            out.unweighted[{si.s, si.t}].v.push_back(image_mean(si.unweighted));
            wsum[si.s + si.t] += image_mean(si.weighted);
        }
        for (auto& [n, v] : wsum) out.weighted_sum[n].v.push_back(v);
    }
    return out;
}

// Strategy (s, t) against the weighted sum of its length: the paired difference over the runs.
struct Comparison {
    double z = 0, rel_se = 0, rel_diff = 0;
    bool agrees() const { return std::abs(z) < kMaxZ; }
    bool precise() const { return rel_se <= kMaxRelSe; }
};

Comparison compare(const Runs& r, int s, int t) {
    const Series& u = r.unweighted.at({s, t});
    const Series& w = r.weighted_sum.at(s + t);
    Series d;
    for (size_t k = 0; k < u.v.size(); ++k) d.v.push_back(u.v[k] - w.v[k]);
    Comparison c;
    const double m = w.mean();
    c.z = d.mean() / d.se();
    c.rel_se = std::max({u.se(), w.se(), d.se()}) / m;
    c.rel_diff = d.mean() / m;
    return c;
}

std::string describe(int s, int t, const Comparison& c) {
    return "s " + std::to_string(s) + " t " + std::to_string(t) + ": z " + std::to_string(c.z) + ", off by " +
           std::to_string(100 * c.rel_diff) + " %, rel se " + std::to_string(100 * c.rel_se) + " %";
}

}  // namespace

TEST(BdptStrategies, EveryStrategyAloneConvergesToTheSameImage) {
    auto scene = scene_from_json(diffuse_box(kRes));
    ASSERT_TRUE(scene);
    BdptIntegrator bdpt;
    const Runs r = render_runs(bdpt, scene, kSpp);
    int compared = 0;
    for (const auto& [st, series] : r.unweighted) {
        const auto [s, t] = st;
        if (s + t < 3) continue;
        Comparison c = compare(r, s, t);
        EXPECT_TRUE(c.agrees()) << describe(s, t, c);
        EXPECT_TRUE(c.precise()) << describe(s, t, c) << ": too noisy to be a test";
        ++compared;
    }
    EXPECT_EQ(compared, 3 + 4 + 5);  // n = 3, 4, 5 vertices: s = 0 .. n - 1

    // Negative control: the t = 1 strategies' splats scaled by 1.1 (the weighted sum moves only by
    // the share of t = 1 in it, so the light-tracing strategy stands 4-7 % off). The same
    // comparison must reject it at every path length (|z| 12-36 over 16 seeds), here with a quarter
    // of the samples, which still meets the 1 % bound: fewer samples can only hide an error.
    BdptIntegrator broken;
    broken.test_hooks.splat_scale = 1.1f;
    const Runs b = render_runs(broken, scene, kSpp / 4);
    for (int n = 3; n <= kDepth + 2; ++n) {
        Comparison c = compare(b, n - 1, 1);
        EXPECT_FALSE(c.agrees()) << "splat x1.1 must be rejected, " << describe(n - 1, 1, c);
        EXPECT_TRUE(c.precise()) << describe(n - 1, 1, c);
    }
}
