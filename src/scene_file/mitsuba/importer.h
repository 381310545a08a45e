// The Mitsuba 3 importer's state while it reads a scene: the parsed files (kept alive for their
// elements), <default> values, the elements with an id, and what was made of each (materials,
// textures). One file per part: importer.cpp (the scene element, includes, ids and refs),
// importer_sensors.cpp (sensor, film, filter, sampler, integrator), importer_bsdfs.cpp (bsdfs
// and textures), importer_shapes.cpp, importer_emitters.cpp. Private to scene_file/mitsuba/.
#pragma once
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "scene/scene.h"
#include "scene_file/mitsuba/parameters.h"
#include "scene_file/pbrt/importer.h"
#include "scene_file/render_settings.h"

namespace neumann::mitsuba {

/// A texture as far as neumann can use it: a constant times at most one image.
struct TextureValue {
    Spectrum constant{1.0f};
    TextureRef image;
};

class Importer {
  public:
    /// defines: the command line's -D name=value, which take the place of the file's <default>s.
    Importer(Scene& scene, RenderSettings& settings, Diagnostics& diag, size_t max_triangles,
             const std::vector<std::pair<std::string, std::string>>& defines = {});

    /// Reads the main file (from disk, or `text` when given) and everything it includes.
    void parse_file(const std::string& path);
    void parse_text(std::string_view text, const std::string& name, const std::string& base_dir);
    /// After the last element: the camera and the check for lights.
    void finish(const SourceLoc& end);

  private:
    // importer.cpp
    /// Pass 1: <default>s, <include>s and ids, in file order; the other elements are queued.
    void collect(const XmlDocument& doc, bool main_file);
    const XmlDocument* load(const std::string& path, const SourceLoc* included_from);
    void include(const Element& e);
    /// The element a <ref id=...> names, checked to be one of the tags; nullopt after an error.
    std::optional<Element> deref(const Element& ref, std::initializer_list<const char*> tags);
    std::string resolve(const Element& at, const std::string& file) const;
    void top_level(const Element& e);
    /// Pass 2: the queued elements in order, then the bsdfs and textures no <ref> named.
    void run_queue();

    // importer_sensors.cpp
    void integrator(const Element& e);
    void sensor(const Element& e);
    void film(const Element& e);
    void rfilter(const Element& e);
    void sampler(const Element& e);
    void make_camera();

    // importer_bsdfs.cpp
    /// The material of a <bsdf> (cached per element, so a bsdf named by several refs is one material).
    uint32_t bsdf(const Element& e, bool two_sided = false);
    uint32_t make_bsdf(const Element& e, bool two_sided);
    TextureValue texture(const Element& e);
    /// A colour that may be a texture: a property or a nested <texture>/<ref> named `name`.
    Spectrum color_param(PropertyList& ps, const std::string& name, Spectrum def, bool reflectance, TextureRef* image);
    /// A float that could be a texture; only constants are supported.
    float float_param(PropertyList& ps, const std::string& name, float def);
    float ior_param(PropertyList& ps, const std::string& name, float def);
    /// GGX alpha of a rough bsdf (distribution, alpha, alpha_u/alpha_v).
    float roughness(PropertyList& ps, const std::string& what);
    int load_image(const std::string& path, bool srgb, const SourceLoc& at);

    // importer_shapes.cpp
    void shape(const Element& e);
    /// The prototype of a <shape type="shapegroup"> (built at its first use); -1 while it is
    /// being built.
    int32_t shape_group(const Element& group);
    void instance(PropertyList& ps, const Transform& to_world);
    bool over_triangle_limit(const SourceLoc& at);

    // importer_emitters.cpp
    void emitter(const Element& e);
    /// An <emitter type="area"> inside a shape.
    pbrt::AreaLightDesc area_emitter(const Element& e);

    struct CameraState {
        bool present = false;
        bool orthographic = false;
        Transform to_world;
        float fov = 46.79f;  // Mitsuba's default focal_length 50mm, along the diagonal
        std::string fov_axis = "diagonal";
        float aperture_radius = 0, focus_distance = 1;
        int width = 768, height = 576;
        float near_clip = 1e-2f, far_clip = 1e4f;  // Mitsuba's defaults
        SourceLoc loc, near_loc, far_loc;
    };
    struct OneSided {
        SourceLoc loc;
        std::string what;
    };

    Scene& scene_;
    RenderSettings& settings_;
    Diagnostics& diag_;
    size_t max_triangles_;
    bool over_limit_ = false;
    std::map<const void*, int32_t> groups_;  // shapegroup element -> Scene::prototypes index
    size_t prototype_triangles_ = 0;
    Substitution sub_;
    std::vector<std::pair<std::string, std::string>> defines_;
    std::set<std::string> default_names_;  // every <default>'s name, for the -D check
    std::vector<std::unique_ptr<XmlDocument>> docs_;
    std::vector<std::string> open_files_;  // the include chain, for loops
    std::vector<Element> queue_;           // top-level elements in file order
    std::map<std::string, Element> ids_;
    std::set<const void*> referenced_;  // elements some <ref> named
    std::map<const void*, uint32_t> bsdf_cache_;
    std::map<const void*, TextureValue> texture_cache_;
    std::map<std::string, int> image_cache_;
    std::string main_folder_;
    CameraState camera_;
    std::vector<OneSided> one_sided_;  // bsdfs outside a twosided, warned about together
    bool integrator_seen_ = false;
    int bsdf_depth_ = 0;  // twosided inside twosided, against a bsdf that names itself
    uint32_t default_material_ = 0;
};

}  // namespace neumann::mitsuba
