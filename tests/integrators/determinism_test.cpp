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

TEST(Determinism, BidirectionalImagesDoNotDependOnTheThreadCount) {
    // Light paths are keyed by (seed, pass, index), never by thread; only the order of the atomic
    // splat additions changes, which moves the last bits of splatted pixels.
    auto scene = scene_from_json(R"({
      "camera": {"position": [0, 1, 3], "look_at": [0, 0.3, 0], "fov": 40, "resolution": [24, 24]},
      "materials": {"m": {"type": "diffuse", "albedo": 0.7}},
      "shapes": [{"type": "quad", "material": "m", "vertices": [[-2, 0, -2], [-2, 0, 2], [2, 0, 2], [2, 0, -2]]},
                 {"type": "sphere", "center": [0, 0.4, 0], "radius": 0.4, "material": "m"}],
      "lights": [{"type": "point", "position": [0.5, 1.5, 0.5], "intensity": 3}]})");
    ASSERT_TRUE(scene);
    for (const char* name : {"light", "bdpt"}) {
        set_thread_count(1);
        RenderResult a = render(*scene, name, 8, 3, 4);
        set_thread_count(2);
        RenderResult b = render(*scene, name, 8, 3, 4);
        set_thread_count(0);
        double max_rel = 0;
        for (size_t i = 0; i < a.image.pixels.size(); ++i)
            for (int c = 0; c < 3; ++c) {
                double x = a.image.pixels[i][c], y = b.image.pixels[i][c];
                max_rel = std::max(max_rel, std::abs(x - y) / std::max(1e-6, std::abs(x)));
            }
        EXPECT_LT(max_rel, 1e-4) << name;
        RenderResult c = render(*scene, name, 8, 4, 4);
        size_t changed = 0;
        for (size_t i = 0; i < a.image.pixels.size(); ++i) changed += !(a.image.pixels[i] == c.image.pixels[i]);
        EXPECT_GT(changed, a.image.pixels.size() / 2) << name << ": another seed must change the image";
    }
}
