// Entry points of the Mitsuba 3 importer: run the Importer over the file and finish the scene.
#include "scene_file/mitsuba/mitsuba_scene.h"

#include <algorithm>

#include "scene_file/mitsuba/importer.h"

namespace neumann {

namespace {

LoadedScene import_mitsuba(const std::string* path, std::string_view text, const std::string& name, const std::string& base_dir,
                   Diagnostics& diag, const SceneLoadOptions& options) {
    LoadedScene out;
    auto scene = std::make_unique<Scene>();
    scene->file = name;
    mitsuba::Importer importer(*scene, out.settings, diag, std::min(options.max_triangles, size_t(0xFFFFFFFFu / 3)),
                               options.defines);
    if (path) importer.parse_file(*path);
    else importer.parse_text(text, name, base_dir);
    importer.finish(SourceLoc{name});
    if (diag.has_errors()) return out;
    if (options.build_accel) scene->finalize(options.accel);
    out.scene = std::move(scene);
    return out;
}

}  // namespace

LoadedScene load_mitsuba_scene(const std::string& path, Diagnostics& diag, const SceneLoadOptions& options) {
    return import_mitsuba(&path, {}, path, "", diag, options);
}

LoadedScene load_mitsuba_scene_from_string(std::string_view text, const std::string& name, const std::string& base_dir,
                                           Diagnostics& diag, const SceneLoadOptions& options) {
    return import_mitsuba(nullptr, text, name, base_dir, diag, options);
}

}  // namespace neumann
