#include "integrators/many_lights/lightcuts.h"

#include <algorithm>
#include <chrono>

#include "math/rng.h"

namespace neumann {

namespace {

/// A cluster of the cut: its error bound, its estimate, and its representative's light.
struct CutEntry {
    float bound;
    int32_t node;
    bool directional;
    Spectrum estimate;
    Spectrum rep_value;
};

bool smaller_bound(const CutEntry& a, const CutEntry& b) {
    return a.bound < b.bound || (a.bound == b.bound && a.node < b.node);
}

/// a / b per channel, 0 where b is 0.
Spectrum safe_div(const Spectrum& a, const Spectrum& b) {
    return {b[0] > 0 ? a[0] / b[0] : 0.0f, b[1] > 0 ? a[1] / b[1] : 0.0f, b[2] > 0 ? a[2] / b[2] : 0.0f};
}

}  // namespace

ParamSpec LightcutsIntegrator::params() {
    ParamSpec spec = common_params("points", 4096);
    spec.push_back(float_param("threshold", 0.02f, 0, 1,
                               "largest error bound of a cluster in a cut, relative to the cut's estimate"));
    spec.push_back(int_param("max_cut", 4000, 1, 1 << 20, "most clusters in a cut"));
    return spec;
}

LightcutsIntegrator::LightcutsIntegrator(const ParamSet& p)
    : ManyLightsIntegrator(p), threshold_(p.get_float("threshold")), max_cut_(p.get_int("max_cut")) {}

LightcutsIntegrator::~LightcutsIntegrator() = default;

void LightcutsIntegrator::prepare(const Scene&, const VirtualLightSet& set, const RenderOptions& options,
                                  const PassInfo& pass) const {
    for (const auto& t : trees_) build_ms_ += t->build_ms;
    trees_.clear();
    for (size_t e = 0; e < set.events_end.size(); ++e) {
        const size_t n = set.events_end[e];
        if (n == 0 || (e > 0 && n == set.events_end[e - 1])) continue;
        auto t = std::make_unique<LazyTree>();
        t->count = n;
        t->key = hash_combine(hash_combine(options.seed, 0x6c696768746375ull), hash_combine(uint64_t(uint32_t(pass.first_sample)), e));
        trees_.push_back(std::move(t));
    }
}

const LightTree* LightcutsIntegrator::tree_for(const Scene& scene, const VirtualLightSet& set, size_t count) const {
    for (const auto& t : trees_) {
        if (t->count != count) continue;
        std::call_once(t->once, [&] {
            const auto t0 = std::chrono::steady_clock::now();
            build_light_tree(scene, set, t->count, t->key, t->tree);
            t->build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        });
        return &t->tree;
    }
    return nullptr;
}

void LightcutsIntegrator::add_stats(RenderResult& result, const GatherCounters& total) const {
    for (const auto& t : trees_) build_ms_ += t->build_ms;
    trees_.clear();
    result.extra_stats.emplace_back("mean_cut_size",
                                    total.receivers ? double(total.cut_nodes) / double(total.receivers) : 0.0);
    result.extra_stats.emplace_back("cuts_at_max_cut",
                                    total.receivers ? double(total.full_cuts) / double(total.receivers) : 0.0);
    result.extra_stats.emplace_back("light_tree_build_ms", build_ms_);
    build_ms_ = 0;
}

Spectrum LightcutsIntegrator::gather(const Scene& scene, const VirtualLightSet& set, const SurfaceHit& x,
                                     const SurfaceBsdf& bx, const Vec3f& wo, int max_events, PathCounters& counters,
                                     GatherCounters& gc) const {
    ++gc.receivers;
    const size_t n = set.usable(max_events);
    if (n == 0) return {};
    const LightTree* tree = tree_for(scene, set, n);
    if (!tree) return {};
    const ReceiverBound rb(x, bx, wo);
    thread_local std::vector<CutEntry> heap;
    heap.clear();
    Spectrum exact(0.0f), total(0.0f);
    int cut = 0;
    // The light of one light of the set at x, shadowed.
    auto light_value = [&](uint32_t li) -> Spectrum {
        Ray shadow;
        const Spectrum c = connect_unshadowed(scene, set, set.lights[li], x, bx, wo, clamp_, shadow);
        if (c.is_black()) return {};
        ++gc.shadow_rays;
        ++counters.rays;
        return scene.occluded(shadow) ? Spectrum() : c;
    };
    // Puts a cluster into the cut: a single light is exact, a larger cluster is its
    // representative's light times the cluster's intensity over the representative's.
    auto add = [&](int32_t index, bool directional, const Spectrum& rep_value) {
        const LightTreeNode& nd = tree->nodes[size_t(index)];
        ++cut;
        if (nd.left < 0) {
            exact += rep_value;
            total += rep_value;
            return;
        }
        const Spectrum estimate = safe_div(rep_value, nd.rep_intensity) * nd.intensity;
        total += estimate;
        heap.push_back({cluster_bound(nd, directional, rb, clamp_), index, directional, estimate, rep_value});
        std::push_heap(heap.begin(), heap.end(), smaller_bound);
    };
    if (tree->positional_root >= 0)
        add(tree->positional_root, false, light_value(tree->nodes[size_t(tree->positional_root)].rep));
    if (tree->directional_root >= 0)
        add(tree->directional_root, true, light_value(tree->nodes[size_t(tree->directional_root)].rep));
    while (!heap.empty() && cut < max_cut_) {
        if (!(heap.front().bound > threshold_ * total.average())) break;
        std::pop_heap(heap.begin(), heap.end(), smaller_bound);
        const CutEntry e = heap.back();
        heap.pop_back();
        total = total - e.estimate;
        --cut;
        const LightTreeNode& nd = tree->nodes[size_t(e.node)];
        for (const int32_t child : {nd.left, nd.right}) {
            // One child shares the parent's representative: its light is known already.
            const uint32_t rep = tree->nodes[size_t(child)].rep;
            add(child, e.directional, rep == nd.rep ? e.rep_value : light_value(rep));
        }
    }
    Spectrum sum = exact;
    for (const CutEntry& e : heap) sum += e.estimate;
    gc.cut_nodes += uint64_t(cut);
    if (cut >= max_cut_ && !heap.empty() && heap.front().bound > threshold_ * total.average()) ++gc.full_cuts;
    return sum;
}

}  // namespace neumann
