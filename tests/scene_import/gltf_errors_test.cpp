// Golden messages of the glTF importer: malformed files are errors naming the file (line:col and
// the JSON path where the value is known), what neumann does not render is a warning naming it.
#include <gtest/gtest.h>

#include <string>

#include "scene_file/gltf/gltf_scene.h"
#include "scene_import/gltf_text.h"
#include "scene_import/import_messages.h"

using namespace neumann;
using namespace neumann::test;

namespace {

LoadedScene load_text(std::string_view text, const std::string& name, const std::string& base_dir, Diagnostics& diag,
                      const SceneLoadOptions& options) {
    return load_gltf_scene_from_memory(text, name, base_dir, diag, options);
}

std::string errors_of(const std::string& text) { return test::errors_of(load_text, "s.gltf", text); }
std::string warnings_of(const std::string& text) { return test::warnings_of(load_text, "s.gltf", text); }

}  // namespace

TEST(GltfErrors, JsonSyntaxErrorHasLineAndColumn) {
    EXPECT_EQ(errors_of("{\n  \"asset\": {\"version\": \"2.0\"},\n  \"nodes\": [{\"mesh\": 0},]\n}\n"),
              "s.gltf:3:24: error: trailing comma before ']' (JSON does not allow it)\n");
}

TEST(GltfErrors, NotAGlbFile) {
    EXPECT_EQ(errors_of(std::string("glTF\x02\0\0\0", 8) + "garbage"),
              "s.gltf: error: not a valid .glb file: its first chunk is not a JSON chunk inside the file\n");
}

TEST(GltfErrors, MissingBufferFile) {
    EXPECT_EQ(errors_of(with(triangle_gltf(), "\"uri\": \"" + data_uri(triangle_bytes()) + "\"", "\"uri\": \"missing.bin\"")),
              "s.gltf: error: File not found : missing.bin\n");
}

TEST(GltfErrors, AccessorOutOfRange) {
    EXPECT_EQ(errors_of(with(triangle_gltf(), R"("count": 3, "type": "VEC3")", R"("count": 4, "type": "VEC3")")),
              "s.gltf:9:65: error: accessor 0 is out of range: 4 elements of 12 bytes (stride 12) from byteOffset 0 do not fit "
              "buffer view 0 (36 bytes) (at accessors[0].count)\n");
}

TEST(GltfErrors, BufferViewPastTheEndOfItsBuffer) {
    EXPECT_EQ(errors_of(with(triangle_gltf(), R"("byteOffset": 36, "byteLength": 6)", R"("byteOffset": 40, "byteLength": 6)")),
              "s.gltf:11:67: error: buffer view 1 (bytes 40 + 6) reaches past the end of buffer 0 (42 bytes) (at bufferViews[1])\n");
}

TEST(GltfErrors, IndexOutOfRange) {
    std::string b;
    append(b, std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});
    append(b, std::vector<uint16_t>{0, 1, 5});
    EXPECT_EQ(errors_of(with(triangle_gltf(), data_uri(triangle_bytes()), data_uri(b))),
              "s.gltf:8:71: error: meshes[0].primitives[0]: index 5 (element 2 of accessor 1) is out of range; there are 3 "
              "vertices (at meshes[0].primitives[0].indices)\n");
}

TEST(GltfErrors, PositionOfTheWrongType) {
    EXPECT_EQ(errors_of(with(triangle_gltf(), R"("componentType": 5126, "count": 3)", R"("componentType": 5123, "count": 3)")),
              "s.gltf:8:56: error: POSITION must be a VEC3 of FLOAT; accessor 0 is 3 x UNSIGNED_SHORT (at "
              "meshes[0].primitives[0].attributes.POSITION)\n");
}

TEST(GltfErrors, MissingNodeMaterialAndAccessor) {
    EXPECT_EQ(errors_of(triangle_gltf(R"([{"mesh": 0, "children": [7], )" + camera_and_light + "}]")),
              "s.gltf:6:36: error: node 7 does not exist (at nodes[0].children[0])\n");
    EXPECT_EQ(errors_of(triangle_gltf(R"([{"mesh": 0, )" + camera_and_light + "}]", "", ", \"material\": 3")),
              "s.gltf:8:86: error: meshes[0].primitives[0]: material 3 does not exist (at meshes[0].primitives[0].material)\n");
    EXPECT_EQ(errors_of(with(triangle_gltf(), R"("indices": 1)", R"("indices": 9)")), "s.gltf: error: primitive indices accessor out of bounds\n");  // tinygltf's check;
}

