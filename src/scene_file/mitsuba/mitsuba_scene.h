// Mitsuba 3 XML scene files (docs/scene_import.md): the same LoadedScene as the JSON format, with
// the file's sensor, film, sampler and integrator mapped to RenderSettings. What neumann cannot
// render the same way is a warning with the element's file:line:col; malformed input is an error
// there.
#pragma once
#include <string>
#include <string_view>

#include "core/diagnostics.h"
#include "scene_file/scene_file.h"

namespace neumann {

/// Loads a Mitsuba 3 .xml file; relative paths (includes, meshes, images) resolve against its
/// folder. No scene when diag has errors.
LoadedScene load_mitsuba_scene(const std::string& path, Diagnostics& diag, const SceneLoadOptions& options = {});

/// Same from text in memory; base_dir resolves relative paths, name labels the messages.
LoadedScene load_mitsuba_scene_from_string(std::string_view text, const std::string& name, const std::string& base_dir,
                                           Diagnostics& diag, const SceneLoadOptions& options = {});

}  // namespace neumann
