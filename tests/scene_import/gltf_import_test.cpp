// The glTF importer against scenes with known answers: the Cornell box written by hand as glTF
// renders like scenes/cornell-box.json region by region (and a 10 % brighter light does not);
// node transforms compose parent * T * R * S (or the matrix, column-major); every index type and
// interleaved, normalized attributes read the same values; materials, light units and cameras
// map as docs/scene_import.md says; a .glb reads like its .gltf.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "scene_file/gltf/gltf_scene.h"
#include "scene_import/gltf_text.h"
#include "scene_import/region_compare.h"

using namespace neumann;
using namespace neumann::test;

namespace {

const std::string data_dir = std::string(NEU_SOURCE_DIR) + "/tests/data/gltf";

LoadedScene gltf_from_text(const std::string& text, std::string* warnings = nullptr) {
    Diagnostics diag;
    SceneLoadOptions opt;
    opt.build_accel = false;
    LoadedScene s = load_gltf_scene_from_memory(text, "t.gltf", "", diag, opt);
    EXPECT_TRUE(s) << diag.to_string();
    if (warnings) *warnings = diag.to_string();
    else EXPECT_EQ(diag.to_string(), "");
    return s;
}

void expect_near(const Vec3f& a, const Vec3f& b, float tol = 1e-4f) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

}  // namespace

TEST(GltfImport, CornellBoxMatchesTheJsonVersionRegionByRegion) {
    Diagnostics diag;
    LoadedScene json = load_scene(std::string(NEU_SOURCE_DIR) + "/scenes/cornell-box.json", diag);
    LoadedScene gl = load_scene(data_dir + "/cornell-box.gltf", diag);
    ASSERT_TRUE(json && gl) << diag.to_string();
    EXPECT_EQ(diag.to_string(), "");
    EXPECT_EQ(gl.scene->camera.width(), 512);
    EXPECT_NEAR(gl.scene->camera.desc().fov_deg, 39.3, 1e-3);
    EXPECT_FALSE(gl.scene->camera.desc().mirrored);
    EXPECT_EQ(gl.scene->triangle_count(), json.scene->triangle_count());
    set_resolution(json, 32, 32);
    set_resolution(gl, 32, 32);
    const auto a = region_means(json, 128, 8, 400), b = region_means(gl, 128, 8, 500);
    EXPECT_EQ(differing_regions(a, b), 0);
    for (size_t i = 0; i < a.size(); ++i) EXPECT_LT(a[i].se, 0.02 * a[i].mean + 1e-4) << "region " << i << " is too noisy to tell";

    // Negative control: the same file with the light 10 % brighter must fail the same comparison.
    std::string text = read_text(data_dir + "/cornell-box.gltf");
    const std::string strength = "\"emissiveStrength\": 17";
    ASSERT_NE(text.find(strength), std::string::npos);
    text.replace(text.find(strength), strength.size(), "\"emissiveStrength\": 18.7");
    Diagnostics d2;
    LoadedScene brighter = load_gltf_scene_from_memory(text, "brighter.gltf", data_dir, d2);
    ASSERT_TRUE(brighter) << d2.to_string();
    set_resolution(brighter, 32, 32);
    EXPECT_GE(differing_regions(a, region_means(brighter, 128, 8, 600)), 12);
}

