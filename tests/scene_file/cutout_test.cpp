// Alpha cut-outs from MTL map_d and d: closest-hit and shadow rays pass through the holes of a
// textured quad and stop on its opaque texels (and behind several holed layers); bsdf_at returns
// the texel's Phong specular colour and exponent from map_Ks / map_Ns.
#include <gtest/gtest.h>

#include "film/io/image_io.h"
#include "io/test_paths.h"
#include "io/tga_rgba.h"
#include "scene_file/scene_file.h"

using namespace neumann;

namespace {

// A unit quad at height z in the xy plane (uv = (x + 1) / 2, (y + 1) / 2), with material mat.
std::string quad_obj(float z, const std::string& mat, int first_vertex) {
    std::string s;
    for (auto [x, y] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
        s += "v " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + "\n";
    const int v = first_vertex;
    s += "usemtl " + mat + "\n";
    s += "f " + std::to_string(v) + "/1 " + std::to_string(v + 1) + "/2 " + std::to_string(v + 2) + "/3 " +
         std::to_string(v + 3) + "/4\n";
    return s;
}

std::unique_ptr<Scene> load_mesh_scene(const test::ScratchDir& dir, const std::string& obj, const std::string& mtl) {
    dir.write("m.mtl", mtl);
    dir.write("s.obj", "mtllib m.mtl\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n" + obj);
    Diagnostics d;
    auto scene = load_scene_from_string(R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
                                            "shapes": [{"type": "mesh", "file": "s.obj"}]})",
                                        "s.json", dir.str(), d);
    EXPECT_TRUE(scene) << d.to_string();
    EXPECT_FALSE(d.has_errors()) << d.to_string();
    return std::move(scene.scene);
}

Ray ray_down(float x, float y, float z_from, float tmax = infinity) {
    Ray r;
    r.o = {x, y, z_from};
    r.d = {0, 0, -1};
    r.tmin = 0;
    r.tmax = tmax;
    return r;
}

// An 8x8 mask: the left half (u < 0.5) is a hole. The colour is the opposite of alpha, so a
// reader that took the luminance instead of the alpha channel would invert the pattern.
void write_left_hole_mask(const test::ScratchDir& dir) {
    std::vector<uint8_t> rgba;
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            const uint8_t a = x < 4 ? 0 : 255;
            rgba.insert(rgba.end(), {uint8_t(255 - a), uint8_t(255 - a), uint8_t(255 - a), a});
        }
    test::write_tga_rgba(dir.file("mask.tga"), 8, 8, rgba);
}

}  // namespace

TEST(Cutout, RaysPassHolesAndStopOnOpaqueTexels) {
    test::ScratchDir dir("cutout");
    write_left_hole_mask(dir);
    // Two holed layers (z = 0.5 and 0) in front of an opaque wall at z = -1.
    auto scene = load_mesh_scene(dir, quad_obj(0.5f, "leaf", 1) + quad_obj(0, "leaf", 5) + quad_obj(-1, "wall", 9),
                                 "newmtl leaf\nKd 0.5\nmap_d mask.tga\nnewmtl wall\nKd 0.5\n");
    ASSERT_TRUE(scene);
    for (float y : {-0.7f, 0.1f, 0.6f}) {
        SurfaceHit hole, solid;
        // x = -0.5 is u = 0.25 (a hole), x = 0.5 is u = 0.75 (opaque).
        ASSERT_TRUE(scene->intersect(ray_down(-0.5f, y, 2), hole));
        EXPECT_FLOAT_EQ(hole.t, 3.0f) << "through both leaves onto the wall";
        EXPECT_EQ(scene->materials[hole.material].name, "wall");
        ASSERT_TRUE(scene->intersect(ray_down(0.5f, y, 2), solid));
        EXPECT_FLOAT_EQ(solid.t, 1.5f) << "stopped by the first leaf";
        EXPECT_EQ(scene->materials[solid.material].name, "leaf");
        // Shadow rays: to a point between the leaves and the wall.
        EXPECT_FALSE(scene->occluded(ray_down(-0.5f, y, 2, 2.5f)));
        EXPECT_TRUE(scene->occluded(ray_down(0.5f, y, 2, 2.5f)));
        // Up to the wall, included: the holes do not hide it.
        EXPECT_TRUE(scene->occluded(ray_down(-0.5f, y, 2, 3.5f)));
        // From behind, the same holes.
        Ray up = ray_down(-0.5f, y, -0.5f);
        up.d = {0, 0, 1};
        SurfaceHit none;
        EXPECT_FALSE(scene->intersect(up, none));
        EXPECT_FALSE(scene->occluded(up));
        up.o.x = 0.5f;
        EXPECT_TRUE(scene->intersect(up, none));
        EXPECT_FLOAT_EQ(none.t, 0.5f);
    }
    // The public test at barycentrics: triangle 0 of the first leaf is (v1, v2, v3); u weighs v2.
    EXPECT_TRUE(scene->is_cutout(0, 0.1f, 0.1f));    // near (-1, -1): a hole
    EXPECT_FALSE(scene->is_cutout(0, 0.8f, 0.1f));   // near (1, -1): opaque
    EXPECT_FALSE(scene->is_cutout(4, 0.1f, 0.1f));   // the wall has no mask
}

