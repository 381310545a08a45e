// MTL maps in rendered images: a cut-out quad in front of an emitter shows the emitter through its
// holes only; normal and bump maps change a Lambertian floor under a directional light by the
// closed form rho / pi * E * max(0, n_s . l), with n_s the mapped normal; a flat normal map changes
// nothing. Direct light from one delta light on a lone floor is noise-free, so these are exact
// comparisons, not statistical ones.
#include <gtest/gtest.h>

#include <cmath>

#include "film/io/image_io.h"
#include "integrators/integrator.h"
#include "io/test_paths.h"
#include "scene_file/scene_file.h"

using namespace neumann;

namespace {

// A 2x2 floor at y = 0 facing +y. uv: +u along +x, +v along -z (the usual floor mapping), so a
// tangent-space normal (a, b, c) is the world normal a x - b z + c y: a frame that differs from the
// texture's own axes, so a map read without its tangent frame shows.
const char* floor_obj = "mtllib m.mtl\n"
                        "v -1 0 1\nv 1 0 1\nv 1 0 -1\nv -1 0 -1\n"
                        "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                        "usemtl floor\nf 1/1 2/2 3/3 4/4\n";
// The same floor with v mirrored (+v along +z): the bitangent must follow the uvs, not the winding.
const char* mirrored_floor_obj = "mtllib m.mtl\n"
                                 "v -1 0 1\nv 1 0 1\nv 1 0 -1\nv -1 0 -1\n"
                                 "vt 0 1\nvt 1 1\nvt 1 0\nvt 0 0\n"
                                 "usemtl floor\nf 1/1 2/2 3/3 4/4\n";

constexpr float rho = 0.5f, E = 2.0f;
const Vec3f light_travel{-0.3f, -1, -0.6f};  // the direction light travels; l = -normalize(this)

LoadedScene floor_scene(const test::ScratchDir& dir, const std::string& floor_mtl,
                        const char* obj = floor_obj, const std::string& mesh_keys = "") {
    dir.write("m.mtl", "newmtl floor\nKd " + std::to_string(rho) + "\n" + floor_mtl);
    dir.write("floor.obj", obj);
    Diagnostics d;
    // Seen from above with a narrow field of view, the floor fills the image (|x|, |z| < 0.71).
    auto scene = load_scene_from_string(R"({
      "camera": {"position": [0, 4, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 20, "resolution": [8, 8]},
      "shapes": [{"type": "mesh", "file": "floor.obj")" + mesh_keys + R"(}],
      "lights": [{"type": "directional", "direction": [-0.3, -1, -0.6], "irradiance": 2}]
    })", "floor.json", dir.str(), d);
    EXPECT_TRUE(scene) << d.to_string();
    EXPECT_TRUE(d.entries().empty()) << d.to_string();
    return scene;
}

Image render_path(const LoadedScene& scene) {
    RenderOptions opt = render_options(scene.settings);
    opt.spp = 4;
    opt.max_depth = 2;
    return make_integrator("path")->render(*scene.scene, opt).image;
}

float lambert_radiance(const Vec3f& n) {
    const Vec3f l = -normalize(light_travel);
    return rho * inv_pi * E * std::max(0.0f, dot(normalize(n), l));
}

void write_constant(const test::ScratchDir& dir, const std::string& name, Spectrum c) {
    Image img(4, 4, c);
    std::string err;
    ASSERT_TRUE(write_image(dir.file(name), img, err)) << err;
}

void expect_uniform(const Image& img, float expected, const char* what) {
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x)
            ASSERT_NEAR(img.at(x, y).r, expected, 1e-4f * expected) << what << " at pixel " << x << "," << y;
}

}  // namespace

TEST(MtlMaps, FlatNormalMapLeavesTheImageUnchanged) {
    test::ScratchDir dir("mtl_flat");
    write_constant(dir, "flat.pfm", Spectrum(0.5f, 0.5f, 1.0f));
    const Image plain = render_path(floor_scene(dir, ""));
    const Image mapped = render_path(floor_scene(dir, "norm flat.pfm\n"));
    expect_uniform(plain, lambert_radiance({0, 1, 0}), "unmapped floor");
    ASSERT_EQ(plain.pixels.size(), mapped.pixels.size());
    for (size_t i = 0; i < plain.pixels.size(); ++i) EXPECT_EQ(plain.pixels[i], mapped.pixels[i]) << "pixel " << i;
}

