// JSON scene loading. Every value read keeps its location, every key must be known, and every
// number is checked for the range that makes sense for it, so a broken file gets one clear
// message per mistake: "scene.json:41:9: error: material 'glas' is not defined (at shapes[2].material)".
#include "scene_file/scene_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/read_file.h"
#include "scene_file/gltf/gltf_scene.h"
#include "scene_file/mitsuba/mitsuba_scene.h"
#include "scene_file/pbrt/pbrt_scene.h"
#include "scene_file/scene_builder.h"

namespace neumann {

namespace fs = std::filesystem;

void SceneBuilder::build(const Value& root) {
    if (!r_.expect_object(root, "", "the scene")) return;
    const int errors_before = r_.diag().error_count();
    if (const Value* v = root.find("camera")) read_camera(*v, "camera");
    else r_.error(root, "", "missing required key 'camera'");
    if (const Value* v = root.find("integrator")) read_integrator(*v, "integrator");
    if (const Value* v = root.find("sampler")) read_sampler(*v, "sampler");
    if (const Value* v = root.find("film")) read_film(*v, "film");
    default_material_ = add_material("", Bsdf(Lambert{.albedo = Spectrum(0.5f)}), -1);
    if (const Value* v = root.find("materials")) read_materials(*v, "materials");
    if (const Value* v = root.find("prototypes")) read_prototypes(*v, "prototypes");
    if (const Value* v = root.find("shapes")) read_shapes(*v, "shapes");
    if (const Value* v = root.find("lights")) read_lights(*v, "lights");
    r_.check_keys(root, "", "the scene", {"camera", "integrator", "sampler", "film", "materials", "prototypes", "shapes", "lights"});
    // An environment counts as a light. The debug views (ao, normals, albedo) need none, and
    // after an error the scene is not rendered anyway.
    const std::string& integrator = settings_.integrator;
    const bool needs_light = integrator != "ao" && integrator != "normals" && integrator != "albedo";
    if (scene_.lights.empty() && needs_light && r_.diag().error_count() == errors_before)
        r_.warning(root, "", "the scene has no lights and no emitting shapes; it will render black");
}

std::optional<Bsdf> SceneBuilder::build_material(const Value& m) {
    // Checked before reading, which would load the texture.
    if (m.is_object())
        for (const char* key : {"albedo", "diffuse"})
            if (const Value* v = m.find(key); v && v->is_object()) {
                r_.error(*v, key, "a texture cannot be set here; change it in the scene file");
                return std::nullopt;
            }
    auto read = read_material(m, "");
    if (!read) return std::nullopt;
    if (read->second >= 0) {
        r_.error(m, "", "a texture cannot be set here; change it in the scene file");
        return std::nullopt;
    }
    return read->first;
}

namespace {

LoadedScene build_scene(const Value& root, const std::string& name, const std::string& base_dir, Diagnostics& diag,
                        const SceneLoadOptions& options) {
    LoadedScene out;
    auto scene = std::make_unique<Scene>();
    scene->file = name;
    ValueReader reader(name, base_dir, diag);
    SceneBuilder builder(reader, *scene, out.settings, std::min(options.max_triangles, size_t(0xFFFFFFFFu / 3)));
    builder.build(root);
    if (diag.has_errors()) return out;
    if (options.build_accel) scene->finalize(options.accel);
    out.scene = std::move(scene);
    return out;
}

}  // namespace

LoadedScene load_scene_from_string(std::string_view text, const std::string& name, const std::string& base_dir,
                                   Diagnostics& diag, const SceneLoadOptions& options) {
    auto root = json::parse(text, name, diag);
    if (!root) return {};
    return build_scene(*root, name, base_dir, diag, options);
}

std::optional<Bsdf> read_material_text(std::string_view text, const std::string& name, Diagnostics& diag) {
    auto root = json::parse(text, name, diag);
    if (!root) return std::nullopt;
    Scene scratch;  // where a texture would have gone
    RenderSettings settings;
    ValueReader reader(name, ".", diag);
    SceneBuilder builder(reader, scratch, settings, 0);
    const std::optional<Bsdf> bsdf = builder.build_material(*root);
    if (diag.has_errors()) return std::nullopt;
    return bsdf;
}

LoadedScene load_scene(const std::string& path, Diagnostics& diag, const SceneLoadOptions& options) {
    std::string ext = fs::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".pbrt") return load_pbrt_scene(path, diag, options);
    if (ext == ".xml") return load_mitsuba_scene(path, diag, options);
    if (ext == ".gltf" || ext == ".glb") return load_gltf_scene(path, diag, options);
    std::string error;
    auto text = read_whole_file(path, error);
    if (!text) {
        diag.error(SourceLoc{path}, error);
        return {};
    }
    std::string base = fs::path(path).parent_path().string();
    return load_scene_from_string(*text, path, base, diag, options);
}

}  // namespace neumann
