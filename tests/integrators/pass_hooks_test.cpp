// The pass driver's hooks: begin_pass before every pass's pixel work, end_pass after every pass that
// finished, with the sample ranges of the passes covering 0..spp exactly once and in order.
#include <mutex>
#include <thread>

#include "integrators/pixel_integrator.h"
#include "render_helpers.h"

using namespace neumann;
using namespace neumann::test;

namespace {

class RecordingIntegrator : public PixelIntegrator {
  public:
    const char* name() const override { return "recording"; }
    mutable std::mutex mutex;
    mutable std::vector<PassInfo> begun, ended;
    mutable std::vector<int> samples_seen_in_pass;  // per begun pass: samples of pixel (0, 0)
    mutable bool sample_outside_pass = false;
    std::atomic<bool>* press_ctrl_c_in_pass_2 = nullptr;
    std::atomic<bool>* press_stop_in_pass_2 = nullptr;  // the preview's stop button

  protected:
    void begin_pass(const Scene&, const RenderOptions&, const PassInfo& pass) const override {
        std::lock_guard<std::mutex> lock(mutex);
        begun.push_back(pass);
        samples_seen_in_pass.push_back(0);
    }
    void end_pass(const Scene&, const RenderOptions&, const PassInfo& pass) const override {
        std::lock_guard<std::mutex> lock(mutex);
        ended.push_back(pass);
    }
    Spectrum sample_pixel(int x, int y, int index, Sampler&, PixelContext&) const override {
        std::lock_guard<std::mutex> lock(mutex);
        const PassInfo& p = begun.back();
        if (begun.size() != ended.size() + 1 || index < p.first_sample || index >= p.first_sample + p.samples)
            sample_outside_pass = true;
        if (x == 0 && y == 0) ++samples_seen_in_pass.back();
        if (press_ctrl_c_in_pass_2 && begun.size() == 2) press_ctrl_c_in_pass_2->store(true);
        if (press_stop_in_pass_2 && begun.size() == 2) press_stop_in_pass_2->store(true);
        return Spectrum(1.0f);
    }
};

}  // namespace

TEST(PassHooks, BracketEveryPassAndCoverTheSamplesInOrder) {
    auto scene = scene_from_json(R"({
      "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [8, 8]},
      "shapes": [{"type": "sphere", "radius": 1, "emission": 1}]})");
    ASSERT_TRUE(scene);
    RecordingIntegrator integ;
    RenderOptions opt = options_for(scene);
    opt.spp = 37;
    opt.max_pass_spp = 8;  // several passes
    RenderResult r = integ.render(*scene.scene, opt);
    EXPECT_EQ(r.spp, 37);
    EXPECT_FALSE(integ.sample_outside_pass);
    ASSERT_EQ(integ.begun.size(), integ.ended.size());
    ASSERT_GE(integ.begun.size(), 5u);
    int next = 0;
    for (size_t i = 0; i < integ.begun.size(); ++i) {
        EXPECT_EQ(integ.begun[i].index, int(i));
        EXPECT_EQ(integ.begun[i].first_sample, next);
        EXPECT_EQ(integ.ended[i].first_sample, next);
        EXPECT_EQ(integ.samples_seen_in_pass[i], integ.begun[i].samples);
        next += integ.begun[i].samples;
    }
    EXPECT_EQ(next, 37);
}

TEST(PassHooks, AnInterruptedPassBeginsButDoesNotEnd) {
    auto scene = scene_from_json(R"({
      "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [8, 8]},
      "shapes": [{"type": "sphere", "radius": 1, "emission": 1}]})");
    ASSERT_TRUE(scene);
    RecordingIntegrator integ;
    std::atomic<bool> cancel{false};
    integ.press_ctrl_c_in_pass_2 = &cancel;
    RenderOptions opt = options_for(scene);
    opt.spp = 64;
    opt.max_pass_spp = 2;
    opt.cancel = &cancel;
    RenderResult r = integ.render(*scene.scene, opt);
    EXPECT_TRUE(r.cancelled);
    ASSERT_EQ(integ.begun.size(), 2u);
    ASSERT_EQ(integ.ended.size(), 1u);
    EXPECT_EQ(r.spp, integ.ended[0].samples) << "only the finished pass counts";
}