TEST(MtlMaps, TiltedNormalMapScalesShadingByTheCosine) {
    test::ScratchDir dir("mtl_tilt");
    const Vec3f nt = normalize(Vec3f(0.5f, 0.3f, 1.0f));  // tangent space
    write_constant(dir, "tilt.pfm", Spectrum(0.5f * (nt.x + 1), 0.5f * (nt.y + 1), 0.5f * (nt.z + 1)));
    const Image img = render_path(floor_scene(dir, "norm tilt.pfm\n"));
    const Vec3f n_world{nt.x, nt.z, -nt.y};  // a along +u = +x, b along +v = -z, c along +y
    expect_uniform(img, lambert_radiance(n_world), "normal-mapped floor");
    // Not what the untilted floor gives (the test has something to see).
    EXPECT_GT(std::abs(lambert_radiance(n_world) - lambert_radiance({0, 1, 0})), 0.02f);
    // Mirrored v: b now runs along +z.
    const Image mirrored = render_path(floor_scene(dir, "norm tilt.pfm\n", mirrored_floor_obj));
    const Vec3f n_mirrored{nt.x, nt.z, nt.y};
    expect_uniform(mirrored, lambert_radiance(n_mirrored), "normal-mapped floor with mirrored uvs");
    EXPECT_GT(std::abs(lambert_radiance(n_world) - lambert_radiance(n_mirrored)), 0.02f);
}

TEST(MtlMaps, BumpRampTiltsTheNormalAgainstTheSlope) {
    test::ScratchDir dir("mtl_bump");
    // Height rising linearly in u by 1 over the texture: h = (i + 0.5) / 16 at texel i.
    Image ramp(16, 1);
    for (int i = 0; i < 16; ++i) ramp.at(i, 0) = Spectrum((float(i) + 0.5f) / 16);
    std::string err;
    ASSERT_TRUE(write_image(dir.file("ramp.pfm"), ramp, err)) << err;
    const float bm = 0.5f;
    const Image img = render_path(floor_scene(dir, "map_Bump -bm 0.5 ramp.pfm\n"));
    // Displacement bm * u with x = 2u - 1: slope k = bm / 2 along +x, normal (-k, 1, 0).
    const float k = bm / 2;
    expect_uniform(img, lambert_radiance({-k, 1, 0}), "bump-mapped floor");
    EXPECT_GT(std::abs(lambert_radiance({-k, 1, 0}) - lambert_radiance({k, 1, 0})), 0.02f);
    // The mesh's bump_scale multiplies -bm; 0 turns the bump map off.
    const Image scaled = render_path(floor_scene(dir, "map_Bump -bm 0.5 ramp.pfm\n", floor_obj, R"(, "bump_scale": 0.5)"));
    expect_uniform(scaled, lambert_radiance({-k / 2, 1, 0}), "bump-mapped floor at half the scale");
    const Image off = render_path(floor_scene(dir, "map_Bump -bm 0.5 ramp.pfm\n", floor_obj, R"(, "bump_scale": 0)"));
    expect_uniform(off, lambert_radiance({0, 1, 0}), "bump map scaled to 0");
}

TEST(MtlMaps, CutoutQuadShowsTheEmitterThroughItsHolesOnly) {
    test::ScratchDir dir("mtl_cutout");
    // Columns of the mask alternate: x in [0, 4) a hole, [4, 8) opaque, and so on (grey, no alpha).
    Image mask(16, 16);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) mask.at(x, y) = Spectrum((x / 4) % 2 ? 1.0f : 0.0f);
    std::string err;
    ASSERT_TRUE(write_image(dir.file("mask.png"), mask, err)) << err;
    dir.write("m.mtl", "newmtl leaf\nKd 0.5\nmap_d mask.png\n");
    dir.write("leaf.obj", "mtllib m.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                          "usemtl leaf\nf 1/1 2/2 3/3 4/4\n");
    Diagnostics d;
    // The leaf fills the 16x16 image exactly (fov 2 atan(1/3) at distance 3); behind it, a larger
    // emitter. Through a hole the camera sees Le = 1; an opaque texel is lit only from behind, and
    // a Lambertian reflects nothing to its front: 0.
    auto scene = load_scene_from_string(R"({
      "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov": 36.8699, "resolution": [16, 16]},
      "shapes": [{"type": "mesh", "file": "leaf.obj"},
                 {"type": "quad", "emission": 1, "two_sided": true,
                  "vertices": [[-3, -3, -1], [3, -3, -1], [3, 3, -1], [-3, 3, -1]]}]
    })", "leaf.json", dir.str(), d);
    ASSERT_TRUE(scene) << d.to_string();
    RenderOptions opt = render_options(scene.settings);
    opt.spp = 4;
    opt.max_depth = 1;  // emission and direct light: the leaf's lit back would add a bounce onto the emitter
    const Image img = make_integrator("path")->render(*scene.scene, opt).image;
    int holes = 0, solid = 0;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            if (x % 4 == 0 || x % 4 == 3) continue;  // pixels at a column edge mix both
            const bool hole = (x / 4) % 2 == 0;
            EXPECT_NEAR(img.at(x, y).r, hole ? 1.0f : 0.0f, 1e-5f) << "pixel " << x << "," << y;
            (hole ? holes : solid)++;
        }
    EXPECT_EQ(holes, 64);
    EXPECT_EQ(solid, 64);
}
