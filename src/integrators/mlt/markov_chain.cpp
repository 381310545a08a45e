#include "integrators/mlt/markov_chain.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>

#include "core/parallel.h"
#include "core/process_group.h"
#include "core/state_io.h"
#include "integrators/pass_planner.h"

namespace neumann {

ParamSpec markov_chain_params() {
    return {
        int_param("bootstrap", 100000, 1, 1 << 26,
                  "independent samples per target function that estimate its normalisation b and seed the chains"),
        int_param("chains", 1024, 1, 1 << 20, "Markov chains in all (the image does not depend on the threads)"),
        float_param("p_large", 0.3f, 0.0f, 1.0f, "probability that a mutation is a large step (a fresh, independent sample)"),
        string_param("small_step", "exponential", "the small step: Kelemen's exponential perturbation or a Gaussian",
                     {"exponential", "gaussian"}),
        float_param("sigma", 1.0f / 64, 1e-5f, 0.5f,
                    "small step size: the largest exponential step (the smallest is 1/64 of it) or the Gaussian's sigma"),
    };
}

ChainSettings read_chain_settings(const ParamSet& p) {
    ChainSettings s;
    s.bootstrap = p.get_int("bootstrap");
    s.chains = p.get_int("chains");
    s.p_large = p.get_float("p_large");
    s.small.kind = p.get_string("small_step") == "gaussian" ? SmallStep::Gaussian : SmallStep::Exponential;
    s.small.size = p.get_float("sigma");
    return s;
}

namespace {

// Splats are summed as integers in units of 2^-28: integer addition is associative, so the image
// does not depend on which thread adds first, and the rounding (2^-29 at most per splat) is far
// below the noise of any render.
constexpr double fixed_point = 268435456.0;  // 2^28

struct ChainCounters {
    uint64_t proposed[2] = {0, 0}, accepted[2] = {0, 0};  // [0] small steps, [1] large steps
    double large_f = 0, large_f2 = 0;  // sums of f and f^2 over large-step proposals
    uint64_t large_n = 0;
    uint64_t rays = 0, invalid = 0, mutations = 0;
    void add(const ChainCounters& o) {
        for (int i = 0; i < 2; ++i) { proposed[i] += o.proposed[i]; accepted[i] += o.accepted[i]; }
        large_f += o.large_f;
        large_f2 += o.large_f2;
        large_n += o.large_n;
        rays += o.rays;
        invalid += o.invalid;
        mutations += o.mutations;
    }
};

struct Chain {
    int target = 0;
    std::unique_ptr<MetropolisStreams> streams;
    PathSample current, proposal;
    double current_weight = 0;  // sum of (1 - a) since current became the state, not yet splatted
    PathSample saved_current;   // current and current_weight when the pass began
    double saved_weight = 0;
    ChainCounters counts;       // since the start, in the chain's own order (so b's sums do
                                // not depend on how passes split the work)
    ChainCounters saved_counts;
};

uint64_t bootstrap_key(uint64_t seed, int target) { return hash_combine(seed, 0x626f6f74ull + uint64_t(target)); }
uint64_t chain_key(uint64_t seed) { return hash_combine(seed, 0x636861696eull); }

/// Chains per target in proportion to b (largest remainders), at least one for each target that
/// has any contribution.
std::vector<int> allocate_chains(const std::vector<double>& b, int chains) {
    const int T = int(b.size());
    std::vector<int> n(size_t(T), 0);
    double total = 0;
    int positive = 0;
    for (double v : b) { total += v; positive += v > 0; }
    if (!(total > 0)) return n;
    chains = std::max(chains, positive);
    std::vector<double> rem(size_t(T), -1);
    int given = 0;
    for (int k = 0; k < T; ++k) {
        if (!(b[size_t(k)] > 0)) continue;
        const double share = double(chains - positive) * b[size_t(k)] / total;
        n[size_t(k)] = 1 + int(share);
        rem[size_t(k)] = share - std::floor(share);
        given += n[size_t(k)];
    }
    while (given < chains) {
        int best = 0;
        for (int k = 1; k < T; ++k)
            if (rem[size_t(k)] > rem[size_t(best)]) best = k;
        ++n[size_t(best)];
        rem[size_t(best)] = -1;
        ++given;
    }
    return n;
}

}  // namespace

RenderResult MarkovChainIntegrator::render(const Scene& scene, const RenderOptions& options) const {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(clock::now() - start).count(); };
    auto cancelled = [&] { return options.cancel && options.cancel->load(std::memory_order_relaxed); };

