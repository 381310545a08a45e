// The same seed gives a bit-identical image whatever the thread count (TESTING.md F4).
#include "render_helpers.h"

using namespace neumann;
using namespace neumann::test;

TEST(Determinism, OneAndTwoThreadsGiveIdenticalImages) {
    Diagnostics diag;
    auto scene = load_scene(std::string(NEU_SOURCE_DIR) + "/scenes/cornell-box.json", diag);
    ASSERT_TRUE(scene) << diag.to_string();
    CameraDesc d = scene->camera.desc();
    d.width = 48;
    d.height = 48;
    scene->camera = Camera(d);
    set_thread_count(1);
    RenderResult a = render(*scene, "path", 8, 7, 8);
    set_thread_count(2);
    RenderResult b = render(*scene, "path", 8, 7, 8);
    set_thread_count(0);
    ASSERT_EQ(a.image.pixels.size(), b.image.pixels.size());
    size_t differing = 0;
    for (size_t i = 0; i < a.image.pixels.size(); ++i)
        if (!(a.image.pixels[i] == b.image.pixels[i])) ++differing;
    EXPECT_EQ(differing, 0u);
    // And a different seed does change it (the test would pass trivially on a black image).
    RenderResult c = render(*scene, "path", 8, 8, 8);
    size_t changed = 0;
    for (size_t i = 0; i < a.image.pixels.size(); ++i)
        if (!(a.image.pixels[i] == c.image.pixels[i])) ++changed;
    EXPECT_GT(changed, a.image.pixels.size() / 2);
}
