// The glTF importer's state while it turns a tinygltf model into a Scene: the model, the JSON
// tree it came from (for line:col in messages), and what was made of each material. One file
// per part: importer.cpp (parsing, the node hierarchy, cameras, the checks at the end),
// accessors.cpp (typed reads of accessors with every bound checked), importer_meshes.cpp,
// importer_materials.cpp (metallic-roughness to neumann's BSDFs, baseColor textures),
// importer_lights.cpp (KHR_lights_punctual and its photometric units). Private to scene_file/gltf/.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <tiny_gltf.h>

#include "scene/loaders/json.h"
#include "scene/scene.h"
#include "scene_file/pbrt/importer.h"
#include "scene_file/render_settings.h"

namespace neumann::gltf {

/// One step of a path into the glTF JSON: a member name or an array index.
struct Key {
    Key(const char* k) : name(k) {}  // NOLINT(google-explicit-constructor)
    Key(int i) : index(i) {}         // NOLINT(google-explicit-constructor)
    const char* name = nullptr;
    int index = -1;
};

/// A number as messages show it ("0.3", not "0.300000").
std::string num(double v);

/// Lumens per watt at 555 nm: glTF's candela (point, spot) and lux (directional) become W/sr and
/// W/m^2 by dividing by it (docs/scene_import.md).
inline constexpr float lumens_per_watt = 683.0f;

class Importer {
  public:
    Importer(Scene& scene, RenderSettings& settings, Diagnostics& diag, size_t max_triangles);

    /// Reads a .gltf text or a .glb file's bytes and fills the scene.
    void run(std::string_view bytes, const std::string& name, const std::string& base_dir);

    /// Where the value at `path` starts (the deepest part of the path that exists), with the
    /// path spelled as in JSON ("meshes[0].primitives[1].mode").
    SourceLoc at(std::initializer_list<Key> path) const;

  private:
    // importer.cpp
    bool parse(std::string_view bytes, const std::string& base_dir);
    void warn_unsupported();
    void node(int index, const Transform& parent, std::vector<int>& stack);
    std::optional<Transform> local_transform(const tinygltf::Node& n, int index);
    void camera(int camera_index, int node_index, const Transform& to_world);
    void default_camera();
    void finish();

    // importer_meshes.cpp
    void mesh(int mesh_index, int node_index, const Transform& to_world);
    void primitive(int mesh_index, int prim_index, const Transform& to_world);

    // accessors.cpp
    /// The bytes of accessor `index`, checked to lie inside its buffer view and buffer: element i
    /// starts at data + i * stride. nullptr after an error at `where` (the reference to it).
    const unsigned char* accessor_data(int index, size_t& stride, std::initializer_list<Key> where);
    /// A float attribute of `components` per element (FLOAT, or normalized integers mapped to
    /// [0, 1] where allow_normalized); false after an error.
    bool read_floats(int index, int components, bool allow_normalized, std::vector<float>& out,
                     std::initializer_list<Key> where, const char* what);
    /// Indices of any of glTF's index types (UNSIGNED_BYTE, _SHORT, _INT); false after an error.
    bool read_indices(int index, std::vector<uint32_t>& out, std::initializer_list<Key> where);

    // importer_materials.cpp
    struct MadeMaterial {
        uint32_t index = 0;           // into the scene's materials
        pbrt::AreaLightDesc emission;  // present when the material emits
    };
    const MadeMaterial& material(int index);
    MadeMaterial make_material(int index);
    /// The baseColor texture as a scene texture, or -1 (after a warning or an error).
    int base_color_texture(int material_index, const tinygltf::TextureInfo& info);

    // importer_lights.cpp
    void light(int light_index, int node_index, const Transform& to_world);

    Scene& scene_;
    RenderSettings& settings_;
    Diagnostics& diag_;
    size_t max_triangles_;
    bool over_limit_ = false;
    std::string name_;
    tinygltf::Model model_;
    std::optional<json::Value> json_;
    std::map<int, MadeMaterial> material_cache_;  // glTF material (-1: the default) -> what was made
    std::map<int, int> texture_cache_;        // glTF image -> scene texture
    std::map<int, std::string> image_bytes_;  // glTF image -> its encoded bytes (decoded on use)
    bool camera_made_ = false;
    std::string camera_node_;  // the node whose camera is used, for the note about others
    int cameras_skipped_ = 0;

    friend bool store_image_bytes(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*);
};

}  // namespace neumann::gltf