    const int W = scene.camera.width(), H = scene.camera.height();
    const int64_t A = int64_t(W) * H;
    const CropWindow window = render_window(options.crop, W, H);
    const int T = std::max(1, target_count(options));
    const ChainSettings& cs = settings_;
    RenderResult result;
    if (options.clamp > 0) result.warnings.push_back(std::string(name()) + " ignores --clamp: a Metropolis chain's splats are not samples");
    if (options.layers.any()) result.warnings.push_back(std::string(name()) + " writes no extra layers (--aov)");
    std::vector<uint64_t> thread_rays(size_t(max_thread_index()) + 1, 0);

    const int64_t N = cs.bootstrap;
    std::vector<double> boot_f(size_t(T), 0), boot_f2(size_t(T), 0);  // sums of f and f^2 of the bootstrap
    std::vector<int> per_target;                                         // chains per target
    std::vector<Chain> chains;
    std::vector<std::vector<int64_t>> sums(static_cast<size_t>(T));    // splat sums per target
    int spp_done = 0;
    std::atomic<bool> interrupted{false};
    std::atomic<uint64_t> boot_invalid{0};

    // A checkpoint's state, in this order: what the bootstrap gave, the chains, the sums.
    auto save = [&] {
        StateWriter w;
        w.tag("markov-chains");
        w.put(int32_t(spp_done));
        w.put(N);
        w.put_vector(boot_f);
        w.put_vector(boot_f2);
        w.put_vector(per_target);
        for (const Chain& ch : chains) {
            ch.streams->save(w);
            w.put_vector(ch.current.contributions);
            w.put(ch.current.f);
            w.put(ch.current_weight);
            w.put(ch.counts);
        }
        for (const auto& v : sums) w.put_vector(v);
        uint64_t rays = 0;
        for (uint64_t r : thread_rays) rays += r;
        w.put(rays);
        options.checkpoint->write(w.take(), spp_done);
    };
    if (options.resume) {
        StateReader r(*options.resume);
        r.expect("markov-chains");
        spp_done = r.get<int32_t>();
        const bool same_bootstrap = r.get<int64_t>() == N;
        r.get_vector(boot_f);
        r.get_vector(boot_f2);
        r.get_vector(per_target);
        bool ok = r.ok() && same_bootstrap && boot_f.size() == size_t(T) && boot_f2.size() == size_t(T) &&
                  per_target.size() == size_t(T);
        for (int k = 0; ok && k < T; ++k)
            for (int j = 0; ok && j < per_target[size_t(k)]; ++j) {
                Chain& ch = chains.emplace_back();
                ch.target = k;
                ch.streams = std::make_unique<MetropolisStreams>(0, 0, cs.small);
                ok = ch.streams->load(r) && r.get_vector(ch.current.contributions);
                ch.current.f = r.get<float>();
                ch.current_weight = r.get<double>();
                ch.counts = r.get<ChainCounters>();
                ok = ok && r.ok();
            }
        for (int k = 0; ok && k < T; ++k) ok = r.get_vector(sums[size_t(k)]) && (sums[size_t(k)].empty() || sums[size_t(k)].size() == size_t(A) * 3);
        thread_rays[0] = r.get<uint64_t>();
        if (!ok || !r.ok() || !r.at_end() || spp_done < 0) {
            result.error = "the checkpoint's state does not fit this render";
            result.image = Image(window.width(), window.height());
            return result;
        }
    } else {
        // Bootstrap: independent samples of every target, each from the stream keyed by its index.
    // Bootstrap: independent samples of every target, each from the stream keyed by its index.
        std::vector<std::vector<float>> boot(size_t(T), std::vector<float>(size_t(N), 0.0f));
        constexpr int64_t chunk = 256;
        const int64_t chunks_per_target = (N + chunk - 1) / chunk;
        parallel_for(0, T * chunks_per_target, [&](int64_t c) {
            if (interrupted.load(std::memory_order_relaxed)) return;
            if (cancelled()) { interrupted.store(true); return; }
            const int k = int(c / chunks_per_target);
            const int64_t i0 = (c % chunks_per_target) * chunk, i1 = std::min(N, i0 + chunk);
            PathSample sample;
            uint64_t& rays = thread_rays[size_t(this_thread_index())];
            for (int64_t i = i0; i < i1; ++i) {
                MetropolisStreams streams(bootstrap_key(options.seed, k), uint64_t(i), cs.small);
                streams.start();
                sample.clear();
                evaluate(scene, options, k, streams, sample, rays);
                if (!std::isfinite(sample.f)) { boot_invalid.fetch_add(1); sample.f = 0; }
                boot[size_t(k)][size_t(i)] = sample.f;
            }
        });
        // Every rank of a distributed render runs the bootstrap: all stop if any was interrupted.
        if (any_rank(options.group, interrupted.load())) {
            result.cancelled = true;
            result.image = Image(window.width(), window.height());
            result.seconds = elapsed();
            return result;
        }
        std::vector<double> b(size_t(T), 0);
        for (int k = 0; k < T; ++k) {
            for (float f : boot[size_t(k)]) { boot_f[size_t(k)] += f; boot_f2[size_t(k)] += double(f) * f; }
            b[size_t(k)] = boot_f[size_t(k)] / double(N);
        }

        // Chains per target, each starting from a bootstrap sample chosen in proportion to its f, so
        // that a chain starts close to its stationary distribution.
        per_target = allocate_chains(b, cs.chains);
        for (int k = 0; k < T; ++k)
            for (int j = 0; j < per_target[size_t(k)]; ++j) chains.emplace_back().target = k;
        std::vector<std::vector<double>> cdf(static_cast<size_t>(T));
        for (int k = 0; k < T; ++k) {
            if (per_target[size_t(k)] == 0) continue;
            std::vector<double>& c = cdf[size_t(k)];
            c.resize(size_t(N));
            double run = 0;
            for (int64_t i = 0; i < N; ++i) c[size_t(i)] = run += boot[size_t(k)][size_t(i)];
        }
        parallel_for(0, int64_t(chains.size()), [&](int64_t j) {
            Chain& ch = chains[size_t(j)];
            const std::vector<double>& c = cdf[size_t(ch.target)];
            Pcg32 pick = Pcg32::stream(options.seed, uint64_t(j), 0x7374617274ull);
            const double u = pick.next_double() * c.back();
            const int64_t i = std::min<int64_t>(N - 1, std::upper_bound(c.begin(), c.end(), u) - c.begin());
            ch.streams = std::make_unique<MetropolisStreams>(bootstrap_key(options.seed, ch.target), uint64_t(i), cs.small);
            ch.streams->start();
            evaluate(scene, options, ch.target, *ch.streams, ch.current, thread_rays[size_t(this_thread_index())]);
            if (!std::isfinite(ch.current.f)) ch.current.clear();
            ch.streams->accept();
            ch.streams->rekey(chain_key(options.seed), uint64_t(j));
        });
        boot.clear();
        cdf.clear();
        for (int k = 0; k < T; ++k)
            if (per_target[size_t(k)] > 0) sums[size_t(k)].assign(size_t(A) * 3, 0);
    }
    const int64_t C = int64_t(chains.size());

