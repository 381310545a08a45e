// Every class of scene-file error gives one message with file:line:col, the JSON path and what
// was expected (docs/TESTING.md), and no scene.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <unistd.h>

#include "scene_file/scene_file.h"

using namespace neumann;

namespace {

const char* camera = R"("camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "resolution": [8, 8]})";

// Loads text and returns all messages (the scene must fail to load).
std::string errors_of(const std::string& text, const std::string& base_dir = "") {
    Diagnostics diag;
    SceneLoadOptions opt;
    opt.build_accel = false;
    auto scene = load_scene_from_string(text, "s.json", base_dir, diag, opt);
    EXPECT_EQ(scene.scene, nullptr) << "should not load:\n" << text;
    EXPECT_TRUE(diag.has_errors());
    return diag.to_string();
}

std::string with_camera(const std::string& rest) { return "{\n" + std::string(camera) + ",\n" + rest + "\n}"; }

// Loads text that must load and returns its warnings.
std::string warnings_of(const std::string& text) {
    Diagnostics diag;
    SceneLoadOptions opt;
    opt.build_accel = false;
    auto scene = load_scene_from_string(text, "s.json", "", diag, opt);
    EXPECT_NE(scene.scene, nullptr) << "should load:\n" << text << "\n" << diag.to_string();
    return diag.to_string();
}

}  // namespace

TEST(SceneErrors, SyntaxErrorNamesLineAndColumn) {
    EXPECT_EQ(errors_of("{\n  \"camera\": {\"fov\": 40,}\n}"),
              "s.json:2:23: error: trailing comma before '}' (JSON does not allow it)\n");
}

TEST(SceneErrors, UnknownKeySuggestsTheClosestOne) {
    std::string e = errors_of(with_camera(R"("materials": {"m": {"type": "conductor", "roughnes": 0.2}})"));
    EXPECT_EQ(e, "s.json:3:42: error: unknown key 'roughnes' for a conductor material; did you mean 'roughness'? (at materials.m.roughnes)\n");
}

TEST(SceneErrors, UnknownTopLevelKey) {
    EXPECT_EQ(errors_of(with_camera(R"("shape": [])")),
              "s.json:3:1: error: unknown key 'shape' for the scene; did you mean 'shapes'? (at shape)\n");
}

TEST(SceneErrors, WrongType) {
    EXPECT_EQ(errors_of(with_camera(R"("sampler": {"spp": "many"})")),
              "s.json:3:20: error: expected a number, not string (at sampler.spp)\n");
}

TEST(SceneErrors, WrongArrayLength) {
    EXPECT_EQ(errors_of(with_camera(R"("shapes": [{"type": "sphere", "center": [0, 0], "material": {"type": "diffuse"}}])")),
              "s.json:3:41: error: expected an array of 3 numbers, got 2 elements (at shapes[0].center)\n");
}