TEST(Cutout, ConstantDissolveIsAThresholdAndGlassIgnoresIt) {
    test::ScratchDir dir("cutout_d");
    auto scene = load_mesh_scene(dir, quad_obj(0.5f, "ghost", 1) + quad_obj(0, "solid", 5) + quad_obj(-1, "glass", 9),
                                 "newmtl ghost\nd 0.3\nnewmtl solid\nTr 0.4\nnewmtl glass\nillum 7\nd 0.1\n");
    ASSERT_TRUE(scene);
    SurfaceHit h;
    ASSERT_TRUE(scene->intersect(ray_down(0, 0, 2), h));
    EXPECT_FLOAT_EQ(h.t, 2.0f) << "d 0.3 is invisible, Tr 0.4 (d 0.6) opaque";
    EXPECT_TRUE(scene->occluded(ray_down(0, 0, 2, 2.1f)));
    EXPECT_FALSE(scene->occluded(ray_down(0, 0, 2, 1.9f)));
    ASSERT_TRUE(scene->intersect(ray_down(0, 0, -0.5f), h));
    EXPECT_FLOAT_EQ(h.t, 0.5f) << "glass (illum 7) models its own transparency; d does not cut it out";
}

TEST(Cutout, MaskTextureUsesTheMapUvTransform) {
    test::ScratchDir dir("cutout_o");
    write_left_hole_mask(dir);
    // -o 0.5 shifts the mask by half its width: the hole moves to the right half.
    auto scene = load_mesh_scene(dir, quad_obj(0, "leaf", 1), "newmtl leaf\nmap_d -o 0.5 0 mask.tga\n");
    ASSERT_TRUE(scene);
    SurfaceHit h;
    EXPECT_TRUE(scene->intersect(ray_down(-0.5f, 0, 2), h));
    EXPECT_FALSE(scene->intersect(ray_down(0.5f, 0, 2), h));
}

TEST(MtlTextures, SpecularColourAndExponentComeFromTheTexel) {
    test::ScratchDir dir("mtl_spec");
    // Two texels side by side: u = 0.25 reads the left one exactly, u = 0.75 the right one.
    Image ks(2, 1), ns(2, 1);
    ks.at(0, 0) = Spectrum(0.2f, 0.4f, 0.6f);
    ks.at(1, 0) = Spectrum(1.0f);
    ns.at(0, 0) = Spectrum(0.5f);
    ns.at(1, 0) = Spectrum(0.25f);
    std::string err;
    ASSERT_TRUE(write_image(dir.file("ks.pfm"), ks, err)) << err;
    ASSERT_TRUE(write_image(dir.file("ns.pfm"), ns, err)) << err;
    auto scene = load_mesh_scene(dir, quad_obj(0, "shiny", 1) + quad_obj(-1, "white", 5),
                                 "newmtl shiny\nKd 0.2\nKs 0.5\nNs 40\nmap_Ks ks.pfm\nmap_Ns ns.pfm\n"
                                 "newmtl white\nKd 0.8\nNs 10\nmap_Ks ks.pfm\n");
    ASSERT_TRUE(scene);
    auto phong_at = [&](float x, float z_from) {
        SurfaceHit h;
        EXPECT_TRUE(scene->intersect(ray_down(x, 0, z_from), h));
        Bsdf b = scene->bsdf_at(h);
        EXPECT_TRUE(std::holds_alternative<Phong>(b));
        return std::holds_alternative<Phong>(b) ? std::get<Phong>(b) : Phong{};
    };
    const Phong left = phong_at(-0.5f, 2), right = phong_at(0.5f, 2);
    EXPECT_FLOAT_EQ(left.ks.r, 0.1f);
    EXPECT_FLOAT_EQ(left.ks.g, 0.2f);
    EXPECT_FLOAT_EQ(left.ks.b, 0.3f);
    EXPECT_FLOAT_EQ(left.exponent, 20.0f);  // Ns times the texel
    EXPECT_FLOAT_EQ(left.kd.r, 0.2f);
    EXPECT_FLOAT_EQ(right.ks.r, 0.5f);
    EXPECT_FLOAT_EQ(right.exponent, 10.0f);
    // Ks absent: the map is the colour; where kd + ks exceeds 1 both are scaled down per texel.
    const Phong w_left = phong_at(-0.5f, -0.5f), w_right = phong_at(0.5f, -0.5f);
    EXPECT_FLOAT_EQ(w_left.kd.r, 0.8f / 1.4f);
    EXPECT_FLOAT_EQ(w_left.ks.b, 0.6f / 1.4f);
    EXPECT_FLOAT_EQ(w_right.kd.r, 0.8f / 1.8f);
    EXPECT_FLOAT_EQ(w_right.ks.r, 1.0f / 1.8f);
    EXPECT_FLOAT_EQ(w_right.exponent, 10.0f);
}