    // A state's splat with weight `weight`, as integers: add(index 3 p + channel, value).
    auto splat_values = [&](const PathSample& s, double weight, auto&& add) {
        if (!(weight > 0) || !(s.f > 0)) return;
        const double scale = weight / double(s.f) * fixed_point;
        for (const PathContribution& c : s.contributions) {
            if (!(c.raster.x >= 0) || !(c.raster.y >= 0) || !(c.raster.x < float(W)) || !(c.raster.y < float(H))) continue;
            const size_t p = size_t(int(c.raster.y)) * size_t(W) + size_t(int(c.raster.x));
            for (int q = 0; q < 3; ++q) {
                const double v = double(c.L[q]) * scale;
                if (!(v > 0) || !(v < 1e17)) continue;
                add(3 * p + size_t(q), int64_t(v + 0.5));
            }
        }
    };
    auto splat = [&](const PathSample& s, double weight, int k) {
        int64_t* acc = sums[size_t(k)].data();
        splat_values(s, weight, [acc](size_t i, int64_t v) {
            std::atomic_ref<int64_t>(acc[i]).fetch_add(v, std::memory_order_relaxed);
        });
    };

    // The image as it stands, changing nothing: b from the bootstrap and the chains' large steps
    // so far, each target's sums with what its chains' current states have gathered and not yet
    // splatted (that is splatted once, when a state is replaced, so that the split into passes
    // changes no rounding). Pixel = b_k A / M_k times target k's sums, summed over the targets.
    ChainCounters totals;
    double b_total = 0, var_b = 0;
    auto develop = [&]() -> Image {
        totals = {};
        std::vector<uint64_t> target_mutations(size_t(T), 0), samples_b(size_t(T), 0);
        std::vector<double> f_sum = boot_f, f2_sum = boot_f2;
        for (const Chain& ch : chains) {
            totals.add(ch.counts);
            target_mutations[size_t(ch.target)] += ch.counts.mutations;
            // Large steps are independent samples of the target: they refine its b.
            f_sum[size_t(ch.target)] += ch.counts.large_f;
            f2_sum[size_t(ch.target)] += ch.counts.large_f2;
            samples_b[size_t(ch.target)] += ch.counts.large_n;
        }
        // What the current states would add, kept apart (a few per chain) instead of in a copy of
        // every target's sums: (target k, index i) -> integer, in the order the pixels are read.
        struct Pending { size_t key; int64_t value; };  // key = i T + k
        std::vector<Pending> pending;
        for (const Chain& ch : chains)
            splat_values(ch.current, ch.current_weight, [&](size_t i, int64_t v) {
                pending.push_back({i * size_t(T) + size_t(ch.target), v});
            });
        std::sort(pending.begin(), pending.end(), [](const Pending& a, const Pending& b) { return a.key < b.key; });
        b_total = var_b = 0;
        std::vector<double> scale(static_cast<size_t>(T), 0.0);
        for (int k = 0; k < T; ++k) {
            const double nk = double(N) + double(samples_b[size_t(k)]);
            const double raw = f_sum[size_t(k)] / nk;
            const double var = std::max(0.0, f2_sum[size_t(k)] / nk - raw * raw);
            const double mean = raw * test_hooks.normalisation_scale;
            b_total += mean;
            var_b += var / nk;
            if (target_mutations[size_t(k)] > 0)
                scale[size_t(k)] = mean * double(A) / double(target_mutations[size_t(k)]) / fixed_point;
        }
        Image img(window.width(), window.height());
        auto next = pending.begin();
        for (int y = window.y0; y < window.y1; ++y) {
            // Pending values of rows above the window, or left of it in this row, are not read.
            const size_t row_start = (size_t(y) * size_t(W) + size_t(window.x0)) * 3 * size_t(T);
            while (next != pending.end() && next->key < row_start) ++next;
            for (int x = window.x0; x < window.x1; ++x) {
                const size_t p = size_t(y) * size_t(W) + size_t(x);
                double v[3] = {0, 0, 0};
                for (int q = 0; q < 3; ++q)
                    for (int k = 0; k < T; ++k) {
                        const size_t key = (3 * p + size_t(q)) * size_t(T) + size_t(k);
                        int64_t n = scale[size_t(k)] > 0 ? sums[size_t(k)][3 * p + size_t(q)] : 0;
                        for (; next != pending.end() && next->key == key; ++next) n += next->value;
                        if (scale[size_t(k)] > 0) v[q] += scale[size_t(k)] * double(n);
                    }
                img.at(x - window.x0, y - window.y0) = Spectrum(float(v[0]), float(v[1]), float(v[2]));
            }
        }
        return img;
    };

