// Each (s, t) strategy alone, unweighted, estimates the same image of the paths with s + t
// vertices (Veach 1997, 10.2): on a box with only diffuse surfaces every strategy can sample
// every path, so their image means agree with each other and with the MIS-weighted sum, within
// error bars from K = 8 runs. Negative control: t = 1 splats scaled by 1.1 are rejected.
#include "bdpt_helpers.h"

using namespace neumann;
using namespace neumann::test;

namespace {

std::string diffuse_cornell() {
    std::string s = small_cornell("area");
    auto replace = [&](const std::string& a, const std::string& b) { s.replace(s.find(a), a.size(), b); };
    replace(R"({"type": "phong", "diffuse": 0.3, "specular": 0.5, "exponent": 30})", R"({"type": "diffuse", "albedo": 0.5})");
    replace(R"({"type": "dielectric", "ior": 1.5})", R"({"type": "diffuse", "albedo": 0.8})");
    return s;
}

struct Series { std::vector<double> v; double mean() const { double m = 0; for (double x : v) m += x; return m / double(v.size()); }
    double se() const { double m = mean(), q = 0; for (double x : v) q += sqr(x - m); return std::sqrt(q / double(v.size() - 1) / double(v.size())); } };

double image_mean(const Image& im) {
    double s = 0;
    for (const Spectrum& p : im.pixels) s += p.average();
    return s / double(im.pixels.size());
}

// For each path length n: the unweighted strategy means and the weighted sum, per run.
void run(const BdptIntegrator& bdpt, const Scene& scene, int depth, int runs, std::map<std::pair<int, int>, Series>& unweighted,
         std::map<int, Series>& weighted_sum) {
    for (int k = 0; k < runs; ++k) {
        RenderOptions opt;
        opt.spp = 32;
        opt.max_depth = depth;
        opt.seed = 900 + uint64_t(k);
        std::vector<StrategyImage> st;
        RenderResult r = bdpt.render_with_strategies(scene, opt, st);
        EXPECT_EQ(r.invalid_samples, 0u);
        std::map<int, double> wsum;
        for (const StrategyImage& si : st) {
            unweighted[{si.s, si.t}].v.push_back(image_mean(si.unweighted));
            wsum[si.s + si.t] += image_mean(si.weighted);
        }
        for (auto& [n, v] : wsum) weighted_sum[n].v.push_back(v);
    }
}

}  // namespace

TEST(BdptStrategies, EveryStrategyAloneConvergesToTheSameImage) {
    auto scene = scene_from_json(diffuse_cornell());
    ASSERT_TRUE(scene);
    const int depth = 3, runs = 8;
    BdptIntegrator bdpt;
    std::map<std::pair<int, int>, Series> unweighted;
    std::map<int, Series> weighted_sum;
    run(bdpt, *scene, depth, runs, unweighted, weighted_sum);
    int compared = 0;
    for (auto& [st, series] : unweighted) {
        const int n = st.first + st.second;
        if (n < 3) continue;
        const Series& ref = weighted_sum[n];
        double z = (series.mean() - ref.mean()) / std::sqrt(sqr(series.se()) + sqr(ref.se()));
        EXPECT_LT(std::abs(z), 4.0) << "s " << st.first << " t " << st.second << ": " << series.mean() << " vs " << ref.mean();
        EXPECT_LT(series.se(), 0.1 * ref.mean()) << "s " << st.first << " t " << st.second << " too noisy";
        ++compared;
    }
    EXPECT_EQ(compared, 3 + 4 + 5);  // n = 3, 4, 5 vertices: s = 0 .. n - 1

    // Negative control: the t = 1 strategies' splats scaled by 1.1.
    BdptIntegrator broken;
    broken.test_hooks.splat_scale = 1.1f;
    std::map<std::pair<int, int>, Series> bu;
    std::map<int, Series> bw;
    run(broken, *scene, depth, runs, bu, bw);
    int rejected = 0;
    for (int n = 3; n <= 5; ++n) {
        const Series& s1 = bu[{n - 1, 1}];
        const Series& s0 = bw[n];
        double z = (s1.mean() - s0.mean()) / std::sqrt(sqr(s1.se()) + sqr(s0.se()));
        if (std::abs(z) >= 4.0) ++rejected;
    }
    EXPECT_GE(rejected, 1) << "a 10% splat error must show in at least one path length";
}