TEST(GltfImport, NodeTransformsAreParentTimesTranslationRotationScale) {
    // Node 0 translates by (10, 0, 0) and has node 1: a quarter turn about +z after a scale of 2
    // and a shift of (0, 0, 5). (1, 0, 0) -> scale (2, 0, 0) -> rotate (0, 2, 0) -> +t (0, 2, 5) -> +p (10, 2, 5).
    const double s = std::sqrt(0.5);
    LoadedScene sc = gltf_from_text(triangle_gltf(
        R"([{"translation": [10, 0, 0], "children": [1], )" + camera_and_light + R"(},
            {"mesh": 0, "translation": [0, 0, 5], "rotation": [0, 0, )" + std::to_string(s) + ", " + std::to_string(s) +
        R"(], "scale": [2, 2, 2]}])"));
    ASSERT_EQ(sc.scene->positions.size(), 3u);
    expect_near(sc.scene->positions[0], {10, 0, 5});
    expect_near(sc.scene->positions[1], {10, 2, 5});
    expect_near(sc.scene->positions[2], {8, 0, 5});
    // The same as a column-major matrix on node 1: columns are the images of x, y, z and the translation.
    LoadedScene m = gltf_from_text(triangle_gltf(
        R"([{"translation": [10, 0, 0], "children": [1], )" + camera_and_light + R"(},
            {"mesh": 0, "matrix": [0, 2, 0, 0,  -2, 0, 0, 0,  0, 0, 2, 0,  0, 0, 5, 1]}])"));
    ASSERT_EQ(m.scene->positions.size(), 3u);
    for (size_t i = 0; i < 3; ++i) expect_near(m.scene->positions[i], sc.scene->positions[i]);
    // A mesh named by two nodes is placed twice.
    LoadedScene twice = gltf_from_text(triangle_gltf(
        R"([{"children": [1, 2], )" + camera_and_light + R"(}, {"mesh": 0}, {"mesh": 0, "translation": [0, 0, -1]}])"));
    ASSERT_EQ(twice.scene->positions.size(), 6u);
    expect_near(twice.scene->positions[5], {0, 1, -1});
}

TEST(GltfImport, EveryIndexTypeAndInterleavedNormalizedAttributesReadTheSameTriangle) {
    // Positions and normalized UNSIGNED_SHORT uvs interleaved (stride 16), then indices 2 0 1 of
    // each type.
    std::string b;
    const std::vector<float> pos = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const std::vector<uint16_t> uv = {0, 0, 65535, 0, 0, 32768};
    for (int v = 0; v < 3; ++v) {
        append(b, std::vector<float>(pos.begin() + 3 * v, pos.begin() + 3 * v + 3));
        append(b, std::vector<uint16_t>(uv.begin() + 2 * v, uv.begin() + 2 * v + 2));
    }
    append(b, std::vector<uint8_t>{2, 0, 1, 0});
    append(b, std::vector<uint16_t>{2, 0, 1, 0});
    append(b, std::vector<uint32_t>{2, 0, 1});
    for (const auto& [type, offset] : std::vector<std::pair<int, int>>{{5121, 48}, {5123, 52}, {5125, 60}}) {
        const std::string text = R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}],
"extensionsUsed": ["KHR_lights_punctual"],
"nodes": [{"mesh": 0, )" + camera_and_light + R"(}],
"cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}],
"extensions": {"KHR_lights_punctual": {"lights": [{"type": "point"}]}},
"meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2}]}],
"accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
              {"bufferView": 0, "byteOffset": 12, "componentType": 5123, "normalized": true, "count": 3, "type": "VEC2"},
              {"bufferView": 1, "componentType": )" + std::to_string(type) + R"(, "count": 3, "type": "SCALAR"}],
"bufferViews": [{"buffer": 0, "byteLength": 48, "byteStride": 16}, {"buffer": 0, "byteOffset": )" + std::to_string(offset) +
                                 R"(, "byteLength": 12}],
"buffers": [{"byteLength": )" + std::to_string(b.size()) + R"(, "uri": ")" + data_uri(b) + R"("}]})";
        LoadedScene s = gltf_from_text(text);
        ASSERT_EQ(s.scene->indices.size(), 3u) << type;
        EXPECT_EQ(s.scene->indices[0], 2u) << type;
        EXPECT_EQ(s.scene->indices[1], 0u) << type;
        EXPECT_EQ(s.scene->indices[2], 1u) << type;
        expect_near(s.scene->positions[1], {1, 0, 0});
        // glTF's v runs down the image, ours up: 32768 / 65535 -> 1 - 0.500008.
        EXPECT_NEAR(s.scene->uvs[1].x, 1, 1e-6f);
        EXPECT_NEAR(s.scene->uvs[1].y, 1, 1e-6f);
        EXPECT_NEAR(s.scene->uvs[2].y, 1 - 32768.0 / 65535.0, 1e-6);
    }
}