TEST(GltfErrors, NodeThatIsItsOwnAncestor) {
    EXPECT_EQ(errors_of(triangle_gltf(R"([{"mesh": 0, "children": [1], )" + camera_and_light + R"(}, {"children": [0]}])")),
              "s.gltf:6:120: error: node 0 is its own ancestor (at nodes[1].children)\n");
}

TEST(GltfErrors, RequiredExtensionNotSupported) {
    EXPECT_EQ(errors_of(with(triangle_gltf(), R"("extensionsUsed": ["KHR_lights_punctual"],)",
                             R"("extensionsUsed": ["KHR_lights_punctual", "KHR_draco_mesh_compression"],
"extensionsRequired": ["KHR_draco_mesh_compression"],)")),
              "s.gltf:4:24: error: extension 'KHR_draco_mesh_compression' is required by the file and not supported (at "
              "extensionsRequired[0])\n");
}

TEST(GltfWarnings, NonTriangleModeIsSkipped) {
    EXPECT_EQ(warnings_of(triangle_gltf(R"([{"mesh": 0, )" + camera_and_light + "}]", "", ", \"mode\": 1")),
              "s.gltf:8:82: warning: meshes[0].primitives[0]: mode LINES is not a surface; the primitive is skipped (at "
              "meshes[0].primitives[0].mode)\n");
}

TEST(GltfWarnings, UnsupportedFeaturesAreNamed) {
    const std::string extra = R"("animations": [{"channels": [], "samplers": []}],
"materials": [{"pbrMetallicRoughness": {"metallicFactor": 0.3, "baseColorTexture": {"index": 0, "texCoord": 1,
  "extensions": {"KHR_texture_transform": {"scale": [2, 2]}}}}, "normalTexture": {"index": 0}, "alphaMode": "BLEND",
  "extensions": {"KHR_materials_clearcoat": {"clearcoatFactor": 1}}}],
"textures": [{"source": 0, "sampler": 0}],
"samplers": [{"wrapS": 33071}],
"images": [{"uri": ")" + png_uri() + R"("}],
)";
    std::string text = triangle_gltf(R"([{"mesh": 0, )" + camera_and_light + "}]", extra, ", \"material\": 0");
    text = with(text, R"("extensionsUsed": ["KHR_lights_punctual"],)",
                R"("extensionsUsed": ["KHR_lights_punctual", "KHR_texture_transform", "KHR_materials_clearcoat"],)");
    EXPECT_EQ(warnings_of(text),
              "s.gltf:3:43: warning: extension 'KHR_texture_transform' is not supported; it is ignored (at extensionsUsed[1])\n"
              "s.gltf:3:68: warning: extension 'KHR_materials_clearcoat' is not supported; it is ignored (at extensionsUsed[2])\n"
              "s.gltf:7:15: warning: animations are not supported; the scene is rendered without them (at animations)\n"
              "s.gltf:10:45: warning: material 0: extension 'KHR_materials_clearcoat' is not supported; it is ignored (at "
              "materials[0].extensions.KHR_materials_clearcoat)\n"
              "s.gltf:9:82: warning: material 0: 'normalTexture' is not supported; the mesh's normals are used (at "
              "materials[0].normalTexture)\n"
              "s.gltf:8:59: warning: material 0: metallicFactor 0.3 is rendered as 0 (no blend of metal and dielectric) (at "
              "materials[0].pbrMetallicRoughness.metallicFactor)\n"
              "s.gltf:8:84: warning: baseColorTexture uses TEXCOORD_1; TEXCOORD_0 is used (at "
              "materials[0].pbrMetallicRoughness.baseColorTexture)\n"
              "s.gltf:8:84: warning: KHR_texture_transform is not supported; the texture is mapped untransformed (at "
              "materials[0].pbrMetallicRoughness.baseColorTexture)\n"
              "s.gltf:12:14: warning: sampler 0: wrap modes other than REPEAT are not supported; the texture repeats (at samplers[0])\n");
    // The same image missing: tinygltf's warnings, then our error where the image is needed.
    EXPECT_EQ(errors_of(with(text, png_uri(), "missing.png")).substr(0, 48), "s.gltf: warning: File not found : missing.png\ns.");
    EXPECT_NE(errors_of(with(text, png_uri(), "missing.png")).find("s.gltf:13:12: error: image 0 'missing.png' could not be read (at images[0])\n"),
              std::string::npos);
}