TEST(SceneErrors, UnknownMaterialNameListsTheDefinedOnes) {
    std::string e = errors_of(with_camera(R"("materials": {"glass": {"type": "dielectric"}, "white": {"type": "diffuse"}},
"shapes": [{"type": "sphere", "radius": 1, "material": "glas"}])"));
    EXPECT_EQ(e, "s.json:4:56: error: material 'glas' is not defined; did you mean 'glass'? (defined: glass, white) (at shapes[0].material)\n");
}

TEST(SceneErrors, UnknownMaterialType) {
    EXPECT_EQ(errors_of(with_camera(R"("materials": {"m": {"type": "difuse"}})")),
              "s.json:3:29: error: unknown material type 'difuse'; did you mean 'diffuse'? (at materials.m.type)\n");
}

TEST(SceneErrors, NegativeAndOutOfRangeValues) {
    EXPECT_EQ(errors_of(with_camera(R"("materials": {"m": {"type": "diffuse", "albedo": [0.5, -0.1, 0.5]}})")),
              "s.json:3:50: error: 'albedo' must not be negative (at materials.m.albedo)\n");
    EXPECT_EQ(errors_of(with_camera(R"("shapes": [{"type": "sphere", "radius": -2}])")),
              "s.json:3:41: error: 'radius' must be > 0, got -2 (at shapes[0].radius)\n");
    EXPECT_EQ(errors_of(with_camera(R"("materials": {"m": {"type": "dielectric", "roughness": 3}})")),
              "s.json:3:56: error: 'roughness' must be in [0, 1], got 3 (at materials.m.roughness)\n");
}

TEST(SceneErrors, NaNIsNotValidJson) {
    std::string e = errors_of(with_camera(R"("lights": [{"type": "point", "position": [0, NaN, 0], "intensity": 1}])"));
    EXPECT_NE(e.find("s.json:3:46: error:"), std::string::npos) << e;
}

TEST(SceneErrors, MissingMeshFileShowsTheResolvedPath) {
    std::string e = errors_of(with_camera(R"("shapes": [{"type": "mesh", "file": "nothere.obj"}])"), "/tmp/scenes");
    EXPECT_EQ(e, "s.json:3:37: error: mesh file '/tmp/scenes/nothere.obj' does not exist (at shapes[0].file)\n");
}

TEST(SceneErrors, MissingMeshFileIsTheOnlyMessageBesideOtherValidKeys) {
    // The mesh reader stops at the missing file; its other keys are still known ones.
    std::string e = errors_of(with_camera(R"("shapes": [{"type": "mesh", "file": "nothere.obj", "smooth_normals": true, "two_sided": true}])"),
                              "/tmp/scenes");
    EXPECT_EQ(e, "s.json:3:37: error: mesh file '/tmp/scenes/nothere.obj' does not exist (at shapes[0].file)\n");
    // The other early returns: no 'file' at all, and a format the loader does not read.
    EXPECT_EQ(errors_of(with_camera(R"("shapes": [{"type": "mesh", "smooth_normals": true}])")),
              "s.json:3:12: error: missing required key 'file' (at shapes[0])\n");
    const auto dir = std::filesystem::temp_directory_path() / ("neumann_mesh_keys_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "part.stl") << "solid x\nendsolid x\n";
    EXPECT_EQ(errors_of(with_camera(R"("shapes": [{"type": "mesh", "file": "part.stl", "smooth_normals": false}])"), dir.string()),
              "s.json:3:37: error: unsupported mesh format '.stl' (expected .obj or .ply) (at shapes[0].file)\n");
    // A really unknown key next to a missing file is still reported.
    EXPECT_EQ(errors_of(with_camera(R"("shapes": [{"type": "mesh", "file": "nothere.obj", "smooth_normal": true}])"), "/tmp/scenes"),
              "s.json:3:37: error: mesh file '/tmp/scenes/nothere.obj' does not exist (at shapes[0].file)\n"
              "s.json:3:52: error: unknown key 'smooth_normal' for a mesh shape; did you mean 'smooth_normals'? (at shapes[0].smooth_normal)\n");
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
}

TEST(SceneErrors, NumbersBeyondTheFloatRangeAreErrorsWhereverTheyAre) {
    const std::string tail = " is out of the range of a float (largest magnitude 3.40282347e+38)";
    EXPECT_EQ(errors_of(with_camera(R"("lights": [{"type": "point", "position": [0, 0, 1e39], "intensity": 1}])")),
              "s.json:3:49: error: number 1e+39" + tail + " (at lights[0].position[2])\n");
    EXPECT_EQ(errors_of(with_camera(R"("shapes": [{"type": "sphere", "radius": 1e39}])")),
              "s.json:3:41: error: number 1e+39" + tail + " (at shapes[0].radius)\n");
    // Not "degenerate": the vertex itself is wrong.
    EXPECT_EQ(errors_of(with_camera(R"("shapes": [{"type": "quad", "vertices": [[0, 0, 0], [1, 0, 0], [1, 1e39, 0], [0, 1, 0]]}])")),
              "s.json:3:68: error: number 1e+39" + tail + " (at shapes[0].vertices[2][1])\n");
    EXPECT_EQ(errors_of(with_camera(R"("shapes": [{"type": "sphere", "emission": -4e38}])")),
              "s.json:3:43: error: number -4e+38" + tail + " (at shapes[0].emission)\n");
    EXPECT_EQ(errors_of(with_camera(R"("materials": {"m": {"type": "diffuse", "albedo": [0.5, 1e300, 0.5]}})")),
              "s.json:3:56: error: number 1e+300" + tail + " (at materials.m.albedo[1])\n");
    EXPECT_EQ(errors_of(with_camera(R"("shapes": [{"type": "disk", "transform": {"scale": 1e39}}])")),
              "s.json:3:52: error: number 1e+39" + tail + " (at shapes[0].transform.scale)\n");
    EXPECT_EQ(errors_of(with_camera(R"("shapes": [{"type": "disk", "transform": {"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,5e38,1]}}])")),
              "s.json:3:85: error: number 5e+38" + tail + " (at shapes[0].transform.matrix[14])\n");
    EXPECT_EQ(errors_of("{\"camera\": {\"position\": [0, 0, 5], \"look_at\": [0, 0, 0], \"fov\": 1e39}}"),
              "s.json:1:65: error: number 1e+39" + tail + " (at camera.fov)\n");
    // Integers keep their own range check (and are never converted to float on the way).
    EXPECT_EQ(errors_of(with_camera(R"("sampler": {"spp": 1e39})")),
              "s.json:3:20: error: 'spp' must be in [1, 16777216], got 1e+39 (at sampler.spp)\n");
}