TEST(GltfImport, StripsAndFansAreUnrolledWithTheirWinding) {
    // Four vertices of a unit square as a strip (0 1 2, 2 1 3) and as a fan (0 1 2, 0 2 3).
    std::string b;
    append(b, std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});
    for (const auto& [mode, expected] : std::vector<std::pair<int, std::vector<uint32_t>>>{{5, {0, 1, 2, 2, 1, 3}}, {6, {0, 1, 2, 0, 2, 3}}}) {
        const std::string text = R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}],
"extensionsUsed": ["KHR_lights_punctual"],
"nodes": [{"mesh": 0, )" + camera_and_light + R"(}],
"cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}],
"extensions": {"KHR_lights_punctual": {"lights": [{"type": "point"}]}},
"meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": )" + std::to_string(mode) + R"(}]}],
"accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"}],
"bufferViews": [{"buffer": 0, "byteLength": 48}],
"buffers": [{"byteLength": 48, "uri": ")" + data_uri(b) + R"("}]})";
        LoadedScene s = gltf_from_text(text);
        ASSERT_EQ(s.scene->indices.size(), 6u);
        for (size_t i = 0; i < 6; ++i) EXPECT_EQ(s.scene->indices[i], expected[i]) << "mode " << mode << " index " << i;
    }
}

TEST(GltfImport, MaterialsMapToTheDocumentedBsdfs) {
    const std::string materials = R"("materials": [
 {"pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.6, 0.3, 1], "metallicFactor": 1, "roughnessFactor": 0.5}},
 {"pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.4, 0.6, 1], "metallicFactor": 0, "roughnessFactor": 0.3}},
 {"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1], "metallicFactor": 0},
  "extensions": {"KHR_materials_specular": {"specularFactor": 0}}},
 {"pbrMetallicRoughness": {"metallicFactor": 0, "roughnessFactor": 0},
  "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1}, "KHR_materials_ior": {"ior": 1.33}}},
 {"emissiveFactor": [1, 0.5, 0.25], "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4}},
  "pbrMetallicRoughness": {"metallicFactor": 0}}
],
)";
    for (int i = 0; i < 5; ++i) {
        std::string text = triangle_gltf(R"([{"mesh": 0, )" + camera_and_light + "}]", materials, ", \"material\": " + std::to_string(i));
        text = with(text, "\"extensionsUsed\": [\"KHR_lights_punctual\"]",
                    "\"extensionsUsed\": [\"KHR_lights_punctual\", \"KHR_materials_specular\", \"KHR_materials_transmission\", "
                    "\"KHR_materials_ior\", \"KHR_materials_emissive_strength\"]");
        LoadedScene s = gltf_from_text(text);
        ASSERT_TRUE(s);
        ASSERT_EQ(s.scene->tri_material.size(), 1u);
        const Bsdf& b = s.scene->materials[s.scene->tri_material[0]].bsdf;
        if (i == 0) {
            const auto* c = std::get_if<RoughConductor>(&b);
            ASSERT_NE(c, nullptr);
            EXPECT_FALSE(c->use_fresnel);
            EXPECT_NEAR(c->reflectance.g, 0.6f, 1e-6f);
            EXPECT_NEAR(c->alpha, 0.25f, 1e-6f);  // roughness squared
        } else if (i == 1) {
            const auto* p = std::get_if<Plastic>(&b);
            ASSERT_NE(p, nullptr);
            EXPECT_NEAR(p->albedo.b, 0.6f, 1e-6f);
            EXPECT_NEAR(p->eta, 1.5f, 1e-6f);  // glTF's F0 = 0.04
            EXPECT_NEAR(p->alpha, 0.09f, 1e-6f);
        } else if (i == 2) {
            const auto* l = std::get_if<Lambert>(&b);
            ASSERT_NE(l, nullptr);
            EXPECT_NEAR(l->albedo.r, 0.5f, 1e-6f);
        } else if (i == 3) {
            const auto* d = std::get_if<Dielectric>(&b);
            ASSERT_NE(d, nullptr);
            EXPECT_NEAR(d->eta, 1.33f, 1e-6f);
        } else {
            // Emission: emissiveFactor times the strength, one-sided (the material is not doubleSided).
            ASSERT_EQ(s.scene->emitting_shape_count, 1u);
            const auto* a = std::get_if<TriangleLight>(&s.scene->lights.front());
            ASSERT_NE(a, nullptr);
            EXPECT_NEAR(a->radiance.r, 4, 1e-5f);
            EXPECT_NEAR(a->radiance.g, 2, 1e-5f);
            EXPECT_NEAR(a->radiance.b, 1, 1e-5f);
        }
    }
}

TEST(GltfImport, PunctualLightsConvertCandelaAndLuxAt683LumensPerWatt) {
    const std::string lights = R"([{"type": "point", "intensity": 1366, "color": [1, 0.5, 0.25]},
 {"type": "spot", "intensity": 683, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.5}},
 {"type": "directional", "intensity": 3415}])";
    std::string text = triangle_gltf(
        R"([{"mesh": 0, "camera": 0, "children": [1, 2, 3]},
            {"translation": [1, 2, 3], "extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"translation": [0, 5, 0], "rotation": [-0.7071068, 0, 0, 0.7071068], "extensions": {"KHR_lights_punctual": {"light": 1}}},
            {"rotation": [0, 0.7071068, 0, 0.7071068], "extensions": {"KHR_lights_punctual": {"light": 2}}}])");
    text = with(text, R"([{"type": "point", "intensity": 683}])", lights);
    LoadedScene s = gltf_from_text(text);
    ASSERT_TRUE(s);
    ASSERT_EQ(s.scene->lights.size(), 3u);
    const auto* p = std::get_if<PointLight>(&s.scene->lights[0]);
    ASSERT_NE(p, nullptr);
    expect_near(p->position, {1, 2, 3});
    EXPECT_NEAR(p->intensity.r, 2, 1e-5f);  // 1366 cd = 2 W/sr
    EXPECT_NEAR(p->intensity.b, 0.5f, 1e-5f);
    const auto* sp = std::get_if<SpotLight>(&s.scene->lights[1]);
    ASSERT_NE(sp, nullptr);
    // A quarter turn about -x turns the light's -z into -y: the spot shines down.
    expect_near(sp->direction, {0, -1, 0});
    EXPECT_NEAR(sp->intensity.r, 1, 1e-5f);
    EXPECT_NEAR(sp->cos_cutoff, std::cos(0.5f), 1e-5f);
    EXPECT_NEAR(sp->cos_falloff_start, std::cos(0.2f), 1e-5f);
    const auto* d = std::get_if<DirectionalLight>(&s.scene->lights[2]);
    ASSERT_NE(d, nullptr);
    expect_near(d->direction, {-1, 0, 0});  // -z turned a quarter about +y
    EXPECT_NEAR(d->irradiance.g, 5, 1e-5f);  // 3415 lux = 5 W/m^2
}

