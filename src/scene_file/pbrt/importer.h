// The pbrt-v4 importer's state while it reads a file: the graphics state with its attribute and
// transform stacks, named coordinate systems, materials, textures and object definitions, and the
// options block (camera, film, sampler, filter, integrator). One file per part:
// importer.cpp (directives, transforms, includes, instancing), importer_options.cpp,
// importer_materials.cpp, importer_shapes.cpp, importer_lights.cpp. Private to scene_file/pbrt/.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "geometry/mesh.h"
#include "scene/scene.h"
#include "scene_file/pbrt/parameters.h"
#include "scene_file/pbrt/tokenizer.h"
#include "scene_file/render_settings.h"

namespace neumann::pbrt {

/// A texture as far as neumann can use it: a constant times at most one image.
struct TextureValue {
    Spectrum constant{1.0f};
    TextureRef image;
};

struct AreaLightDesc {
    bool present = false;
    Spectrum L{1.0f};  // already times scale
    bool two_sided = false;
    float power = -1;  // > 0: normalise the radiance to emit this power (per shape, as pbrt-v4 does)
    SourceLoc loc;
};

struct GraphicsState {
    Transform ctm;  // object to world
    bool reverse_orientation = false;
    uint32_t material = 0;  // index into the scene's materials
    bool interface_material = false;  // "interface": the shape only bounds a medium and is not drawn
    AreaLightDesc area_light;
};

/// A shape in object space, ready to be placed: a mesh, or an analytic sphere about the origin.
struct ShapeRecord {
    TriangleMesh mesh;
    bool is_sphere = false;
    float radius = 1;
    Transform to_world;  // object to world (to instance space inside ObjectBegin)
    bool reverse_orientation = false;
    uint32_t material = 0;
    SourceLoc loc;
};

/// Puts a shape into the scene with its transform, emission and orientation rules: triangles wound
/// towards the mesh's shading normals where it has them, else flipped by reverse_orientation and
/// by transforms that swap handedness; a sphere stays analytic under a similarity transform.
/// Shared with the Mitsuba importer (scene_file/mitsuba/).
void place_shape(Scene& scene, const ShapeRecord& s, const Transform& to_world, const AreaLightDesc* light, Diagnostics& diag);
/// True once the scene holds more than max_triangles triangles (or positions for them); the
/// error is reported at `at` the first time only (`reported` remembers it). Shared with the
/// Mitsuba importer.
bool over_triangle_limit(const Scene& scene, size_t max_triangles, bool& reported, const SourceLoc& at,
                         Diagnostics& diag);
/// An image texture read once per (path, colour space) and kept in scene.textures: its index, or
/// -1 with an error at `at` (shared by the pbrt and Mitsuba importers).
int load_texture_image(Scene& scene, std::map<std::string, int>& cache, const std::string& path, bool srgb,
                       const SourceLoc& at, Diagnostics& diag);

/// "a", "b" (or none), for messages.
std::string list_of(const std::vector<std::string>& names);

class Importer {
  public:
    Importer(Scene& scene, RenderSettings& settings, Diagnostics& diag, std::string base_dir, size_t max_triangles);

    /// Parses one file; included_from is the Include directive that named it (nullptr for the main file).
    void parse_file(const std::string& path, const SourceLoc* included_from);
    void parse_text(std::string_view text, const std::string& name);
    /// After the last file: checks what was left open and sets the camera if WorldBegin never came.
    void finish(const SourceLoc& end);

  private:
    // importer.cpp
    void run(Tokenizer& tok);
    bool directive(Tokenizer& tok, const Token& d);
    bool read_numbers(Tokenizer& tok, const Token& d, size_t count, std::vector<float>& out, bool brackets_allowed);
    std::optional<std::string> read_string(Tokenizer& tok, const Token& d, const char* what);
    void apply(const Transform& t) { gs_.ctm = gs_.ctm * t; }
    void attribute_begin(const SourceLoc& at, char kind);
    void attribute_end(const SourceLoc& at, char kind, const char* directive_name);
    void include(Tokenizer& tok, const Token& d);
    void object_begin(const std::string& name, const SourceLoc& at);
    void object_end(const SourceLoc& at);
    void object_instance(const std::string& name, const SourceLoc& at);
    bool require_world(const SourceLoc& at, const std::string& what, bool inside);
    std::string resolve(const std::string& file) const;

