// Instancing as the scene files write it: JSON "prototypes" and "instance" shapes, pbrt-v4
// ObjectBegin / ObjectInstance. An instanced scene renders as the same scene with every copy
// written out (the reference is read by the ordinary shape path, not by the instancing code).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "integrators/render_helpers.h"
#include "scene_file/mitsuba/mitsuba_scene.h"
#include "scene_file/pbrt/pbrt_scene.h"

using namespace neumann;

namespace {

// A 10 x 10 grid of teapots, rotated, scaled and (every third) mirrored, on a floor under a quad
// light; `instanced` writes them as instances of one prototype, else as a hundred teapot shapes
// with the same transforms.
std::string teapot_grid_json(bool instanced) {
    std::string shapes;
    for (int i = 0; i < 100; ++i) {
        const int x = i % 10, z = i / 10;
        const float sx = i % 3 == 0 ? -0.12f : 0.12f;
        const std::string xf = "{\"translate\": [" + std::to_string(x - 4.5f) + ", 0, " + std::to_string(z - 4.5f) +
                               "], \"rotate\": {\"axis\": [0, 1, 0], \"angle\": " + std::to_string(37 * i) +
                               "}, \"scale\": [" + std::to_string(sx) + ", 0.12, 0.12]}";
        const std::string mat = std::string(", \"material\": ") + (i % 4 == 1 ? "\"red\"" : "\"grey\"");
        shapes += instanced ? "{\"type\": \"instance\", \"prototype\": \"teapot\", \"transform\": " + xf +
                                  (i % 4 == 1 ? mat : "") + "},\n"
                            : "{\"type\": \"teapot\", \"subdivisions\": 3, \"transform\": " + xf + mat + "},\n";
    }
    return std::string(R"({"camera": {"position": [0, 6, 9], "look_at": [0, 0, 0], "fov": 45, "resolution": [48, 32]},
        "materials": {"grey": {"type": "diffuse", "albedo": [0.6, 0.6, 0.6]}, "red": {"type": "diffuse", "albedo": [0.8, 0.2, 0.2]}},
        )") + (instanced ? R"("prototypes": [{"name": "teapot", "type": "teapot", "subdivisions": 3, "material": "grey"}],)" : "") +
           R"("shapes": [)" + shapes +
           R"({"type": "quad", "vertices": [[-8, 0, -8], [-8, 0, 8], [8, 0, 8], [8, 0, -8]], "material": "grey"},
            {"type": "quad", "vertices": [[-2, 8, -2], [2, 8, -2], [2, 8, 2], [-2, 8, 2]], "emission": [8, 8, 8]}]})";
}

TEST(InstanceImport, JsonInstancesRenderAsTheirCopiesWrittenOut) {
    LoadedScene inst = test::scene_from_json(teapot_grid_json(true));
    LoadedScene flat = test::scene_from_json(teapot_grid_json(false));
    ASSERT_TRUE(inst);
    ASSERT_TRUE(flat);
    EXPECT_EQ(inst.scene->prototypes.size(), 1u);
    EXPECT_EQ(inst.scene->instances.size(), 100u);
    EXPECT_EQ(inst.scene->triangle_count(), 4u);  // the floor and the light
    EXPECT_EQ(inst.scene->shape_count, 102u);
    ASSERT_NE(inst.scene->instance_accel(), nullptr);
    EXPECT_LT(inst.scene->instance_accel()->stats().bytes * 20, flat.scene->accel()->stats().bytes);
    // Same seed, same sampler: every pixel draws the same sample numbers, but an instanced hit
    // point is rounded differently from the flattened one (object-space interpolation, then the
    // transform), so a path's later directions and values differ in their last bits, and rarely
    // a path takes another turn. Hence not bit-identical, but every pixel agrees to far inside the
    // 16 spp noise (several per cent): measured mean |difference| 2e-6 on a mean of 0.14.
    const Image a = test::render(inst, "path", 16, 7, 5).image, b = test::render(flat, "path", 16, 7, 5).image;
    ASSERT_EQ(a.width, b.width);
    double sum_a = 0, sum_b = 0, diff = 0;
    int identical = 0, close = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const double va = a.at(x, y).average(), vb = b.at(x, y).average();
            sum_a += va;
            sum_b += vb;
            diff += std::abs(va - vb);
            identical += va == vb;
            close += std::abs(va - vb) <= 1e-3 * std::max(va, vb) + 1e-7;
        }
    const int n = a.width * a.height;
    std::printf("identical pixels %d, within 1e-3 %d, of %d; mean %.6f vs %.6f, mean |difference| %.3g\n", identical, close, n,
                sum_a / n, sum_b / n, diff / n);
    EXPECT_GT(sum_a, 0);
    EXPECT_GE(close, n * 98 / 100);
    EXPECT_LT(std::abs(sum_a - sum_b), 1e-4 * sum_b);
    EXPECT_LT(diff, 1e-3 * sum_b);
}