TEST(SceneLoading, TheLargestFloatsAreAccepted) {
    // 3.4028235e38 rounds to FLT_MAX; the control for the overflow errors above.
    Diagnostics diag;
    SceneLoadOptions opt;
    opt.build_accel = false;
    auto s = load_scene_from_string(with_camera(R"("lights": [{"type": "point", "position": [-3.4028235e38, 0, 3.4028235e38], "intensity": 1}])"),
                                    "s.json", "", diag, opt);
    ASSERT_TRUE(s) << diag.to_string();
    const auto& p = std::get<PointLight>(s.scene->lights.at(0)).position;
    EXPECT_EQ(p.x, -std::numeric_limits<float>::max());
    EXPECT_EQ(p.z, std::numeric_limits<float>::max());
    EXPECT_EQ(errors_of(with_camera(R"("lights": [{"type": "point", "position": [0, 0, 3.4028236e38], "intensity": 1}])")),
              "s.json:3:49: error: number 3.4028236e+38 is out of the range of a float (largest magnitude 3.40282347e+38) (at lights[0].position[2])\n");
}

TEST(SceneLoading, ASceneWithoutLightsIsWarnedAbout) {
    const std::string warning = "s.json:1:1: warning: the scene has no lights and no emitting shapes; it will render black\n";
    EXPECT_EQ(warnings_of(with_camera(R"("shapes": [{"type": "sphere"}])")), warning);
    EXPECT_EQ(warnings_of(with_camera(R"("shapes": [{"type": "sphere", "emission": 0}], "lights": [])")), warning);
    // Anything that emits silences it: an environment, a point light, an emitting shape.
    EXPECT_EQ(warnings_of(with_camera(R"("shapes": [{"type": "sphere"}], "lights": [{"type": "environment", "radiance": 0.5}])")), "");
    EXPECT_EQ(warnings_of(with_camera(R"("lights": [{"type": "point", "position": [0, 1, 0], "intensity": 1}])")), "");
    EXPECT_EQ(warnings_of(with_camera(R"("shapes": [{"type": "disk", "emission": 1}])")), "");
    // The debug views need no light.
    EXPECT_EQ(warnings_of(with_camera(R"("integrator": {"type": "ao"}, "shapes": [{"type": "sphere"}])")), "");
}

TEST(SceneErrors, MissingCamera) {
    EXPECT_EQ(errors_of("{\"shapes\": []}"), "s.json:1:1: error: missing required key 'camera'\n");
}

TEST(SceneErrors, UnknownShapeAndLightTypes) {
    EXPECT_EQ(errors_of(with_camera(R"("shapes": [{"type": "cube"}])")),
              "s.json:3:21: error: unknown shape type 'cube' (expected one of: mesh, sphere, quad, rectangle, disk, teapot, instance) (at shapes[0].type)\n");
    EXPECT_EQ(errors_of(with_camera(R"("lights": [{"type": "pointt", "position": [0,0,0], "intensity": 1}])")),
              "s.json:3:21: error: unknown light type 'pointt'; did you mean 'point'? (at lights[0].type)\n");
}

TEST(SceneErrors, BrokenMeshNamesTheMeshFileAndLine) {
    auto dir = std::filesystem::temp_directory_path() / "neumann_scene_errors";
    std::filesystem::create_directories(dir);
    {
        std::ofstream(dir / "bad.obj") << "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n";
    }
    std::string e = errors_of(with_camera(R"("shapes": [{"type": "mesh", "file": "bad.obj"}])"), dir.string());
    EXPECT_NE(e.find((dir / "bad.obj").string() + ":3:"), std::string::npos) << e;
    EXPECT_NE(e.find("non-finite"), std::string::npos) << e;
}

TEST(SceneErrors, SeveralMistakesAreAllReported) {
    Diagnostics diag;
    SceneLoadOptions opt;
    opt.build_accel = false;
    auto s = load_scene_from_string(with_camera(R"("sampler": {"spp": 0, "type": "halton"}, "film": {"tonemap": "aces2"})"),
                                    "s.json", "", diag, opt);
    EXPECT_EQ(s.scene, nullptr);
    EXPECT_EQ(diag.error_count(), 3) << diag.to_string();
}

