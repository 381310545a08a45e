// The same seed gives a bit-identical image whatever the thread count, the split of the samples
// into passes, and on every rerun, for every integrator, splats included (docs/TESTING.md); an
// interrupted pass leaves no trace in the image.
#include <sys/resource.h>

#include <thread>

#include "render_helpers.h"

using namespace neumann;
using namespace neumann::test;

namespace {

const char* const kScene = every_integrator_scene_json();

size_t differing_pixels(const Image& a, const Image& b) {
    EXPECT_EQ(a.pixels.size(), b.pixels.size());
    size_t n = 0;
    for (size_t i = 0; i < std::min(a.pixels.size(), b.pixels.size()); ++i) n += !(a.pixels[i] == b.pixels[i]);
    return n;
}

RenderResult render_with(const LoadedScene& scene, const std::string& name, int spp, uint64_t seed, int threads,
                         int max_pass_spp = 4096) {
    auto integ = make_quick_integrator(name);
    EXPECT_TRUE(integ) << name;
    RenderOptions opt = options_for(scene);
    opt.spp = spp;
    opt.seed = seed;
    opt.max_depth = 5;
    opt.max_pass_spp = max_pass_spp;
    set_thread_count(threads);
    RenderResult r = integ->render(*scene.scene, opt);
    set_thread_count(0);
    return r;
}

}  // namespace

TEST(Determinism, CornellBoxPathTracingIsIndependentOfThreads) {
    Diagnostics diag;
    auto scene = load_scene(std::string(NEU_SOURCE_DIR) + "/scenes/cornell-box.json", diag);
    ASSERT_TRUE(scene) << diag.to_string();
    CameraDesc d = scene.scene->camera.desc();
    d.width = 48;
    d.height = 48;
    scene.scene->camera = Camera(d);
    set_thread_count(1);
    RenderResult a = render(scene, "path", 8, 7, 8);
    set_thread_count(2);
    RenderResult b = render(scene, "path", 8, 7, 8);
    set_thread_count(0);
    EXPECT_EQ(differing_pixels(a.image, b.image), 0u);
    // And a different seed does change it (the test would pass trivially on a black image).
    RenderResult c = render(scene, "path", 8, 8, 8);
    EXPECT_GT(differing_pixels(a.image, c.image), a.image.pixels.size() / 2);
}

class EveryIntegrator : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryIntegrator, BitIdenticalForAnyThreadCountPassSplitAndRerun) {
    auto scene = scene_from_json(kScene);
    ASSERT_TRUE(scene);
    const std::string name = GetParam();
    const RenderResult ref = render_with(scene, name, 6, 3, 1);
    double sum = 0;
    for (const Spectrum& p : ref.image.pixels) sum += p.average();
    ASSERT_GT(sum, 0) << name << ": a black image proves nothing";
    for (int threads : {2, 3, 2})  // 2 twice: a rerun with the same thread count
        EXPECT_EQ(differing_pixels(ref.image, render_with(scene, name, 6, 3, threads).image), 0u)
            << name << " with " << threads << " threads";
    // One sample per pass instead of passes that grow: the splats' order is fixed by the samples.
    EXPECT_EQ(differing_pixels(ref.image, render_with(scene, name, 6, 3, 2, 1).image), 0u) << name << ", passes of 1 spp";
    // Another seed changes the image: almost everywhere for the transport integrators, along
    // edges (where the pixel's samples straddle two surfaces) for the first-hit debug views and
    // the traversal-cost view.
    const bool transport = name != "ao" && name != "normals" && name != "albedo" && name != "cost";
    EXPECT_GT(differing_pixels(ref.image, render_with(scene, name, 6, 4, 2).image), transport ? ref.image.pixels.size() / 4 : 10)
        << name << ": another seed must change the image";
}

INSTANTIATE_TEST_SUITE_P(All, EveryIntegrator, ::testing::ValuesIn(integrator_names()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

/// Processor time of this process so far (user + system, all threads).
static double process_cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Ctrl-C in the middle of a pass: the render stops within a fraction of a second and its image is
// exactly the one of the passes that had finished, as if it had been asked for that many samples.
TEST(Cancellation, StopsInsideAPassAndDropsIt) {
    auto scene = scene_from_json(kScene);
    ASSERT_TRUE(scene);
    CameraDesc d = scene.scene->camera.desc();
    d.width = 1024;
    d.height = 1024;  // one pass of BDPT takes seconds here
    scene.scene->camera = Camera(d);
#if defined(__SANITIZE_ADDRESS__)
    // Under the sanitizers a pass of a million light paths (photons, VCM, VPLs) takes far longer
    // than the bound below allows; the optimised build runs them.
    const std::vector<const char*> names = {"bdpt", "path", "light"};
#else
    const std::vector<const char*> names = {"bdpt", "path", "light", "sppm", "photon", "vcm", "vpl", "lightcuts", "pssmlt", "mmlt", "erpt"};
#endif
    for (const char* name : names) {
        auto integ = make_quick_integrator(name);
        std::atomic<bool> cancel{false};
        RenderOptions opt = options_for(scene);
        opt.spp = 1 << 20;
        opt.seed = 5;
        opt.max_depth = 5;
        opt.cancel = &cancel;
        double cpu_at_cancel = 0;
        std::thread stopper([&] {
            std::this_thread::sleep_for(std::chrono::milliseconds(1500));
            cpu_at_cancel = process_cpu_seconds();
            cancel.store(true);
        });
        const auto t0 = std::chrono::steady_clock::now();
        RenderResult r = integ->render(*scene.scene, opt);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double cpu_after_cancel = process_cpu_seconds() - cpu_at_cancel;
        stopper.join();
        EXPECT_TRUE(r.cancelled) << name;
        // "Within about a second" of work: at most a second of processor time per thread after the
        // flag is set. Counted in processor time, not wall clock, so that a machine busy with other
        // jobs (which stretches wall clock, not the work left) does not fail it; a pass finished
        // before stopping (seconds per thread here) still does. The wall-clock bound catches a hang.
        EXPECT_LT(cpu_after_cancel, 1.0 * thread_count()) << name << ": Ctrl-C must be answered within about a second";
        EXPECT_LT(s, 1.5 + 10.0) << name;
        // The finished passes alone, rendered again without interruption, give the same bits.
        if (r.spp > 0) {
            opt.cancel = nullptr;
            opt.spp = r.spp;
            RenderResult straight = integ->render(*scene.scene, opt);
            EXPECT_EQ(differing_pixels(r.image, straight.image), 0u) << name << " after " << r.spp << " spp";
        } else {
            for (const Spectrum& p : r.image.pixels) ASSERT_TRUE(p == Spectrum(0.0f)) << name;
        }
    }
}