TEST(InstanceImport, EmittingPrototypesAreFlattened) {
    LoadedScene s = test::scene_from_json(R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
        "prototypes": [{"name": "lamp", "type": "rectangle", "emission": [1, 1, 1]}],
        "shapes": [{"type": "instance", "prototype": "lamp", "transform": {"translate": [-2, 0, 0]}},
                   {"type": "instance", "prototype": "lamp", "transform": {"translate": [2, 0, 0]}}]})");
    ASSERT_TRUE(s);
    EXPECT_TRUE(s.scene->instances.empty());
    EXPECT_EQ(s.scene->triangle_count(), 4u);
    EXPECT_EQ(s.scene->lights.size(), 4u);  // a light per triangle, placed
    EXPECT_EQ(s.scene->emitting_shape_count, 2u);
}

TEST(InstanceImport, JsonBadReferencesNameTheirPlace) {
    Diagnostics d;
    auto s = load_scene_from_string(R"({"camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
  "prototypes": [{"name": "teapot", "type": "teapot"}, {"name": "teapot", "type": "sphere"}],
  "shapes": [{"type": "instance", "prototype": "tepot"}]})", "s.json", "", d);
    EXPECT_FALSE(s);
    const std::string msg = d.to_string();
    EXPECT_NE(msg.find("s.json:2:65: error: prototype 'teapot' is defined twice"), std::string::npos) << msg;
    EXPECT_NE(msg.find("s.json:3:48: error: prototype 'tepot' is not defined; did you mean 'teapot'?"), std::string::npos) << msg;
}

LoadedScene pbrt_from_string(const std::string& text) {
    Diagnostics diag;
    LoadedScene s = load_pbrt_scene_from_string(text, "test.pbrt", NEU_SOURCE_DIR, diag);
    EXPECT_TRUE(s) << diag.to_string();
    return s;
}

