// Every bundled scene loads; the ones built on ../shared/scenes skip when it is absent.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "scene_file/scene_file.h"
#include "shared_data.h"

using namespace neumann;
namespace fs = std::filesystem;

namespace {

std::unique_ptr<Scene> load_bundled(const std::string& name) {
    Diagnostics diag;
    SceneLoadOptions opt;
    auto s = load_scene(std::string(NEU_SOURCE_DIR) + "/scenes/" + name, diag, opt);
    EXPECT_TRUE(s) << diag.to_string();
    // Not even a warning (no lights, reflectance above 1, ...): a bundled scene is an example.
    EXPECT_EQ(diag.to_string(), "") << name;
    return std::move(s.scene);
}

// The bundled scenes name their meshes relative to scenes/, so NEU_SCENES_DIR cannot move them.
const std::string shared_probe = std::string(NEU_SOURCE_DIR) + "/../shared/scenes/cornell-box/CornellBox-Original.obj";

}  // namespace

TEST(BundledScenes, OwnScenesLoad) {
    for (const char* name : {"cornell-box.json", "cornell-spheres.json", "cornell-empty.json", "furnace.json", "teapot.json"}) {
        auto s = load_bundled(name);
        ASSERT_TRUE(s) << name;
        EXPECT_GT(s->lights.size(), 0u) << name;
    }
    auto teapot = load_bundled("teapot.json");
    // 10 x 10 cells on 32 patches, one triangle in the 10 pole cells of 8 patches; floor and light.
    EXPECT_EQ(teapot->triangle_count(), 32u * 10 * 10 * 2 - 8 * 10 + 2 + 2);
    EXPECT_EQ(teapot->accel()->stats().skipped_triangles, 0u);
}

TEST(BundledScenes, ObjCornellBoxBringsItsMtlMaterialsAndLight) {
    NEU_REQUIRE_SHARED_FILE(shared_probe);
    auto s = load_bundled("cornell-obj.json");
    ASSERT_TRUE(s);
    EXPECT_EQ(s->triangle_count(), 36u);
    // The light material (Ke 17 12 4) makes its two triangles emitters of total area 0.1786.
    float area = 0;
    for (const Light& l : s->lights) {
        ASSERT_TRUE(std::holds_alternative<TriangleLight>(l));
        const auto& t = std::get<TriangleLight>(l);
        area += t.area;
        EXPECT_EQ(t.radiance, Spectrum(17, 12, 4));
    }
    EXPECT_NEAR(area, 0.1786f, 1e-3f);
    bool has_red = false;
    for (const Material& m : s->materials)
        if (m.name == "rightWall" || m.name == "leftWall") has_red = true;
    EXPECT_TRUE(has_red);
}

TEST(BundledScenes, SharedMeshScenesLoad) {
    NEU_REQUIRE_SHARED_FILE(shared_probe);
    // Exact counts from shared/scenes/README.md (counted there independently of our loaders):
    // the bunny's 69,451 triangles plus six two-triangle quads; Sponza's 66,454 alone, one of them
    // the degenerate face of its "doors" object (README), which the structure skips.
    struct Case { const char* name; size_t triangles, degenerate; };
    for (const Case& c : {Case{"bunny.json", 69451 + 6 * 2, 0}, Case{"sponza.json", 66454, 1}}) {
        auto s = load_bundled(c.name);
        ASSERT_TRUE(s) << c.name;
        EXPECT_EQ(s->triangle_count(), c.triangles) << c.name;
        EXPECT_EQ(s->accel()->stats().skipped_triangles, c.degenerate) << c.name;
    }
    // The dragon: 871,414 triangles and the floor quad (no structure built: only the counts).
    Diagnostics diag;
    SceneLoadOptions opt;
    opt.build_accel = false;
    auto dragon = load_scene(std::string(NEU_SOURCE_DIR) + "/scenes/dragon.json", diag, opt);
    ASSERT_TRUE(dragon) << diag.to_string();
    EXPECT_EQ(dragon.scene->triangle_count(), 871414u + 2);
}

TEST(BundledScenes, NoBundledSceneWarns) {
    // Every file in scenes/, present and future: no "renders black", no reflectance above 1.
    size_t checked = 0, skipped = 0;
    const bool shared = fs::exists(shared_probe);
    for (const auto& entry : fs::directory_iterator(fs::path(NEU_SOURCE_DIR) / "scenes")) {
        if (entry.path().extension() != ".json") continue;
        const std::string text = [&] { std::ifstream in(entry.path()); std::stringstream ss; ss << in.rdbuf(); return ss.str(); }();
        if (text.find("shared/scenes/") != std::string::npos && !shared) {
            ++skipped;
            continue;
        }
        Diagnostics diag;
        SceneLoadOptions opt;
        opt.build_accel = false;
        EXPECT_TRUE(load_scene(entry.path().string(), diag, opt)) << entry.path();
        EXPECT_EQ(diag.to_string(), "") << entry.path();
        ++checked;
    }
    EXPECT_GE(checked, 5u);
    if (skipped > 0) {
        std::printf("note: %zu scenes built on ../shared/scenes not checked (not found)\n", skipped);
        test::shared_file_present(shared_probe);  // a failure under NEU_REQUIRE_SCENES=1
    }
}