TEST(GltfImport, CamerasPerspectiveAndOrthographic) {
    // Perspective: yfov spans the height; a 2:1 aspect gives 1024 x 512 and our fov (across the
    // shorter side, the height) is yfov. The node looks down its -z: here turned to look down -x.
    std::string text = triangle_gltf(
        R"([{"mesh": 0, "children": [1], "extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"camera": 0, "translation": [5, 0, 0], "rotation": [0, 0.7071068, 0, 0.7071068]}])");
    text = with(text, R"({"yfov": 0.8, "znear": 0.1})", R"({"yfov": 0.5, "aspectRatio": 2, "znear": 0.1})");
    LoadedScene s = gltf_from_text(text);
    ASSERT_TRUE(s);
    EXPECT_EQ(s.scene->camera.width(), 1024);
    EXPECT_EQ(s.scene->camera.height(), 512);
    EXPECT_NEAR(s.scene->camera.desc().fov_deg, 0.5 * 180 / pi, 1e-3);
    expect_near(s.scene->camera.position(), {5, 0, 0});
    expect_near(s.scene->camera.forward(), {-1, 0, 0});
    // A portrait aspect: the shorter side is the width, fov = 2 atan(tan(yfov / 2) * aspect).
    text = with(text, R"("aspectRatio": 2)", R"("aspectRatio": 0.5)");
    s = gltf_from_text(text);
    ASSERT_TRUE(s);
    EXPECT_EQ(s.scene->camera.width(), 256);
    EXPECT_NEAR(s.scene->camera.desc().fov_deg, 2 * std::atan(std::tan(0.25) * 0.5) * 180 / pi, 1e-3);
    // Orthographic: xmag, ymag are half the view; 3 x 1.5 gives 1024 x 512 and an extent of 3 (the height).
    text = with(text, R"("type": "perspective", "perspective": {"yfov": 0.5, "aspectRatio": 0.5, "znear": 0.1})",
                R"("type": "orthographic", "orthographic": {"xmag": 3, "ymag": 1.5, "znear": 0.1, "zfar": 100})");
    s = gltf_from_text(text);
    ASSERT_TRUE(s);
    EXPECT_TRUE(s.scene->camera.is_orthographic());
    EXPECT_EQ(s.scene->camera.width(), 1024);
    EXPECT_NEAR(s.scene->camera.desc().ortho_extent, 3, 1e-6);
    const Ray a = s.scene->camera.generate_ray({0, 0}, {0.5f, 0.5f}), b = s.scene->camera.generate_ray({1024, 512}, {0.5f, 0.5f});
    EXPECT_NEAR(length(a.o - b.o), std::sqrt(6.0 * 6.0 + 3.0 * 3.0), 1e-4);
}