TEST(InstanceImport, PbrtObjectInstancesStayInstances) {
    const std::string head = "LookAt 0 0 10  0 0 0  0 1 0\nCamera \"perspective\" \"float fov\" 40\nWorldBegin\n"
                             "LightSource \"point\" \"rgb I\" [10 10 10] \"point3 from\" [0 0 8]\n";
    const std::string object = "ObjectBegin \"tri\"\nShape \"trianglemesh\" \"point3 P\" [-1 -1 0  1 -1 0  0 1 0] "
                               "\"integer indices\" [0 1 2]\nObjectEnd\n";
    LoadedScene s = pbrt_from_string(head + object +
                                     "AttributeBegin\nTranslate -3 0 0\nObjectInstance \"tri\"\nAttributeEnd\n"
                                     "AttributeBegin\nTranslate 3 0 0\nScale -1 1 1\nObjectInstance \"tri\"\nAttributeEnd\n"
                                     "ObjectInstance \"tri\"\n");
    ASSERT_TRUE(s);
    ASSERT_EQ(s.scene->prototypes.size(), 1u);
    ASSERT_EQ(s.scene->instances.size(), 3u);
    EXPECT_EQ(s.scene->triangle_count(), 0u);
    EXPECT_FALSE(s.scene->instances[0].flip_winding);
    EXPECT_TRUE(s.scene->instances[1].flip_winding);  // pbrt keeps the normal through the mirror
    for (float x : {-3.0f, 3.0f, 0.0f}) {
        SurfaceHit h;
        ASSERT_TRUE(s.scene->intersect(Ray{{x, -0.2f, 5}, {0, 0, -1}}, h)) << x;
        EXPECT_NEAR(h.t, 5.0f, 1e-4f);
        EXPECT_NEAR(h.p.x, x, 1e-5f);
        EXPECT_NEAR(std::abs(h.ng.z), 1.0f, 1e-6f);
    }
    SurfaceHit h;
    EXPECT_FALSE(s.scene->intersect(Ray{{1.5f, -0.2f, 5}, {0, 0, -1}}, h));
    // The same object written out three times faces the same way (ng) as its instances.
    LoadedScene copies = pbrt_from_string(head +
        "AttributeBegin\nTranslate 3 0 0\nScale -1 1 1\nShape \"trianglemesh\" \"point3 P\" [-1 -1 0  1 -1 0  0 1 0] "
        "\"integer indices\" [0 1 2]\nAttributeEnd\n");
    SurfaceHit hi, hc;
    ASSERT_TRUE(s.scene->intersect(Ray{{3, -0.2f, 5}, {0, 0, -1}}, hi));
    ASSERT_TRUE(copies.scene->intersect(Ray{{3, -0.2f, 5}, {0, 0, -1}}, hc));
    EXPECT_EQ(hi.ng.z, hc.ng.z);
    // A mistyped name is an error at its place.
    Diagnostics d;
    EXPECT_FALSE(load_pbrt_scene_from_string(head + object + "ObjectInstance \"tir\"\n", "bad.pbrt", "", d));
    EXPECT_NE(d.to_string().find("bad.pbrt:8:1: error: object \"tir\" is not defined; did you mean \"tri\"?"), std::string::npos)
        << d.to_string();
}

std::string mitsuba(const std::string& rest) {
    return "<scene version=\"3.0.0\">\n<emitter type=\"constant\"><rgb name=\"radiance\" value=\"1\"/></emitter>\n" + rest + "</scene>\n";
}

TEST(InstanceImport, MitsubaShapegroupInstancesStayInstances) {
    const std::string group = "<shape type=\"shapegroup\" id=\"g\">\n  <shape type=\"rectangle\"/>\n</shape>\n";
    auto inst = [](const char* x, const char* ref) {
        return std::string("<shape type=\"instance\"><ref id=\"") + ref + "\"/><transform name=\"to_world\"><translate x=\"" + x +
               "\"/></transform></shape>\n";
    };
    Diagnostics d;
    // An instance may come before its group in the file.
    LoadedScene s = load_mitsuba_scene_from_string(mitsuba(inst("-3", "g") + group + inst("3", "g")), "t.xml", "", d);
    ASSERT_TRUE(s) << d.to_string();
    ASSERT_EQ(s.scene->prototypes.size(), 1u);
    ASSERT_EQ(s.scene->instances.size(), 2u);
    EXPECT_EQ(s.scene->triangle_count(), 0u);
    EXPECT_EQ(s.scene->shape_count, 2u);
    for (float x : {-3.0f, 3.0f}) {
        SurfaceHit h;
        ASSERT_TRUE(s.scene->intersect(Ray{{x + 0.1f, 0.2f, 5}, {0, 0, -1}}, h)) << x;
        EXPECT_NEAR(h.t, 5.0f, 1e-5f);
    }
    SurfaceHit h;
    EXPECT_FALSE(s.scene->intersect(Ray{{0, 0, 5}, {0, 0, -1}}, h));
    // Bad references are errors at their place.
    Diagnostics d2;
    EXPECT_FALSE(load_mitsuba_scene_from_string(mitsuba(group + inst("0", "h")), "bad.xml", "", d2));
    EXPECT_NE(d2.to_string().find("bad.xml:6:33: error: no element has the id 'h'; did you mean 'g'?"), std::string::npos)
        << d2.to_string();
    Diagnostics d3;
    EXPECT_FALSE(load_mitsuba_scene_from_string(
        mitsuba("<shape type=\"sphere\" id=\"s\"/>\n" + inst("0", "s")), "bad.xml", "", d3));
    EXPECT_NE(d3.to_string().find("bad.xml:4:24: error: an instance must name a shapegroup, not a shape of type 'sphere'"),
              std::string::npos)
        << d3.to_string();
}

}  // namespace
