// Checkpoints of every integrator: a render of N samples per pixel is bit for bit the render of
// N/2, checkpointed, then resumed to N; so is one stopped by Ctrl-C after its first pass and
// resumed; and a state that does not fit (cut short, or another integrator's) is refused.
#include <atomic>

#include "render_helpers.h"

using namespace neumann;
using namespace neumann::test;

namespace {

const char* const kScene = every_integrator_scene_json();

RenderOptions base_options(const LoadedScene& scene, int spp) {
    RenderOptions opt = options_for(scene);
    opt.spp = spp;
    opt.seed = 11;
    opt.max_depth = 4;
    opt.max_pass_spp = 2;
    return opt;
}

size_t differing(const Image& a, const Image& b) {
    if (a.pixels.size() != b.pixels.size()) return a.pixels.size() + b.pixels.size();
    size_t n = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) n += !(a.pixels[i] == b.pixels[i]);
    return n;
}

class EveryIntegratorResumes : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryIntegratorResumes, HalfCheckpointedThenResumedIsTheStraightRender) {
    auto scene = scene_from_json(kScene);
    ASSERT_TRUE(scene);
    const std::string name = GetParam();
    auto integ = make_quick_integrator(name);
    const RenderResult straight = integ->render(*scene.scene, base_options(scene, 6));
    ASSERT_TRUE(straight.error.empty());

    std::string state;
    int writes = 0, state_spp = -1;
    Checkpointing ck;
    ck.write = [&](std::string&& s, int spp) { state = std::move(s); state_spp = spp; ++writes; };
    RenderOptions half = base_options(scene, 3);
    half.checkpoint = &ck;
    integ->render(*scene.scene, half);
    EXPECT_EQ(writes, 1) << name << ": one checkpoint at the end when none is due before";
    EXPECT_EQ(state_spp, 3) << name;
    ASSERT_FALSE(state.empty()) << name;

    RenderOptions rest = base_options(scene, 6);
    rest.resume = &state;
    const RenderResult resumed = integ->render(*scene.scene, rest);
    ASSERT_TRUE(resumed.error.empty()) << name << ": " << resumed.error;
    EXPECT_EQ(resumed.spp, 6) << name;
    EXPECT_EQ(differing(resumed.image, straight.image), 0u) << name << ": resumed to 6 spp is not the straight render";

    // Ctrl-C after the first pass: the checkpoint holds the finished passes, and resuming from it
    // gives the straight render too.
    std::atomic<bool> cancel{false};
    RenderOptions stopped = base_options(scene, 6);
    stopped.checkpoint = &ck;
    stopped.cancel = &cancel;
    stopped.pass_finished = [&](const RenderProgress&, const std::function<Image()>&) { cancel.store(true); };
    writes = 0;
    const RenderResult cut = integ->render(*scene.scene, stopped);
    EXPECT_TRUE(cut.cancelled) << name;
    EXPECT_EQ(writes, 1) << name << ": Ctrl-C writes a checkpoint";
    EXPECT_EQ(state_spp, cut.spp) << name;
    rest.resume = &state;
    EXPECT_EQ(differing(integ->render(*scene.scene, rest).image, straight.image), 0u) << name << " after Ctrl-C";

    // A state cut short, or one of another integrator, is refused, never read past its end.
    const std::string cut_short = state.substr(0, state.size() / 2);
    rest.resume = &cut_short;
    EXPECT_FALSE(integ->render(*scene.scene, rest).error.empty()) << name << ": a truncated state must be refused";
    std::string other_state;
    Checkpointing other_ck;
    other_ck.write = [&](std::string&& s, int) { other_state = std::move(s); };
    const std::string other_name = name == "bdpt" ? "pssmlt" : "bdpt";
    RenderOptions other = base_options(scene, 2);
    other.checkpoint = &other_ck;
    make_quick_integrator(other_name)->render(*scene.scene, other);
    rest.resume = &other_state;
    EXPECT_FALSE(integ->render(*scene.scene, rest).error.empty()) << name << ": " << other_name << "'s state must be refused";
}

INSTANTIATE_TEST_SUITE_P(All, EveryIntegratorResumes, ::testing::ValuesIn(integrator_names()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(Checkpoint, WrittenEveryFewSecondsDuringTheRender) {
    auto scene = scene_from_json(kScene);
    ASSERT_TRUE(scene);
    int writes = 0;
    Checkpointing ck;
    ck.every_s = 1e-9;  // after every pass
    ck.write = [&](std::string&&, int) { ++writes; };
    RenderOptions opt = base_options(scene, 6);  // passes of 1, 2, 2, 1
    opt.checkpoint = &ck;
    make_integrator("path")->render(*scene.scene, opt);
    EXPECT_EQ(writes, 5) << "four passes and the end";
}

}  // namespace