TEST(SceneLoading, TheIssueExampleLoads) {
    // Everything the format promises, minus the external mesh and HDR files.
    Diagnostics diag;
    SceneLoadOptions opt;
    auto s = load_scene_from_string(R"({
      "camera": {"type": "perspective", "position": [278, 273, -800], "look_at": [278, 273, 0], "up": [0, 1, 0], "fov": 39.3, "resolution": [64, 64]},
      "integrator": {"type": "path", "max_depth": 8},
      "sampler": {"type": "sobol", "spp": 64, "seed": 1},
      "film": {"filter": "box", "tonemap": "filmic", "exposure": 0},
      "materials": {
        "white": {"type": "diffuse", "albedo": [0.73, 0.73, 0.73]},
        "glass": {"type": "dielectric", "ior": 1.5},
        "mirror": {"type": "mirror"},
        "gold": {"type": "conductor", "roughness": 0.2, "eta": [0.143, 0.374, 1.442], "k": [3.983, 2.385, 1.603]},
        "shiny": {"type": "phong", "diffuse": [0.1, 0.1, 0.1], "specular": [0.7, 0.7, 0.7], "exponent": 90},
        "rough_glass": {"type": "dielectric", "ior": 1.5, "roughness": 0.1},
        "plastic": {"type": "plastic", "albedo": [0.2, 0.4, 0.8], "roughness": 0.05, "ior": 1.5}
      },
      "shapes": [
        {"type": "sphere", "center": [400, 100, 300], "radius": 100, "material": "glass"},
        {"type": "quad", "vertices": [[343, 548.7, 227], [343, 548.7, 332], [213, 548.7, 332], [213, 548.7, 227]], "material": "white", "emission": [17, 12, 4]},
        {"type": "rectangle", "material": "gold", "transform": {"scale": 50, "translate": [100, 0, 100]}},
        {"type": "disk", "material": "shiny", "transform": {"scale": [20, 20, 1], "rotate": {"axis": [1, 0, 0], "angle": -90}}}
      ],
      "lights": [
        {"type": "point", "position": [278, 500, 200], "intensity": [1000, 1000, 1000]},
        {"type": "spot", "position": [278, 500, 200], "direction": [0, -1, 0], "angle": 30, "intensity": [1000, 1000, 1000]},
        {"type": "directional", "direction": [0, -1, 0.2], "irradiance": [2, 2, 2]},
        {"type": "environment", "radiance": [0.1, 0.1, 0.1]}
      ]
    })", "example.json", "", diag, opt);
    ASSERT_TRUE(s) << diag.to_string();
    EXPECT_EQ(s.scene->lights.size(), 2u + 4u);  // the emitting quad's two triangles and four lights
    EXPECT_EQ(s.scene->spheres.size(), 1u);
    EXPECT_EQ(s.scene->materials.size(), 8u);  // the default plus seven
    EXPECT_EQ(s.scene->camera.width(), 64);
    // The settings come beside the scene, as written.
    EXPECT_EQ(s.settings.integrator, "path");
    EXPECT_EQ(s.settings.max_depth, 8);
    EXPECT_EQ(s.settings.spp, 64);
    EXPECT_EQ(s.settings.seed, 1u);
    EXPECT_EQ(s.settings.sampler, SamplerKind::Sobol);
    EXPECT_EQ(s.settings.filter, FilterKind::Box);
    EXPECT_EQ(s.settings.tonemap, ToneMap::Filmic);
}

TEST(SceneErrors, SceneLargerThanTheTriangleLimit) {
    // 32 patches x 8^2 x 2 - 8 x 8 pole cells = 4032 triangles per teapot: the third one crosses a 10000 limit, and
    // loading stops there instead of going on to the tenth.
    std::string shapes = R"("shapes": [)";
    for (int i = 0; i < 10; ++i) shapes += std::string(i ? ", " : "") + R"({"type": "teapot"})";
    Diagnostics diag;
    SceneLoadOptions opt;
    opt.build_accel = false;
    opt.max_triangles = 10000;
    EXPECT_EQ(load_scene_from_string(with_camera(shapes + "]"), "s.json", "", diag, opt).scene, nullptr);
    EXPECT_EQ(diag.to_string(),
              "s.json:3:52: error: the scene has 12096 triangles after this shape, more than the limit of 10000 (at shapes[2])\n");
}

TEST(SceneErrors, DevicesAreNotReadAsFiles) {
    // /dev/zero never ends: reading it whole would exhaust memory. Links named like a mesh and an
    // environment map point at it.
    if (!std::filesystem::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero";
    const auto dir = std::filesystem::temp_directory_path() / ("neumann_devices_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::error_code ec;
    std::filesystem::create_symlink("/dev/zero", dir / "zero.obj", ec);
    std::filesystem::create_symlink("/dev/zero", dir / "zero.hdr", ec);
    const std::string e = errors_of(with_camera(R"("shapes": [{"type": "mesh", "file": "zero.obj"}])"), dir.string());
    EXPECT_NE(e.find("not a regular file"), std::string::npos) << e;
    const std::string e2 = errors_of(with_camera(R"("lights": [{"type": "environment", "file": "zero.hdr"}])"), dir.string());
    EXPECT_NE(e2.find("not a regular file"), std::string::npos) << e2;
    std::filesystem::remove_all(dir, ec);
}
