// The render drivers' distributed path without MPI (docs/distributed.md): ranks simulated by
// threads of this process, each with its own integrator, scene and task arena, exchanging through
// a ProcessGroup of shared slots. Every integrator's rank-0 image must be the one-process image
// bit for bit; tests/app/mpi_render_test.cpp does the same through mpirun.
#include <oneapi/tbb/task_arena.h>

#include <atomic>
#include <barrier>
#include <cstring>
#include <thread>

#include "core/process_group.h"
#include "render_helpers.h"

using namespace neumann;
using namespace neumann::test;

namespace {

/// What the simulated ranks share: a slot of bytes per rank and a barrier.
struct Exchange {
    explicit Exchange(int n) : slots(size_t(n)), barrier(n) {}
    std::vector<std::string> slots;
    std::barrier<> barrier;
};

/// One rank's view: every collective puts this rank's bytes in its slot, waits for all, reads
/// every slot, and waits again before a slot may be written anew.
class ThreadGroup final : public ProcessGroup {
  public:
    ThreadGroup(Exchange& ex, int rank) : ex_(ex), rank_(rank) {}
    int rank() const override { return rank_; }
    int size() const override { return int(ex_.slots.size()); }

    int broadcast(int value) const override {
        int out = 0;
        exchange(bytes_of(value), [&](const std::vector<std::string>& all) { std::memcpy(&out, all[0].data(), sizeof out); });
        return out;
    }
    std::vector<std::string> gather(const std::string& bytes) const override {
        std::vector<std::string> out;
        exchange(bytes, [&](const std::vector<std::string>& all) {
            if (rank_ == 0) out = all;
        });
        return out;
    }
    bool any(bool flag) const override {
        bool out = false;
        exchange(std::string(1, flag ? '1' : '0'), [&](const std::vector<std::string>& all) {
            for (const std::string& s : all) out |= s == "1";
        });
        return out;
    }
    double max(double value) const override {
        double out = value;
        exchange(bytes_of(value), [&](const std::vector<std::string>& all) {
            for (const std::string& s : all) {
                double v;
                std::memcpy(&v, s.data(), sizeof v);
                out = std::max(out, v);
            }
        });
        return out;
    }
    void sum_to_root(uint64_t* v, size_t n) const override { sum(v, n); }
    void sum_to_root(int64_t* v, size_t n) const override { sum(v, n); }

  private:
    template <class T>
    static std::string bytes_of(const T& v) { return std::string(reinterpret_cast<const char*>(&v), sizeof v); }
    template <class T>
    void sum(T* v, size_t n) const {
        exchange(std::string(reinterpret_cast<const char*>(v), n * sizeof(T)), [&](const std::vector<std::string>& all) {
            if (rank_ != 0) return;
            for (size_t r = 1; r < all.size(); ++r) {
                EXPECT_EQ(all[r].size(), n * sizeof(T));
                const T* o = reinterpret_cast<const T*>(all[r].data());
                for (size_t i = 0; i < n; ++i) v[i] += o[i];
            }
        });
    }
    template <class F>
    void exchange(const std::string& mine, F&& read) const {
        ex_.slots[size_t(rank_)] = mine;
        ex_.barrier.arrive_and_wait();
        read(ex_.slots);
        ex_.barrier.arrive_and_wait();
    }
    Exchange& ex_;
    int rank_;
};

RenderOptions options(const LoadedScene& scene) {
    RenderOptions opt = options_for(scene);
    opt.spp = 5;
    opt.seed = 11;
    opt.max_depth = 5;
    return opt;
}

/// Rank 0's result of `ranks` simulated ranks, each on two threads of its own; ranks 1.. add
/// other_seed to the seed (the negative control); cancel_rank (if >= 0) has Ctrl-C pressed before
/// it starts.
RenderResult render_distributed(const std::string& name, int ranks, const LayerRequest& layers = {}, uint64_t other_seed = 0,
                                int cancel_rank = -1) {
    std::atomic<bool> cancelled{true}, running{false};
    Exchange ex(ranks);
    std::vector<RenderResult> results(static_cast<size_t>(ranks));
    std::vector<std::thread> threads;
    for (int r = 0; r < ranks; ++r)
        threads.emplace_back([&, r] {
            const LoadedScene scene = scene_from_json(every_integrator_scene_json());
            auto integ = make_quick_integrator(name);
            const ThreadGroup group(ex, r);
            RenderOptions opt = options(scene);
            opt.layers = layers;
            opt.group = &group;
            if (r > 0) opt.seed += other_seed;
            opt.cancel = r == cancel_rank ? &cancelled : &running;
            tbb::task_arena arena(2);
            arena.execute([&] { results[size_t(r)] = integ->render(*scene.scene, opt); });
        });
    for (std::thread& t : threads) t.join();
    return std::move(results[0]);
}

RenderResult render_alone(const std::string& name, const LayerRequest& layers = {}) {
    const LoadedScene scene = scene_from_json(every_integrator_scene_json());
    RenderOptions opt = options(scene);
    opt.layers = layers;
    return make_quick_integrator(name)->render(*scene.scene, opt);
}

bool same_bits(const Image& a, const Image& b) {
    return a.pixels.size() == b.pixels.size() &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(a.pixels[0])) == 0;
}

