// The native JSON scene format (docs/SCENE_FORMAT.md): parse, validate with file:line:col and
// JSON-path diagnostics, load referenced meshes and images, and assemble a Scene and the render
// settings the file asks for.
#pragma once
#include <optional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>
#include "core/diagnostics.h"
#include "scene/scene.h"
#include "scene_file/render_settings.h"

namespace neumann {

struct SceneLoadOptions {
    AccelKind accel = AccelKind::Bvh;
    bool build_accel = true;  // false: parse and validate only
    // More triangles than this (after any shape) is an error; vertex indices are 32-bit, so the
    // limit is never above 2^32 / 3.
    size_t max_triangles = size_t(1) << 30;
    // Mitsuba's `-D name=value`: these values replace the file's <default>s (Mitsuba .xml only).
    std::vector<std::pair<std::string, std::string>> defines;
};

/// What a scene file holds: the scene to render and how to render it.
struct LoadedScene {
    std::unique_ptr<Scene> scene;  // nullptr when the file has errors
    RenderSettings settings;
    explicit operator bool() const { return scene != nullptr; }
};

/// Loads a scene file, JSON, pbrt-v4 (by the extension .pbrt; scene_file/pbrt/pbrt_scene.h),
/// Mitsuba 3 (.xml; scene_file/mitsuba/mitsuba_scene.h) or glTF 2.0 (.gltf, .glb; scene_file/gltf/gltf_scene.h);
/// relative paths resolve against its folder. No scene when diag has errors.
LoadedScene load_scene(const std::string& path, Diagnostics& diag, const SceneLoadOptions& options = {});

/// Same from text in memory; base_dir resolves relative paths, name labels the messages.
LoadedScene load_scene_from_string(std::string_view text, const std::string& name, const std::string& base_dir,
                                   Diagnostics& diag, const SceneLoadOptions& options = {});

/// One material written as the scene format's material object (`{"type": "plastic", "albedo":
/// [...], "roughness": 0.1}`), read with the scene reader's own checks and messages (name labels
/// them). Materials whose colours are textures are refused: a texture belongs to a scene file.
/// No BSDF when diag has errors.
std::optional<Bsdf> read_material_text(std::string_view text, const std::string& name, Diagnostics& diag);

}  // namespace neumann
