// Entry points of the pbrt-v4 importer: run the Importer over the file and finish the scene.
#include "scene_file/pbrt/pbrt_scene.h"

#include <algorithm>
#include <filesystem>

#include "scene_file/pbrt/importer.h"

namespace neumann {

namespace {

LoadedScene import_pbrt(const std::string* path, std::string_view text, const std::string& name, const std::string& base_dir,
                   Diagnostics& diag, const SceneLoadOptions& options) {
    LoadedScene out;
    auto scene = std::make_unique<Scene>();
    scene->file = name;
    pbrt::Importer importer(*scene, out.settings, diag, base_dir, std::min(options.max_triangles, size_t(0xFFFFFFFFu / 3)));
    if (path) importer.parse_file(*path, nullptr);
    else importer.parse_text(text, name);
    importer.finish(SourceLoc{name});
    if (diag.has_errors()) return out;
    if (options.build_accel) scene->finalize(options.accel);
    out.scene = std::move(scene);
    return out;
}

}  // namespace

LoadedScene load_pbrt_scene(const std::string& path, Diagnostics& diag, const SceneLoadOptions& options) {
    return import_pbrt(&path, {}, path, std::filesystem::path(path).parent_path().string(), diag, options);
}

LoadedScene load_pbrt_scene_from_string(std::string_view text, const std::string& name, const std::string& base_dir,
                                        Diagnostics& diag, const SceneLoadOptions& options) {
    return import_pbrt(nullptr, text, name, base_dir, diag, options);
}

}  // namespace neumann