    // A distributed render: every rank ran the same bootstrap; chain j mutates on rank
    // j % ranks, and rank 0 adds up the integer sums (exactly) and takes the other ranks' chains.
    const ProcessGroup* group = distributed(options.group) ? options.group : nullptr;
    const int rank = group ? group->rank() : 0, ranks = group ? group->size() : 1;
    const int64_t owned_chains = C > rank ? (C - rank + ranks - 1) / ranks : 0;

    PassPlanner planner(options, 4096);
    double last_checkpoint_s = 0;
    if (C == 0) spp_done = planner.unbounded() ? 1 : planner.target();  // nothing to see: a black image
    std::vector<std::vector<int64_t>> saved;
    while (C > 0) {
        const int n = decide_next_pass(planner, options, spp_done, elapsed(), cancelled());
        if (n == 0) break;
        if (n < 0) { result.cancelled = true; break; }
        const auto pass_start = clock::now();
        if (options.cancel) {
            // An interrupted pass leaves no trace: the sums and what each chain has not yet splatted.
            saved = sums;
            for (Chain& ch : chains) {
                ch.saved_current = ch.current;
                ch.saved_weight = ch.current_weight;
                ch.saved_counts = ch.counts;
            }
        }
        // Mutation i of the render belongs to chain i mod C: how passes split the work changes no
        // chain's share.
        const int64_t before = int64_t(spp_done) * A, after = int64_t(spp_done + n) * A;
        auto share = [C](int64_t mutations, int64_t j) { return (mutations + C - 1 - j) / C; };
        parallel_for(0, owned_chains, [&](int64_t k) {
            const int64_t j = rank + k * ranks;
            Chain& ch = chains[size_t(j)];
            MetropolisStreams& st = *ch.streams;
            ChainCounters& cnt = ch.counts;
            const int64_t steps = share(after, j) - share(before, j);
            for (int64_t m = 0; m < steps; ++m) {
                if ((m & 63) == 0 && (interrupted.load(std::memory_order_relaxed) || cancelled())) {
                    interrupted.store(true);
                    return;
                }
                const bool large = st.rng().next_float() < cs.p_large;
                st.propose(large);
                st.start();
                ch.proposal.clear();
                evaluate(scene, options, ch.target, st, ch.proposal, cnt.rays);
                if (!std::isfinite(ch.proposal.f)) { ++cnt.invalid; ch.proposal.clear(); }
                const float f = ch.proposal.f;
                if (large) { cnt.large_f += f; cnt.large_f2 += double(f) * f; ++cnt.large_n; }
                const double a = ch.current.f > 0 ? std::min(1.0, double(f) / double(ch.current.f)) : 1.0;
                // Expected values: the proposal with weight a now, the current state with 1 - a,
                // gathered until it is replaced.
                splat(ch.proposal, a, ch.target);
                ch.current_weight += 1 - a;
                ++cnt.proposed[large];
                ++cnt.mutations;
                if (a > 0 && st.rng().next_float() < a) {
                    splat(ch.current, ch.current_weight, ch.target);
                    std::swap(ch.current, ch.proposal);
                    ch.current_weight = 0;
                    st.accept();
                    ++cnt.accepted[large];
                } else {
                    st.reject();
                }
            }
        });
        // A pass interrupted on any rank is dropped on all.
        if (any_rank(group, interrupted.load())) {
            if (options.cancel) {
                sums = std::move(saved);
                for (Chain& ch : chains) {
                    ch.current = ch.saved_current;
                    ch.current_weight = ch.saved_weight;
                    ch.counts = ch.saved_counts;
                }
            }
            result.cancelled = true;
            break;
        }
        spp_done += n;
        planner.finished(n, std::chrono::duration<double>(clock::now() - pass_start).count());
        const RenderProgress p = make_progress(options, elapsed(), spp_done, spp_done, double(A), {});
        if (options.progress) options.progress(p);
        if (options.checkpoint && options.checkpoint->every_s > 0 && elapsed() - last_checkpoint_s >= options.checkpoint->every_s) {
            save();
            last_checkpoint_s = elapsed();
        }
        if (options.pass_finished) options.pass_finished(p, develop);
    }