    // importer_options.cpp
    void camera(const std::string& type, ParamSet& ps, const SourceLoc& at);
    void film(const std::string& type, ParamSet& ps, const SourceLoc& at);
    void sampler(const std::string& type, ParamSet& ps, const SourceLoc& at);
    void pixel_filter(const std::string& type, ParamSet& ps, const SourceLoc& at);
    void integrator(const std::string& type, ParamSet& ps, const SourceLoc& at);
    void make_camera();

    // importer_materials.cpp
    enum class SpectrumUse { Reflectance, Unbounded, Illuminant };
    /// A colour parameter: rgb, spectrum (named, sampled or an .spd file), blackbody, or (where
    /// image is given) a texture; def when absent or unusable.
    Spectrum spectrum_param(ParamSet& ps, const std::string& name, Spectrum def, SpectrumUse use,
                            TextureRef* image = nullptr);
    float float_param(ParamSet& ps, const std::string& name, float def);
    float roughness_alpha(ParamSet& ps, const std::string& what);
    /// Makes a material of pbrt type `type` (material index; interface set for "interface").
    uint32_t make_material(const std::string& type, ParamSet& ps, const SourceLoc& at, const std::string& name,
                           bool& interface);
    void material(const std::string& type, ParamSet& ps, const SourceLoc& at);
    void make_named_material(const std::string& name, ParamSet& ps, const SourceLoc& at);
    void named_material(const std::string& name, const SourceLoc& at);
    void texture(const std::string& name, const std::string& kind, const std::string& cls, ParamSet& ps, const SourceLoc& at);
    int load_image(const std::string& file, bool srgb, const SourceLoc& at);

    // importer_shapes.cpp
    void shape(const std::string& type, ParamSet& ps, const SourceLoc& at);
    /// Puts a shape into the scene with its transform, emission and orientation rules.
    void place_shape(const ShapeRecord& s, const Transform& to_world, const AreaLightDesc* light);
    bool over_triangle_limit(const SourceLoc& at);

    // importer_lights.cpp
    void light_source(const std::string& type, ParamSet& ps, const SourceLoc& at);
    void area_light_source(const std::string& type, ParamSet& ps, const SourceLoc& at);

    struct StackEntry {
        GraphicsState state;
        char kind;  // 'a' AttributeBegin, 't' TransformBegin, 'o' ObjectBegin
        SourceLoc loc;
    };
    struct ObjectDef {
        std::vector<ShapeRecord> shapes;
        SourceLoc loc;
        int32_t prototype = -1;  // into Scene::prototypes once instanced
    };
    struct PendingMaterial {
        uint32_t index;
        SourceLoc first_use;
    };
    struct CameraState {
        bool present = false;
        std::string type = "perspective";
        Transform camera_to_world;
        float fov = 90, lens_radius = 0, focal_distance = 1e6f;
        std::optional<std::vector<float>> screen_window;
        SourceLoc loc;
        int width = 1280, height = 720;
    };

    Scene& scene_;
    RenderSettings& settings_;
    Diagnostics& diag_;
    std::string base_dir_;
    size_t max_triangles_;
    int include_depth_ = 0;

    GraphicsState gs_;
    std::vector<StackEntry> stack_;
    bool world_begun_ = false;
    bool over_limit_ = false;
    size_t prototype_triangles_ = 0;  // triangles of instanced objects, stored once each
    std::map<std::string, Transform> named_coordinate_systems_;
    std::map<std::string, uint32_t> named_materials_;
    std::map<std::string, bool> named_interfaces_;
    std::map<std::string, PendingMaterial> pending_materials_;
    std::map<std::string, TextureValue> spectrum_textures_, float_textures_;
    std::map<std::string, int> image_cache_;
    std::map<std::string, ObjectDef> objects_;
    std::string current_object_;  // empty outside ObjectBegin
    CameraState camera_;
    uint32_t default_material_ = 0;
};

}  // namespace neumann::pbrt
