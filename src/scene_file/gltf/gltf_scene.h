// glTF 2.0 files, .gltf (JSON, buffers as files or data: URIs) and .glb (binary)
// (docs/scene_import.md): meshes, node transforms, metallic-roughness materials, emission,
// KHR_lights_punctual and cameras as the same LoadedScene as the JSON format. What neumann
// cannot render the same way is a warning naming it; malformed input is an error with the file
// name (and line:col in the JSON where it is known).
#pragma once
#include <string>
#include <string_view>

#include "core/diagnostics.h"
#include "scene_file/scene_file.h"

namespace neumann {

/// Loads a .gltf or .glb file (by its first bytes, not its name); relative URIs resolve against
/// its folder. No scene when diag has errors.
LoadedScene load_gltf_scene(const std::string& path, Diagnostics& diag, const SceneLoadOptions& options = {});

/// Same from the file's bytes in memory; base_dir resolves relative URIs, name labels the messages.
LoadedScene load_gltf_scene_from_memory(std::string_view bytes, const std::string& name, const std::string& base_dir,
                                        Diagnostics& diag, const SceneLoadOptions& options = {});

}  // namespace neumann