TEST(GltfImport, NoCameraFramesTheBoundsWithAWarning) {
    std::string w;
    LoadedScene s = gltf_from_text(triangle_gltf(R"([{"mesh": 0, "extensions": {"KHR_lights_punctual": {"light": 0}}}])"), &w);
    ASSERT_TRUE(s);
    EXPECT_EQ(w, "t.gltf: warning: the file has no camera; one looking down -z frames the scene's bounds (fov 40 degrees, 512x512)\n");
    expect_near(s.scene->camera.forward(), {0, 0, -1});
    // The triangle's bounds are centred at (0.5, 0.5, 0) with radius sqrt(0.5).
    expect_near(s.scene->camera.position(), {0.5f, 0.5f, float(std::sqrt(0.5) / std::sin(radians(20.0f)))}, 1e-3f);
}

TEST(GltfImport, GlbReadsLikeItsGltfAndLoadSceneDispatchesOnTheExtension) {
    // The triangle's buffer as the BIN chunk: buffer 0 without a uri.
    std::string json = triangle_gltf();
    const size_t uri = json.find(R"(, "uri": ")");
    json.erase(uri, json.find('}', uri) - uri);
    const std::string glb = make_glb(json, triangle_bytes());
    const std::string path = testing::TempDir() + "tri_" + std::to_string(::getpid()) + ".glb";
    { std::ofstream(path, std::ios::binary) << glb; }
    Diagnostics diag;
    LoadedScene s = load_scene(path, diag);
    ASSERT_TRUE(s) << diag.to_string();
    EXPECT_EQ(diag.to_string(), "");
    ASSERT_EQ(s.scene->positions.size(), 3u);
    expect_near(s.scene->positions[2], {0, 1, 0});
    std::filesystem::remove(path);
}

TEST(GltfImport, BaseColorTextureIsDecodedAsSrgb) {
    const std::string extra = R"("materials": [{"pbrMetallicRoughness": {"metallicFactor": 0, "baseColorTexture": {"index": 0}}}],
"textures": [{"source": 0}],
"images": [{"uri": ")" + png_uri() + R"("}],
)";
    LoadedScene s = gltf_from_text(triangle_gltf(R"([{"mesh": 0, )" + camera_and_light + "}]", extra, ", \"material\": 0"));
    ASSERT_TRUE(s);
    const Material& m = s.scene->materials[s.scene->tri_material[0]];
    ASSERT_TRUE(m.albedo_texture.present());
    // The PNG holds 128: sRGB-decoded that is linear 0.2159 (raw it would be 0.502).
    EXPECT_NEAR(s.scene->textures[size_t(m.albedo_texture.index)].image.at(1, 1).g, 0.2158605f, 1e-4f);
}