// pass_finished: called after every finished pass with the samples so far, and the image it
// develops after the last pass is the one the render returns, bit for bit (both drivers).
TEST(PassHooks, PassFinishedSeesEveryPassAndTheFinalImage) {
    auto scene = scene_from_json(closed_emitting_box_json(0.5f, 0.5f));
    ASSERT_TRUE(scene);
    for (const char* name : {"path", "bdpt", "sppm", "pssmlt", "erpt"}) {
        auto integ = make_integrator(name);
        RenderOptions opt = options_for(scene);
        opt.spp = 6;
        opt.max_depth = 2;
        opt.max_pass_spp = 2;
        std::vector<int> spp_seen;
        Image last;
        opt.pass_finished = [&](const RenderProgress& p, const std::function<Image()>& develop) {
            spp_seen.push_back(p.spp_done);
            last = develop();
        };
        const RenderResult r = integ->render(*scene.scene, opt);
        // sppm's passes are single iterations, and so are bdpt's (its default, recursive weights
        // render through VCM's iterations).
        const bool iterations = std::string(name) == "sppm" || std::string(name) == "bdpt";
        const std::vector<int> expected = iterations ? std::vector<int>{1, 2, 3, 4, 5, 6} : std::vector<int>{1, 3, 5, 6};
        EXPECT_EQ(spp_seen, expected) << name;
        ASSERT_EQ(last.pixels.size(), r.image.pixels.size()) << name;
        for (size_t i = 0; i < last.pixels.size(); ++i) ASSERT_TRUE(last.pixels[i] == r.image.pixels[i]) << name << " pixel " << i;
    }
}

// RenderOptions::stop (the live preview's stop button): the pass under way finishes and reaches
// the image, no further pass begins, and the render is not a cancelled one.
TEST(PassHooks, StopEndsTheRenderAfterThePassUnderWay) {
    auto scene = scene_from_json(R"({
      "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [8, 8]},
      "shapes": [{"type": "sphere", "radius": 1, "emission": 1}]})");
    ASSERT_TRUE(scene);
    RecordingIntegrator integ;
    std::atomic<bool> stop{false};
    integ.press_stop_in_pass_2 = &stop;
    RenderOptions opt = options_for(scene);
    opt.spp = 64;
    opt.max_pass_spp = 4;
    opt.stop = &stop;
    RenderResult r = integ.render(*scene.scene, opt);
    EXPECT_FALSE(r.cancelled);
    ASSERT_EQ(integ.begun.size(), 2u);
    ASSERT_EQ(integ.ended.size(), 2u);
    EXPECT_EQ(r.spp, integ.begun[0].samples + integ.begun[1].samples);
    EXPECT_LT(r.spp, 64);
    EXPECT_FLOAT_EQ(r.image.at(3, 3).r, 1.0f);  // the finished passes are the image
}

TEST(PassHooks, StopBeforeTheFirstPassStillFinishesOne) {
    auto scene = scene_from_json(R"({
      "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [8, 8]},
      "shapes": [{"type": "sphere", "radius": 1, "emission": 1}]})");
    ASSERT_TRUE(scene);
    RecordingIntegrator integ;
    std::atomic<bool> stop{true};
    RenderOptions opt = options_for(scene);
    opt.spp = 64;
    opt.stop = &stop;
    RenderResult r = integ.render(*scene.scene, opt);
    EXPECT_FALSE(r.cancelled);
    ASSERT_EQ(integ.ended.size(), 1u);
    EXPECT_EQ(r.spp, integ.begun[0].samples);
    EXPECT_GT(r.spp, 0);
}
