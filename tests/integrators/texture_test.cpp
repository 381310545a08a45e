// Diffuse albedo from an image texture, addressed by the mesh's uvs.
#include <gtest/gtest.h>

#include <filesystem>

#include "film/io/image_io.h"
#include "integrators/integrator.h"
#include "scene_file/scene_file.h"

using namespace neumann;

TEST(Texture, AlbedoComesFromTheImageWithUvOriginBottomLeft) {
    auto dir = std::filesystem::temp_directory_path() / "neumann_texture_test";
    std::filesystem::create_directories(dir);
    // Four quadrants: top-left red, top-right green, bottom-left blue, bottom-right white.
    Image tex(64, 64);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            tex.at(x, y) = y < 32 ? (x < 32 ? Spectrum(1, 0, 0) : Spectrum(0, 1, 0)) : (x < 32 ? Spectrum(0, 0, 1) : Spectrum(1, 1, 1));
    std::string err;
    ASSERT_TRUE(write_image((dir / "tex.pfm").string(), tex, err)) << err;
    Diagnostics diag;
    // The quad's uvs run (0,0) (1,0) (1,1) (0,1) over its vertices; seen from +z it fills the view.
    auto scene = load_scene_from_string(R"({
      "camera": {"position": [0, 0, 2], "look_at": [0, 0, 0], "fov": 53.13, "resolution": [8, 8]},
      "materials": {"t": {"type": "diffuse", "albedo": {"texture": "tex.pfm"}}},
      "shapes": [{"type": "quad", "material": "t", "vertices": [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]}]
    })", "tex.json", dir.string(), diag);
    ASSERT_TRUE(scene) << diag.to_string();
    RenderOptions opt = render_options(scene.settings);
    opt.spp = 4;
    RenderResult r = make_integrator("albedo")->render(*scene.scene, opt);
    auto px = [&](int x, int y) { return r.image.at(x, y); };
    EXPECT_NEAR(px(1, 1).r, 1, 1e-3); EXPECT_NEAR(px(1, 1).g, 0, 1e-3);  // top-left of the image: red
    EXPECT_NEAR(px(6, 1).g, 1, 1e-3); EXPECT_NEAR(px(6, 1).r, 0, 1e-3);  // top-right: green
    EXPECT_NEAR(px(1, 6).b, 1, 1e-3); EXPECT_NEAR(px(1, 6).r, 0, 1e-3);  // bottom-left: blue
    EXPECT_NEAR(px(6, 6).r, 1, 1e-3); EXPECT_NEAR(px(6, 6).g, 1, 1e-3);  // bottom-right: white
}
