// The reader of the native scene format's top level, split by what it reads: settings_reader.cpp
// (camera, integrator, sampler, film), materials_reader.cpp, shapes_reader.cpp, lights_reader.cpp.
// Private to scene_file/; the public entry point is scene_file.h.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scene/loaders/obj_loader.h"
#include "scene/scene.h"
#include "scene_file/render_settings.h"
#include "scene_file/value_reader.h"

namespace neumann {

class SceneBuilder {
  public:
    SceneBuilder(ValueReader& r, Scene& scene, RenderSettings& settings, size_t max_triangles)
        : r_(r), scene_(scene), settings_(settings), max_triangles_(max_triangles) {}

    /// Reads the whole file into the scene and the settings; problems go to the reader's diagnostics.
    void build(const Value& root);
    /// Reads one material object (read_material_text in scene_file.h).
    std::optional<Bsdf> build_material(const Value& m);

  private:
    struct MaterialTable {
        std::map<std::string, uint32_t> by_name;
        std::vector<std::string> names;
    };
    struct Emission { Spectrum radiance; bool two_sided = false; bool present = false; };
    enum class TexelData { Colour, Raw, Coverage };

    // settings_reader.cpp
    void read_camera(const Value& v, const std::string& path);
    void read_integrator(const Value& v, const std::string& path);
    void read_sampler(const Value& v, const std::string& path);
    void read_film(const Value& v, const std::string& path);

    // materials_reader.cpp
    uint32_t add_material(const std::string& name, const Bsdf& bsdf, int texture);
    int load_texture(const std::string& file, const Value& at, const std::string& path);
    /// A colour that may be a texture: [r,g,b], a number, or {"texture": "file.png"}.
    Spectrum read_albedo(const Value& m, const std::string& key, const std::string& path, Spectrum def, int& texture);
    float read_roughness(const Value& m, const std::string& path);
    std::optional<std::pair<Bsdf, int>> read_material(const Value& m, const std::string& path);
    void read_materials(const Value& v, const std::string& path);
    /// A shape's "material": a name from "materials" or an inline material object.
    std::optional<uint32_t> shape_material(const Value& shape, const std::string& path);
    /// One MTL map as a texture slot, read once per file and meaning.
    TextureRef mtl_texture(const ObjTexture& t, TexelData kind, const ObjMaterial& m, const char* fallback,
                           const Value& at, const std::string& path);
    Material material_from_mtl(const ObjMaterial& m, const Value& at, const std::string& path, float bump_scale = 1);

    // shapes_reader.cpp
    Emission read_emission(const Value& shape, const std::string& path);
    /// Appends triangles in world space; per-face materials override mat when face_materials is given.
    void add_triangles(const TriangleMesh& mesh, const Transform& xf, uint32_t mat, const Emission& emission,
                       const std::vector<uint32_t>* face_materials = nullptr,
                       const std::vector<Emission>* face_emission = nullptr);
    void read_mesh(const Value& s, const std::string& path, const Transform& xf, std::optional<uint32_t> mat,
                   const Emission& emission);
    void read_shapes(const Value& v, const std::string& path);
    /// One shape placed by parent (the identity, or an instance's transform when a prototype is
    /// flattened); false when the triangle limit stops the scene.
    bool read_shape(const Value& s, const std::string& path, const Transform& parent,
                    std::optional<uint32_t> material_override, bool prototype = false);
    /// "prototypes": named shapes placed only by "instance" shapes.
    void read_prototypes(const Value& v, const std::string& path);
    void read_instance(const Value& s, const std::string& path, const Transform& xf, std::optional<uint32_t> mat);

    // lights_reader.cpp
    void read_lights(const Value& v, const std::string& path);

    ValueReader& r_;
    Scene& scene_;
    RenderSettings& settings_;
    size_t max_triangles_;
    MaterialTable table_;
    uint32_t default_material_ = 0;
    std::map<std::string, int> texture_cache_;
    struct Prototype {
        const Value* shape;   // its JSON, read again at each instance when flattened
        std::string path;
        int32_t index;        // into Scene::prototypes; -1: flattened (emits, or a sphere)
    };
    std::map<std::string, Prototype> prototypes_;
    size_t prototype_triangles_ = 0;
};

}  // namespace neumann