class DistributedRender : public ::testing::TestWithParam<std::string> {};

TEST_P(DistributedRender, RankZeroHasTheOneProcessImage) {
    const std::string name = GetParam();
    const RenderResult alone = render_alone(name);
    ASSERT_TRUE(alone.error.empty()) << alone.error;
    // 24 x 20 pixels are 2 x 2 tiles: two ranks take two each, three ranks 2, 1 and 1.
    for (int ranks : {2, 3}) {
        const RenderResult r = render_distributed(name, ranks);
        EXPECT_TRUE(r.error.empty()) << r.error;
        EXPECT_EQ(r.spp, alone.spp);
        EXPECT_TRUE(same_bits(r.image, alone.image)) << name << " with " << ranks << " ranks";
        EXPECT_EQ(r.rays, alone.rays) << name << " with " << ranks << " ranks: rays summed over the ranks";
    }
}

INSTANTIATE_TEST_SUITE_P(All, DistributedRender, ::testing::ValuesIn(integrator_names()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(DistributedRenderControl, RanksWithAnotherSeedChangeTheImage) {
    // The comparison above can fail: the other ranks' tiles, splats and chains do reach rank 0.
    for (const std::string name : {"path", "light", "sppm", "pssmlt"}) {
        const RenderResult alone = render_alone(name), r = render_distributed(name, 2, {}, 1);
        EXPECT_FALSE(same_bits(r.image, alone.image)) << name;
    }
}

TEST_P(DistributedRender, CtrlCOnOneRankStopsEveryRank) {
    // Ctrl-C seen by rank 1 only, wherever the integrator checks it first (a bootstrap, photon
    // tracing, the first pass): every rank must stop (a rank that went on alone would wait for the
    // others for ever), and rank 0 reports the render cancelled with nothing finished.
    const RenderResult r = render_distributed(GetParam(), 2, {}, 0, 1);
    EXPECT_TRUE(r.cancelled);
    EXPECT_EQ(r.spp, 0);
}

TEST(DistributedRenderLayers, LayersComeFromTheirOwners) {
    LayerRequest layers;
    layers.albedo = layers.depth = layers.variance = true;
    const RenderResult alone = render_alone("path", layers), r = render_distributed("path", 3, layers);
    ASSERT_EQ(r.layers.size(), alone.layers.size());
    for (size_t i = 0; i < r.layers.size(); ++i)
        EXPECT_TRUE(r.layers[i].values == alone.layers[i].values) << r.layers[i].name;
}

}  // namespace
