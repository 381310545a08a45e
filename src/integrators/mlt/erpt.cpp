#include "integrators/mlt/erpt.h"

#include <atomic>
#include <cmath>

#include "core/parallel.h"
#include "integrators/mlt/pssmlt.h"
#include "integrators/splat_recorder.h"
#include "samplers/sampler.h"

namespace neumann {

ParamSpec ErptIntegrator::params() {
    return {
        int_param("chain_length", 64, 1, 1 << 20, "mutations of each energy-redistribution chain"),
        int_param("bootstrap", 100000, 1, 1 << 26, "independent samples that estimate the mean energy, which sets the deposit"),
        string_param("small_step", "exponential", "the mutation: Kelemen's exponential perturbation or a Gaussian",
                     {"exponential", "gaussian"}),
        float_param("sigma", 1.0f / 64, 1e-5f, 0.5f,
                    "step size: the largest exponential step (the smallest is 1/64 of it) or the Gaussian's sigma"),
        sample_weights_param(),
    };
}

ErptIntegrator::ErptIntegrator(const ParamSet& p)
    : chain_length_(p.get_int("chain_length")), bootstrap_(p.get_int("bootstrap")), weights_(read_sample_weights(p)) {
    small_.kind = p.get_string("small_step") == "gaussian" ? SmallStep::Gaussian : SmallStep::Exponential;
    small_.size = p.get_float("sigma");
}

namespace {
uint64_t erpt_key(uint64_t seed) { return hash_combine(seed, 0x65727074ull); }
uint64_t sample_key(int x, int y, int index) {
    return hash_combine((uint64_t(uint32_t(y)) << 32) | uint32_t(x), uint64_t(uint32_t(index)));
}
}  // namespace

RenderResult ErptIntegrator::render(const Scene& scene, const RenderOptions& options) const {
    // The deposit: the mean energy of a sample, so that a pixel sample makes one mutation on
    // average and --spp N means N mutations per pixel. Any fixed deposit gives the same expected
    // image; this one is estimated once, in index order, from samples of a stream of its own.
    const int64_t n = bootstrap_;
    constexpr int64_t chunk = 256;
    std::vector<double> sums(size_t((n + chunk - 1) / chunk), 0.0);
    std::atomic<bool> stop{false};
    parallel_for(0, int64_t(sums.size()), [&](int64_t c) {
        if (stop.load() || (options.cancel && options.cancel->load())) { stop = true; return; }
        PathSample s;
        uint64_t rays = 0;
        for (int64_t i = c * chunk; i < std::min(n, (c + 1) * chunk); ++i) {
            MetropolisStreams st(hash_combine(erpt_key(options.seed), 0x626f6f74ull), uint64_t(i), small_);
            st.start();
            s.clear();
            evaluate_bdpt_sample(scene, std::max(0, options.max_depth), st, s, rays, weights_);
            if (std::isfinite(s.f)) sums[size_t(c)] += s.f;
        }
    });
    // Every rank of a distributed render estimates the deposit: all stop if any was interrupted.
    if (any_rank(options.group, stop.load())) {
        RenderResult r;
        r.cancelled = true;
        const CropWindow w = render_window(options.crop, scene.camera.width(), scene.camera.height());
        r.image = Image(w.width(), w.height());
        return r;
    }
    double total = 0;
    for (double v : sums) total += v;
    deposit_ = total / double(n);
    counts_.assign(size_t(max_thread_index()) + 1, Counts{});
    RenderResult r = PixelIntegrator::render(scene, options);
    Counts all;
    for (const Counts& c : counts_) { all.proposed += c.proposed; all.accepted += c.accepted; all.chains += c.chains; }
    if (distributed(options.group)) {
        // Each rank ran the chains of its own pixels.
        uint64_t v[3] = {all.proposed, all.accepted, all.chains};
        options.group->sum_to_root(v, 3);
        all = {v[0], v[1], v[2]};
    }
    if (!options.crop.empty())
        r.warnings.push_back("erpt with a crop: its chains start inside the window only, which biases pixels near its edges");
    if (options.layers.any()) r.warnings.push_back("erpt writes no extra layers (--aov)");
    r.extra_stats.push_back({"deposit", deposit_});
    r.extra_stats.push_back({"bootstrap_samples", double(n)});
    r.extra_stats.push_back({"chains", double(all.chains)});
    r.extra_stats.push_back({"mutations", double(all.proposed)});
    r.extra_stats.push_back({"acceptance_small", all.proposed ? double(all.accepted) / double(all.proposed) : 0.0});
    return r;
}

// The deposit is estimated again by the resumed render (the same samples give the same value);
// the counts of the passes before the checkpoint carry over.
void ErptIntegrator::save_state(StateWriter& w) const {
    Counts all;
    for (const Counts& c : counts_) { all.proposed += c.proposed; all.accepted += c.accepted; all.chains += c.chains; }
    w.tag("erpt");
    w.put(deposit_);
    w.put(all);
}

bool ErptIntegrator::load_state(StateReader& r) const {
    if (!r.expect("erpt") || r.get<double>() != deposit_) return false;
    counts_[0] = r.get<Counts>();
    return r.ok();
}

Spectrum ErptIntegrator::sample_pixel(int x, int y, int index, Sampler& sampler, PixelContext& ctx) const {
    if (!(deposit_ > 0)) return {};
    const Scene& scene = ctx.scene;
    const int max_depth = std::max(0, ctx.options.max_depth);
    const float W = float(scene.camera.width()), H = float(scene.camera.height());
    // The seed: a BDPT sample whose raster position is stratified in the pixel by the pixel sampler.
    const Vec2f u = sampler.get_pixel_2d();
    const uint64_t key = sample_key(x, y, index);
    auto start = [&](MetropolisStreams& st, PathSample& s) {
        st.camera.preset(0, std::min((float(x) + u.x) / W, one_minus_epsilon));
        st.camera.preset(1, std::min((float(y) + u.y) / H, one_minus_epsilon));
        st.start();
        s.clear();
        evaluate_bdpt_sample(scene, max_depth, st, s, ctx.counters.rays, weights_);
        st.accept();
    };
    thread_local PathSample seed, current, proposal;
    {
        MetropolisStreams st(erpt_key(ctx.options.seed), key, small_);
        start(st, seed);
        if (!std::isfinite(seed.f)) { ++ctx.counters.invalid; return {}; }
        if (!(seed.f > 0)) return {};
        const double chains_real = double(seed.f) / (double(chain_length_) * deposit_);
        const int64_t chains = int64_t(chains_real + double(st.rng().next_float()));
        const double e = deposit_ * test_deposit_scale;
        auto deposit = [&](const PathSample& s, double w) {
            if (!(w > 0) || !(s.f > 0)) return;
            const float scale = float(w * e / double(s.f));
            for (const PathContribution& c : s.contributions) ctx.splats.add(c.raster, c.L * scale);
        };
        Counts& counts = counts_[size_t(this_thread_index())];
        counts.chains += uint64_t(std::max<int64_t>(chains, 0));
        for (int64_t c = 0; c < chains; ++c) {
            // Every chain starts from the seed (made again from its key) and then moves on its own.
            MetropolisStreams chain(erpt_key(ctx.options.seed), key, small_);
            start(chain, current);
            chain.rekey(hash_combine(erpt_key(ctx.options.seed), key), uint64_t(c));
            double pending = 0;
            for (int m = 0; m < chain_length_; ++m) {
                chain.propose(false);
                chain.start();
                proposal.clear();
                evaluate_bdpt_sample(scene, max_depth, chain, proposal, ctx.counters.rays, weights_);
                if (!std::isfinite(proposal.f)) { ++ctx.counters.invalid; proposal.clear(); }
                const double a = std::min(1.0, double(proposal.f) / double(current.f));
                deposit(proposal, a);
                pending += 1 - a;
                ++counts.proposed;
                if (a > 0 && chain.rng().next_float() < a) {
                    ++counts.accepted;
                    deposit(current, pending);
                    pending = 0;
                    std::swap(current, proposal);
                    chain.accept();
                } else {
                    chain.reject();
                }
            }
            deposit(current, pending);
        }
    }
    return {};
}

}  // namespace neumann