    if (options.checkpoint) save();  // at the end, and after Ctrl-C (the finished passes)
    if (group) {
        // What develop reads of each chain: its counters and the state it has not yet splatted.
        StateWriter w;
        if (rank != 0)
            for (int64_t j = rank; j < C; j += ranks) {
                const Chain& ch = chains[size_t(j)];
                w.put(j);
                w.put(ch.counts);
                w.put_vector(ch.current.contributions);
                w.put(ch.current.f);
                w.put(ch.current_weight);
            }
        const std::vector<std::string> parts = group->gather(w.bytes());
        for (size_t from = 1; from < parts.size(); ++from) {
            StateReader r(parts[from]);
            while (r.ok() && !r.at_end()) {
                const int64_t j = r.get<int64_t>();
                if (!r.ok() || j < 0 || j >= C || j % ranks != int64_t(from)) { r.fail(); break; }
                Chain& ch = chains[size_t(j)];
                ch.counts = r.get<ChainCounters>();
                r.get_vector(ch.current.contributions);
                ch.current.f = r.get<float>();
                ch.current_weight = r.get<double>();
            }
            if (!r.ok()) result.error = "a rank sent chains that do not fit this render";
        }
        for (auto& v : sums)
            if (!v.empty()) group->sum_to_root(v.data(), v.size());
    }
    result.image = develop();
    result.spp = spp_done;
    result.seconds = elapsed();
    result.samples = totals.mutations;
    result.rays = totals.rays;
    for (uint64_t r : thread_rays) result.rays += r;
    result.invalid_samples = totals.invalid + boot_invalid.load();
    auto rate = [](uint64_t a, uint64_t p) { return p > 0 ? double(a) / double(p) : 0.0; };
    result.extra_stats = {
        {"bootstrap_samples", double(N) * T},
        {"chains", double(C)},
        {"mutations", double(totals.mutations)},
        {"acceptance_small", rate(totals.accepted[0], totals.proposed[0])},
        {"acceptance_large", rate(totals.accepted[1], totals.proposed[1])},
        {"large_steps", double(totals.proposed[1])},
        {"normalisation_b", b_total},
        {"normalisation_relative_error", b_total > 0 ? std::sqrt(var_b) / b_total : 0.0},
    };
    return result;
}

}  // namespace neumann
