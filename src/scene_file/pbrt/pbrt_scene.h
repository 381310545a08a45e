// pbrt-v4 scene files (docs/scene_import.md): the same LoadedScene as the JSON format, with the
// file's options mapped to RenderSettings. What neumann cannot render the same way is a warning
// with the directive's file:line:col; malformed input is an error there.
#pragma once
#include <string>
#include <string_view>

#include "core/diagnostics.h"
#include "scene_file/scene_file.h"

namespace neumann {

/// Loads a .pbrt file; relative paths (Include, meshes, images) resolve against its folder, as
/// pbrt-v4 resolves them against the main file's. No scene when diag has errors.
LoadedScene load_pbrt_scene(const std::string& path, Diagnostics& diag, const SceneLoadOptions& options = {});

/// Same from text in memory; base_dir resolves relative paths, name labels the messages.
LoadedScene load_pbrt_scene_from_string(std::string_view text, const std::string& name, const std::string& base_dir,
                                        Diagnostics& diag, const SceneLoadOptions& options = {});

}  // namespace neumann
