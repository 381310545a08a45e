// Entry points of the glTF importer: run the Importer over the bytes and finish the scene.
#include "scene_file/gltf/gltf_scene.h"

#include <algorithm>
#include <filesystem>

#include "core/read_file.h"
#include "scene_file/gltf/importer.h"

namespace neumann {

LoadedScene load_gltf_scene_from_memory(std::string_view bytes, const std::string& name, const std::string& base_dir,
                                        Diagnostics& diag, const SceneLoadOptions& options) {
    LoadedScene out;
    auto scene = std::make_unique<Scene>();
    scene->file = name;
    gltf::Importer importer(*scene, out.settings, diag, std::min(options.max_triangles, size_t(0xFFFFFFFFu / 3)));
    importer.run(bytes, name, base_dir);
    if (diag.has_errors()) return out;
    if (options.build_accel) scene->finalize(options.accel);
    out.scene = std::move(scene);
    return out;
}

LoadedScene load_gltf_scene(const std::string& path, Diagnostics& diag, const SceneLoadOptions& options) {
    std::string error;
    auto bytes = read_whole_file(path, error);
    if (!bytes) {
        diag.error(SourceLoc{path}, error);
        return {};
    }
    return load_gltf_scene_from_memory(*bytes, path, std::filesystem::path(path).parent_path().string(), diag, options);
}

}  // namespace neumann
