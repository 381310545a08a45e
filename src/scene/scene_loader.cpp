// JSON scene loading. Every value read keeps its location, every key must be known, and every
// number is checked for the range that makes sense for it, so a broken file gets one clear
// message per mistake: "scene.json:41:9: error: material 'glas' is not defined (at shapes[2].material)".
#include "scene/scene_loader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include "film/io/image_io.h"
#include "geometry/teapot.h"
#include "scene/loaders/json.h"
#include "scene/loaders/obj_loader.h"
#include "scene/loaders/ply_loader.h"
#include "core/read_file.h"

namespace neumann {

namespace fs = std::filesystem;
using json::Value;

namespace {

std::string member_path(const std::string& parent, const std::string& key) { return parent.empty() ? key : parent + "." + key; }
std::string index_path(const std::string& parent, size_t i) { return parent + "[" + std::to_string(i) + "]"; }

std::string list_names(const std::vector<std::string>& names) {
    std::string s;
    for (size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
    return s.empty() ? "none" : s;
}

/// Reads typed values out of the JSON tree, reporting every problem with its location.
class Reader {
  public:
    Reader(std::string file, std::string base_dir, Diagnostics& diag)
        : file_(std::move(file)), base_dir_(std::move(base_dir)), diag_(diag) {}

    SourceLoc loc(const Value& v, const std::string& path) const { return {file_, v.line, v.column, path}; }
    void error(const Value& v, const std::string& path, const std::string& msg) { diag_.error(loc(v, path), msg); }
    void warning(const Value& v, const std::string& path, const std::string& msg) { diag_.warning(loc(v, path), msg); }
    Diagnostics& diag() { return diag_; }
    const std::string& file() const { return file_; }

    std::string resolve(const std::string& p) const {
        fs::path fp(p);
        if (fp.is_absolute() || base_dir_.empty()) return p;
        return (fs::path(base_dir_) / fp).lexically_normal().string();
    }

    /// Reports members of obj that were never looked up and are not allowed, suggesting the
    /// closest allowed key. An allowed key is never "unknown", even when a reader returned early
    /// (a missing mesh file) before looking it up.
    void check_keys(const Value& obj, const std::string& path, const std::string& what,
                    const std::vector<std::string>& allowed) {
        if (!obj.is_object()) return;
        for (size_t i = 0; i < obj.object.size(); ++i) {
            if (i < obj.key_used.size() && obj.key_used[i]) continue;
            const std::string& key = obj.object[i].first;
            if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
            SourceLoc l{file_, i < obj.key_lines.size() ? obj.key_lines[i] : obj.line,
                        i < obj.key_columns.size() ? obj.key_columns[i] : obj.column, member_path(path, key)};
            std::string msg = "unknown key '" + key + "' for " + what;
            std::string near = closest_match(key, allowed);
            if (!near.empty()) msg += "; did you mean '" + near + "'?";
            else msg += " (expected one of: " + list_names(allowed) + ")";
            diag_.error(l, msg);
        }
    }

    bool expect_object(const Value& v, const std::string& path, const std::string& what) {
        if (v.is_object()) return true;
        error(v, path, what + " must be an object, not " + std::string(v.type_name()));
        return false;
    }

    /// A number that becomes a float: every float the scene holds comes through here, so a value
    /// that would turn into infinity (1e39) is an error with its location, like NaN.
    std::optional<float> number(const Value& v, const std::string& path) {
        auto d = finite_number(v, path);
        if (!d) return std::nullopt;
        // Doubles from FLT_MAX plus half an ulp on round to infinity; compare before converting
        // (an out-of-range conversion is undefined behaviour).
        constexpr double float_overflow = 0x1.ffffffp127;
        if (std::fabs(*d) >= float_overflow) {
            // Nine digits, so that a value just past the limit does not print as the limit.
            error(v, path, "number " + fmt_num(*d, 9) + " is out of the range of a float (largest magnitude " +
                               fmt_num(double(std::numeric_limits<float>::max()), 9) + ")");
            return std::nullopt;
        }
        return float(*d);
    }

    /// A number kept as a double: integers (a seed needs all 31 bits, which a float lacks).
    std::optional<double> finite_number(const Value& v, const std::string& path) {
        if (!v.is_number()) { error(v, path, std::string("expected a number, not ") + v.type_name()); return std::nullopt; }
        if (!std::isfinite(v.number)) { error(v, path, "number is not finite"); return std::nullopt; }
        return v.number;
    }

    float get_float(const Value& obj, const std::string& key, const std::string& path, float def,
                    float lo = -infinity, float hi = infinity, bool lo_open = false) {
        const Value* v = obj.find(key);
        if (!v) return def;
        std::string p = member_path(path, key);
        auto n = number(*v, p);
        if (!n) return def;
        const float f = *n;
        if (f < lo || f > hi || (lo_open && f == lo)) {
            std::string range = std::isinf(hi) ? (lo_open ? "> " : ">= ") + fmt_num(lo)
                                               : "in [" + fmt_num(lo) + ", " + fmt_num(hi) + "]";
            error(*v, p, "'" + key + "' must be " + range + ", got " + fmt_num(f));
            return def;
        }
        return f;
    }

    int get_int(const Value& obj, const std::string& key, const std::string& path, int def, int lo, int hi) {
        const Value* v = obj.find(key);
        if (!v) return def;
        std::string p = member_path(path, key);
        auto n = finite_number(*v, p);
        if (!n) return def;
        if (*n != std::floor(*n)) { error(*v, p, "'" + key + "' must be an integer, got " + fmt_num(*n)); return def; }
        if (*n < lo || *n > hi) {
            error(*v, p, "'" + key + "' must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + fmt_num(*n));
            return def;
        }
        return int(*n);
    }

    bool get_bool(const Value& obj, const std::string& key, const std::string& path, bool def) {
        const Value* v = obj.find(key);
        if (!v) return def;
        if (!v->is_bool()) { error(*v, member_path(path, key), std::string("'") + key + "' must be true or false, not " + v->type_name()); return def; }
        return v->boolean;
    }

    std::optional<std::string> get_string(const Value& obj, const std::string& key, const std::string& path, bool required) {
        const Value* v = obj.find(key);
        if (!v) {
            if (required) error(obj, path, "missing required key '" + key + "'");
            return std::nullopt;
        }
        if (!v->is_string()) { error(*v, member_path(path, key), std::string("'") + key + "' must be a string, not " + v->type_name()); return std::nullopt; }
        return v->string;
    }

    /// A 3-vector. required: missing is an error; otherwise def is returned.
    std::optional<Vec3f> vec3(const Value& v, const std::string& path) {
        if (!v.is_array()) { error(v, path, std::string("expected an array of 3 numbers, not ") + v.type_name()); return std::nullopt; }
        if (v.array.size() != 3) { error(v, path, "expected an array of 3 numbers, got " + std::to_string(v.array.size()) + " elements"); return std::nullopt; }
        Vec3f r;
        for (int i = 0; i < 3; ++i) {
            auto n = number(v.array[size_t(i)], index_path(path, size_t(i)));
            if (!n) return std::nullopt;
            r[i] = *n;
        }
        return r;
    }
    std::optional<Vec3f> get_vec3(const Value& obj, const std::string& key, const std::string& path, bool required) {
        const Value* v = obj.find(key);
        if (!v) {
            if (required) error(obj, path, "missing required key '" + key + "'");
            return std::nullopt;
        }
        return vec3(*v, member_path(path, key));
    }

    /// An RGB value: a 3-array or a single number (grey). Negative components are errors.
    std::optional<Spectrum> spectrum(const Value& v, const std::string& path, const std::string& key) {
        Spectrum s;
        if (v.is_number()) {
            auto n = number(v, path);
            if (!n) return std::nullopt;
            s = Spectrum(*n);
        } else {
            auto r = vec3(v, path);
            if (!r) return std::nullopt;
            s = Spectrum(r->x, r->y, r->z);
        }
        if (s.r < 0 || s.g < 0 || s.b < 0) { error(v, path, "'" + key + "' must not be negative"); return std::nullopt; }
        return s;
    }
    std::optional<Spectrum> get_spectrum(const Value& obj, const std::string& key, const std::string& path, bool required) {
        const Value* v = obj.find(key);
        if (!v) {
            if (required) error(obj, path, "missing required key '" + key + "'");
            return std::nullopt;
        }
        return spectrum(*v, member_path(path, key), key);
    }

    static std::string fmt_num(double f, int digits = 6) {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.*g", digits, f);
        return buf;
    }

  private:
    std::string file_, base_dir_;
    Diagnostics& diag_;
};

/// Parses {"scale": s | [x,y,z], "rotate": {"axis", "angle"} | [...], "translate": [...], "matrix": [16]}
/// into translate * rotate * scale * matrix.
Transform read_transform(Reader& r, const Value& v, const std::string& path) {
    if (!r.expect_object(v, path, "'transform'")) return {};
    Transform scale, rotate, translate, matrix;
    if (const Value* s = v.find("scale")) {
        std::string p = member_path(path, "scale");
        if (s->is_number()) {
            auto n = r.number(*s, p);
            if (n && *n != 0) scale = Transform::scale(Vec3f(*n));
            else if (n) r.error(*s, p, "scale must not be zero");
        } else if (auto sv = r.vec3(*s, p)) {
            if (sv->x == 0 || sv->y == 0 || sv->z == 0) r.error(*s, p, "scale must not be zero");
            else scale = Transform::scale(*sv);
        }
    }
    auto one_rotation = [&](const Value& rv, const std::string& p) -> Transform {
        if (!r.expect_object(rv, p, "a rotation")) return {};
        auto axis = r.get_vec3(rv, "axis", p, true);
        float angle = r.get_float(rv, "angle", p, 0);
        if (!rv.find("angle")) r.error(rv, p, "missing required key 'angle' (degrees)");
        r.check_keys(rv, p, "a rotation", {"axis", "angle"});
        if (!axis) return {};
        if (length_squared(*axis) == 0) { r.error(rv, member_path(p, "axis"), "rotation axis must not be zero"); return {}; }
        return Transform::rotate(angle, *axis);
    };
    if (const Value* rv = v.find("rotate")) {
        std::string p = member_path(path, "rotate");
        if (rv->is_array()) {
            for (size_t i = 0; i < rv->array.size(); ++i) rotate = one_rotation(rv->array[i], index_path(p, i)) * rotate;
        } else {
            rotate = one_rotation(*rv, p);
        }
    }
    if (auto t = r.get_vec3(v, "translate", path, false)) translate = Transform::translate(*t);
    if (const Value* m = v.find("matrix")) {
        std::string p = member_path(path, "matrix");
        if (!m->is_array() || m->array.size() != 16) {
            r.error(*m, p, "'matrix' must be an array of 16 numbers (row-major 4x4)");
        } else {
            Mat4 mm;
            bool ok = true;
            for (size_t i = 0; i < 16; ++i) {
                auto n = r.number(m->array[i], index_path(p, i));
                if (!n) { ok = false; break; }
                mm.m[i / 4][i % 4] = *n;
            }
            if (ok) {
                auto inv = mm.inverse();
                if (!inv) r.error(*m, p, "'matrix' is singular");
                else matrix = Transform(mm, *inv);
            }
        }
    }
    r.check_keys(v, path, "'transform'", {"scale", "rotate", "translate", "matrix"});
    return translate * rotate * scale * matrix;
}

struct MaterialTable {
    std::map<std::string, uint32_t> by_name;
    std::vector<std::string> names;
};

/// Area-weighted vertex normals for meshes that come without any (scanned PLY/OBJ models).
void compute_smooth_normals(TriangleMesh& mesh) {
    mesh.normals.assign(mesh.positions.size(), Vec3f(0.0f));
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
        const Vec3f n = cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
        if (!is_finite(n)) continue;
        for (uint32_t v : {a, b, c}) mesh.normals[v] += n;
    }
    for (Vec3f& n : mesh.normals) {
        float l = length(n);
        n = l > 0 ? n / l : Vec3f(0.0f);
    }
}

class SceneBuilder {
  public:
    SceneBuilder(Reader& r, Scene& scene, size_t max_triangles)
        : r_(r), scene_(scene), max_triangles_(max_triangles) {}

    void build(const Value& root) {
        if (!r_.expect_object(root, "", "the scene")) return;
        const int errors_before = r_.diag().error_count();
        if (const Value* v = root.find("camera")) read_camera(*v, "camera");
        else r_.error(root, "", "missing required key 'camera'");
        if (const Value* v = root.find("integrator")) read_integrator(*v, "integrator");
        if (const Value* v = root.find("sampler")) read_sampler(*v, "sampler");
        if (const Value* v = root.find("film")) read_film(*v, "film");
        default_material_ = add_material("", Bsdf(Lambert{.albedo = Spectrum(0.5f)}), -1);
        if (const Value* v = root.find("materials")) read_materials(*v, "materials");
        if (const Value* v = root.find("shapes")) read_shapes(*v, "shapes");
        if (const Value* v = root.find("lights")) read_lights(*v, "lights");
        r_.check_keys(root, "", "the scene", {"camera", "integrator", "sampler", "film", "materials", "shapes", "lights"});
        // An environment counts as a light. The debug views (ao, normals, albedo) need none, and
        // after an error the scene is not rendered anyway.
        const std::string& integrator = scene_.settings.integrator;
        const bool needs_light = integrator != "ao" && integrator != "normals" && integrator != "albedo";
        if (scene_.lights.empty() && needs_light && r_.diag().error_count() == errors_before)
            r_.warning(root, "", "the scene has no lights and no emitting shapes; it will render black");
    }

  private:
    Reader& r_;
    Scene& scene_;
    size_t max_triangles_;
    MaterialTable table_;
    uint32_t default_material_ = 0;
    std::map<std::string, int> texture_cache_;

    // ---------------------------------------------------------------- camera and settings
    void read_camera(const Value& v, const std::string& path) {
        if (!r_.expect_object(v, path, "'camera'")) return;
        std::string type = r_.get_string(v, "type", path, false).value_or("perspective");
        if (type != "perspective" && type != "thinlens") {
            r_.error(*v.find("type"), member_path(path, "type"), "unknown camera type '" + type + "' (expected perspective or thinlens)");
        }
        CameraDesc d;
        d.position = r_.get_vec3(v, "position", path, true).value_or(d.position);
        d.look_at = r_.get_vec3(v, "look_at", path, true).value_or(d.look_at);
        d.up = r_.get_vec3(v, "up", path, false).value_or(d.up);
        d.fov_deg = r_.get_float(v, "fov", path, 40, 0, 180, true);
        if (d.fov_deg >= 180) r_.error(*v.find("fov"), member_path(path, "fov"), "'fov' must be below 180 degrees");
        if (const Value* res = v.find("resolution")) {
            std::string p = member_path(path, "resolution");
            if (!res->is_array() || res->array.size() != 2) {
                r_.error(*res, p, "'resolution' must be an array of 2 integers [width, height]");
            } else {
                int wh[2] = {512, 512};
                for (int i = 0; i < 2; ++i) {
                    auto n = r_.finite_number(res->array[size_t(i)], index_path(p, size_t(i)));
                    if (!n) continue;
                    if (*n != std::floor(*n) || *n < 1 || *n > 16384)
                        r_.error(res->array[size_t(i)], index_path(p, size_t(i)), "resolution must be an integer in [1, 16384]");
                    else wh[i] = int(*n);
                }
                d.width = wh[0];
                d.height = wh[1];
            }
        }
        if (type == "thinlens") {
            d.aperture_radius = r_.get_float(v, "aperture", path, 0, 0);
            d.focus_distance = r_.get_float(v, "focus_distance", path, length(d.look_at - d.position), 0, infinity, true);
        }
        Vec3f fwd = d.look_at - d.position;
        if (length_squared(fwd) == 0) r_.error(v, path, "camera 'position' and 'look_at' coincide");
        else if (length_squared(cross(fwd, d.up)) == 0) r_.error(v, path, "camera 'up' is parallel to the viewing direction");
        std::vector<std::string> keys = {"type", "position", "look_at", "up", "fov", "resolution"};
        if (type == "thinlens") { keys.push_back("aperture"); keys.push_back("focus_distance"); }
        r_.check_keys(v, path, "a " + type + " camera", keys);
        scene_.camera = Camera(d);
    }

    /// "type" and "max_depth" are common to every integrator; every other key is a parameter of
    /// the block's type, kept with its location for that integrator's declaration to check.
    void read_integrator(const Value& v, const std::string& path) {
        if (!r_.expect_object(v, path, "'integrator'")) return;
        auto& s = scene_.settings;
        s.integrator_loc = r_.loc(v, path);
        if (auto t = r_.get_string(v, "type", path, false)) s.integrator = *t;
        s.max_depth = r_.get_int(v, "max_depth", path, s.max_depth, 0, 1 << 16);
        for (size_t i = 0; i < v.object.size(); ++i) {
            const auto& [key, value] = v.object[i];
            if (key == "type" || key == "max_depth") continue;
            const std::string p = member_path(path, key);
            IntegratorParamEntry e;
            e.name = key;
            e.key_loc = SourceLoc{r_.file(), i < v.key_lines.size() ? v.key_lines[i] : v.line,
                                  i < v.key_columns.size() ? v.key_columns[i] : v.column, p};
            e.value_loc = r_.loc(value, p);
            if (value.is_bool()) e.value = value.boolean;
            else if (value.is_string()) e.value = value.string;
            else if (value.is_number()) {
                auto n = r_.finite_number(value, p);
                if (!n) continue;
                e.value = *n;
            } else {
                r_.error(value, p, "integrator parameter '" + key + "' must be a bool, a number or a string, not " +
                                       value.type_name());
                continue;
            }
            s.integrator_params.push_back(std::move(e));
        }
    }

    void read_sampler(const Value& v, const std::string& path) {
        if (!r_.expect_object(v, path, "'sampler'")) return;
        auto& s = scene_.settings;
        if (auto t = r_.get_string(v, "type", path, false)) {
            if (!parse_sampler_kind(*t, s.sampler))
                r_.error(*v.find("type"), member_path(path, "type"), "unknown sampler '" + *t + "' (expected independent, stratified or sobol)");
        }
        s.spp = r_.get_int(v, "spp", path, s.spp, 1, 1 << 24);
        s.seed = uint64_t(r_.get_int(v, "seed", path, int(s.seed), 0, 0x7fffffff));
        r_.check_keys(v, path, "'sampler'", {"type", "spp", "seed"});
    }

    void read_film(const Value& v, const std::string& path) {
        if (!r_.expect_object(v, path, "'film'")) return;
        auto& s = scene_.settings;
        if (auto f = r_.get_string(v, "filter", path, false)) {
            if (*f == "box") s.filter = FilterKind::Box;
            else if (*f == "gaussian") s.filter = FilterKind::Gaussian;
            else r_.error(*v.find("filter"), member_path(path, "filter"), "unknown filter '" + *f + "' (expected box or gaussian)");
        }
        if (auto t = r_.get_string(v, "tonemap", path, false)) {
            if (!parse_tone_curve(*t, s.tonemap))
                r_.error(*v.find("tonemap"), member_path(path, "tonemap"), "unknown tone map '" + *t + "' (expected none, reinhard or filmic)");
        }
        s.exposure = r_.get_float(v, "exposure", path, s.exposure, -64, 64);
        r_.check_keys(v, path, "'film'", {"filter", "tonemap", "exposure"});
    }

    // ---------------------------------------------------------------- materials
    uint32_t add_material(const std::string& name, const Bsdf& bsdf, int texture) {
        scene_.materials.push_back(Material{name, bsdf, texture});
        return uint32_t(scene_.materials.size() - 1);
    }

    int load_texture(const std::string& file, const Value& at, const std::string& path) {
        std::string resolved = r_.resolve(file);
        if (auto it = texture_cache_.find(resolved); it != texture_cache_.end()) return it->second;
        Diagnostics local;
        auto img = read_image(resolved, local);
        if (!img) {
            std::string why = local.entries().empty() ? "unreadable" : local.entries().front().message;
            r_.error(at, path, "cannot read texture '" + resolved + "': " + why);
            return -1;
        }
        scene_.textures.push_back(Texture{std::move(*img), resolved});
        int id = int(scene_.textures.size() - 1);
        texture_cache_[resolved] = id;
        return id;
    }

    /// A colour that may be a texture: [r,g,b], a number, or {"texture": "file.png"}.
    Spectrum read_albedo(const Value& m, const std::string& key, const std::string& path, Spectrum def, int& texture) {
        const Value* v = m.find(key);
        if (!v) return def;
        std::string p = member_path(path, key);
        if (v->is_object()) {
            auto file = r_.get_string(*v, "texture", p, true);
            Spectrum scale = r_.get_spectrum(*v, "scale", p, false).value_or(Spectrum(1.0f));
            r_.check_keys(*v, p, "a texture", {"texture", "scale"});
            if (file) texture = load_texture(*file, *v, member_path(p, "texture"));
            return scale;
        }
        auto s = r_.spectrum(*v, p, key);
        if (!s) return def;
        if (s->max_component() > 1) r_.warning(*v, p, "'" + key + "' above 1 reflects more light than it receives");
        return *s;
    }

    float read_roughness(const Value& m, const std::string& path) {
        return r_.get_float(m, "roughness", path, 0, 0, 1);
    }

    std::optional<std::pair<Bsdf, int>> read_material(const Value& m, const std::string& path) {
        if (!r_.expect_object(m, path, "a material")) return std::nullopt;
        auto type = r_.get_string(m, "type", path, true);
        if (!type) return std::nullopt;
        int texture = -1;
        Bsdf bsdf;
        std::vector<std::string> keys = {"type"};
        if (*type == "diffuse") {
            bsdf = Lambert{.albedo = read_albedo(m, "albedo", path, Spectrum(0.5f), texture)};
            keys.insert(keys.end(), {"albedo"});
        } else if (*type == "mirror") {
            bsdf = Mirror{.reflectance = r_.get_spectrum(m, "reflectance", path, false).value_or(Spectrum(1.0f))};
            keys.insert(keys.end(), {"reflectance"});
        } else if (*type == "dielectric") {
            float eta = r_.get_float(m, "ior", path, 1.5f, 0, infinity, true);
            float rough = read_roughness(m, path);
            if (rough < 1e-3f) bsdf = Dielectric{.eta = eta};
            else bsdf = RoughDielectric{.eta = eta, .alpha = rough};
            keys.insert(keys.end(), {"ior", "roughness"});
        } else if (*type == "conductor") {
            float rough = read_roughness(m, path);
            auto eta = r_.get_spectrum(m, "eta", path, false);
            auto k = r_.get_spectrum(m, "k", path, false);
            auto refl = r_.get_spectrum(m, "reflectance", path, false);
            bool fresnel = eta.has_value() || k.has_value();
            if (fresnel && refl) r_.error(m, path, "give either 'eta'/'k' or 'reflectance' for a conductor, not both");
            Spectrum e = eta.value_or(Spectrum(0.2f)), kk = k.value_or(Spectrum(3.0f)), rf = refl.value_or(Spectrum(1.0f));
            if (fresnel && (e.r <= 0 || e.g <= 0 || e.b <= 0)) r_.error(*m.find("eta"), member_path(path, "eta"), "'eta' must be positive");
            if (rough < 1e-3f) bsdf = Conductor{.eta = e, .k = kk, .use_fresnel = fresnel, .reflectance = rf};
            else bsdf = RoughConductor{.alpha = rough, .eta = e, .k = kk, .use_fresnel = fresnel, .reflectance = rf};
            keys.insert(keys.end(), {"roughness", "eta", "k", "reflectance"});
        } else if (*type == "phong") {
            Spectrum kd = read_albedo(m, "diffuse", path, Spectrum(0.5f), texture);
            Spectrum ks = r_.get_spectrum(m, "specular", path, false).value_or(Spectrum(0.0f));
            float n = r_.get_float(m, "exponent", path, 20, 0);
            if ((kd + ks).max_component() > 1) r_.warning(m, path, "phong 'diffuse' + 'specular' above 1 is not energy conserving");
            bsdf = Phong{.kd = kd, .ks = ks, .exponent = n};
            keys.insert(keys.end(), {"diffuse", "specular", "exponent"});
        } else if (*type == "plastic") {
            Spectrum a = read_albedo(m, "albedo", path, Spectrum(0.5f), texture);
            float eta = r_.get_float(m, "ior", path, 1.5f, 0, infinity, true);
            float rough = read_roughness(m, path);
            bsdf = Plastic{.albedo = a, .eta = eta, .alpha = rough < 1e-3f ? 0.0f : rough};
            keys.insert(keys.end(), {"albedo", "ior", "roughness"});
        } else {
            std::vector<std::string> known = {"diffuse", "mirror", "dielectric", "conductor", "phong", "plastic"};
            std::string msg = "unknown material type '" + *type + "'";
            std::string near = closest_match(*type, known);
            msg += near.empty() ? " (expected one of: " + list_names(known) + ")" : "; did you mean '" + near + "'?";
            r_.error(*m.find("type"), member_path(path, "type"), msg);
            return std::nullopt;
        }
        r_.check_keys(m, path, "a " + *type + " material", keys);
        return std::make_pair(bsdf, texture);
    }

    void read_materials(const Value& v, const std::string& path) {
        if (!r_.expect_object(v, path, "'materials'")) return;
        for (size_t i = 0; i < v.object.size(); ++i) {
            v.key_used[i] = true;
            const auto& [name, m] = v.object[i];
            auto mat = read_material(m, member_path(path, name));
            uint32_t id = mat ? add_material(name, mat->first, mat->second) : default_material_;
            table_.by_name[name] = id;
            table_.names.push_back(name);
        }
    }

    /// A shape's "material": a name from "materials" or an inline material object.
    std::optional<uint32_t> shape_material(const Value& shape, const std::string& path) {
        const Value* v = shape.find("material");
        if (!v) return std::nullopt;
        std::string p = member_path(path, "material");
        if (v->is_object()) {
            auto mat = read_material(*v, p);
            return mat ? add_material("", mat->first, mat->second) : default_material_;
        }
        if (!v->is_string()) { r_.error(*v, p, std::string("'material' must be a name or a material object, not ") + v->type_name()); return default_material_; }
        auto it = table_.by_name.find(v->string);
        if (it == table_.by_name.end()) {
            std::string msg = "material '" + v->string + "' is not defined";
            std::string near = closest_match(v->string, table_.names);
            if (!near.empty()) msg += "; did you mean '" + near + "'?";
            msg += " (defined: " + list_names(table_.names) + ")";
            r_.error(*v, p, msg);
            return default_material_;
        }
        return it->second;
    }

    // ---------------------------------------------------------------- shapes
    struct Emission { Spectrum radiance; bool two_sided = false; bool present = false; };

    Emission read_emission(const Value& shape, const std::string& path) {
        Emission e;
        if (auto s = r_.get_spectrum(shape, "emission", path, false)) {
            e.radiance = *s;
            e.present = !s->is_black();
        }
        e.two_sided = r_.get_bool(shape, "two_sided", path, false);
        return e;
    }

    /// Appends triangles in world space; per-face materials override mat when face_materials is given.
    void add_triangles(const TriangleMesh& mesh, const Transform& xf, uint32_t mat, const Emission& emission,
                       const std::vector<uint32_t>* face_materials = nullptr,
                       const std::vector<Emission>* face_emission = nullptr) {
        const uint32_t base = uint32_t(scene_.positions.size());
        for (const Vec3f& p : mesh.positions) scene_.positions.push_back(xf.point(p));
        for (size_t i = 0; i < mesh.positions.size(); ++i) {
            Vec3f n(0.0f);
            if (i < mesh.normals.size()) {
                n = xf.normal(mesh.normals[i]);
                float l = length(n);
                n = l > 0 && std::isfinite(l) ? n / l : Vec3f(0.0f);
            }
            scene_.normals.push_back(n);
            scene_.uvs.push_back(i < mesh.uvs.size() ? mesh.uvs[i] : Vec2f(0, 0));
        }
        for (size_t t = 0; t < mesh.triangle_count(); ++t) {
            uint32_t prim = uint32_t(scene_.tri_material.size());
            uint32_t i0 = base + mesh.indices[3 * t], i1 = base + mesh.indices[3 * t + 1], i2 = base + mesh.indices[3 * t + 2];
            scene_.indices.insert(scene_.indices.end(), {i0, i1, i2});
            uint32_t m = face_materials ? (*face_materials)[t] : mat;
            scene_.tri_material.push_back(m);
            const Emission& e = face_emission ? (*face_emission)[t] : emission;
            int32_t light = -1;
            if (e.present) {
                const Vec3f &p0 = scene_.positions[i0], &p1 = scene_.positions[i1], &p2 = scene_.positions[i2];
                if (length_squared(cross(p1 - p0, p2 - p0)) > 0) {
                    scene_.lights.push_back(make_triangle_light(p0, p1, p2, e.radiance, e.two_sided, prim));
                    light = int32_t(scene_.lights.size() - 1);
                }
            }
            scene_.tri_light.push_back(light);
        }
    }

    enum class TexelData { Colour, Raw, Coverage };

    /// One MTL map as a texture slot, read once per file and meaning (colour maps are sRGB-decoded,
    /// data maps are not). An unreadable file is a warning; the slot then stays empty.
    TextureRef mtl_texture(const ObjTexture& t, TexelData kind, const ObjMaterial& m, const char* fallback,
                           const Value& at, const std::string& path) {
        if (t.empty()) return {};
        // Colour maps share the cache entry of JSON textures; the same file as data is another image.
        const std::string key = kind == TexelData::Colour ? t.file : t.file + (kind == TexelData::Raw ? "\n(raw)" : "\n(coverage)");
        int id = -1;
        if (auto it = texture_cache_.find(key); it != texture_cache_.end()) {
            id = it->second;
        } else {
            Diagnostics local;
            auto img = kind == TexelData::Colour ? read_image(t.file, local)
                     : kind == TexelData::Raw    ? read_image_raw_ldr(t.file, local)
                                                 : read_image_coverage(t.file, local);
            if (!img) {
                r_.warning(at, path, "cannot read texture '" + t.file + "' of material '" + m.name + "' (" +
                                         t.loc.to_string() + "); " + fallback);
                return {};
            }
            scene_.textures.push_back(Texture{std::move(*img), t.file});
            id = int(scene_.textures.size() - 1);
            texture_cache_[key] = id;
        }
        TextureRef ref(id);
        ref.scale = t.scale;
        ref.offset = t.offset;
        return ref;
    }

    Material material_from_mtl(const ObjMaterial& m, const Value& at, const std::string& path, float bump_scale = 1) {
        Material out;
        out.name = m.name;
        out.albedo_texture = mtl_texture(m.map_kd, TexelData::Colour, m, "using its Kd colour", at, path);
        const bool glass = m.illum == 7 || m.illum == 4 || m.illum == 6;
        // Glass models its own transparency, which is what d usually says there; elsewhere d is
        // a constant cut-out (no blending).
        out.opacity = glass ? 1.0f : m.d;
        out.alpha_texture = mtl_texture(m.map_d, TexelData::Coverage, m, "the surface stays opaque", at, path);
        out.normal_texture = mtl_texture(m.normal, TexelData::Raw, m, "its normal map is ignored", at, path);
        out.bump_texture = mtl_texture(m.bump, TexelData::Raw, m, "its bump map is ignored", at, path);
        out.bump_scale = m.bump.bump_multiplier * bump_scale;
        if (m.illum == 5) { out.bsdf = Mirror{.reflectance = m.ks.is_black() ? Spectrum(1.0f) : m.ks}; return out; }
        if (glass) { out.bsdf = Dielectric{.eta = m.ni > 0 ? m.ni : 1.5f}; return out; }
        if ((!m.ks.is_black() || !m.map_ks.empty()) && m.ns > 0) {
            out.specular_texture = mtl_texture(m.map_ks, TexelData::Colour, m, "using its Ks colour", at, path);
            out.exponent_texture = mtl_texture(m.map_ns, TexelData::Raw, m, "using its Ns exponent", at, path);
            // map_Ks multiplies Ks; a map with Ks black (or absent) stands for the colour itself.
            Spectrum kd = m.kd, ks = out.specular_texture.present() && m.ks.is_black() ? Spectrum(1.0f) : m.ks;
            // kd + ks <= 1; with a specular map bsdf_at scales per texel instead.
            float total = (kd + ks).max_component();
            if (total > 1 && !out.specular_texture.present()) { kd = kd / total; ks = ks / total; }
            out.bsdf = Phong{.kd = kd, .ks = ks, .exponent = m.ns};
            return out;
        }
        out.bsdf = Lambert{.albedo = out.albedo_texture.present() ? Spectrum(1.0f) : m.kd};
        return out;
    }

    void read_mesh(const Value& s, const std::string& path, const Transform& xf, std::optional<uint32_t> mat, const Emission& emission) {
        // Every key is read before the first early return, so a missing file is the only message.
        const bool smooth = r_.get_bool(s, "smooth_normals", path, false);
        // MTL bump maps give heights in scene units times -bm; assets made for real-time use often
        // expect far smaller heights, so a mesh can scale them (0 turns bump mapping off).
        const float bump_scale = r_.get_float(s, "bump_scale", path, 1, 0, 1e6f);
        auto file = r_.get_string(s, "file", path, true);
        if (!file) return;
        std::string resolved = r_.resolve(*file);
        std::string ext = fs::path(resolved).extension().string();
        for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
        const Value& at = s.find("file") ? *s.find("file") : s;
        std::string fpath = member_path(path, "file");
        if (!fs::exists(resolved)) {
            r_.error(at, fpath, "mesh file '" + resolved + "' does not exist");
            return;
        }
        int errors_before = r_.diag().error_count();
        if (ext == ".obj") {
            auto obj = load_obj(resolved, r_.diag());
            if (!obj || r_.diag().error_count() > errors_before) {
                r_.error(at, fpath, "cannot load mesh '" + resolved + "'");
                return;
            }
            if (smooth && obj->mesh.normals.empty()) compute_smooth_normals(obj->mesh);
            if (mat || obj->mesh.face_material.empty()) {
                add_triangles(obj->mesh, xf, mat.value_or(default_material_), emission);
                return;
            }
            // Per-face MTL materials, with Ke making faces emitters.
            std::vector<uint32_t> slot_material(obj->mesh.material_names.size(), default_material_);
            std::vector<Emission> slot_emission(obj->mesh.material_names.size(), emission);
            for (size_t i = 0; i < obj->mesh.material_names.size(); ++i) {
                const std::string& name = obj->mesh.material_names[i];
                for (const ObjMaterial& m : obj->materials) {
                    if (m.name != name) continue;
                    Material mat = material_from_mtl(m, at, fpath, bump_scale);
                    mat.name = name;
                    scene_.materials.push_back(std::move(mat));
                    slot_material[i] = uint32_t(scene_.materials.size() - 1);
                    if (!m.ke.is_black() && !emission.present) slot_emission[i] = Emission{m.ke, emission.two_sided, true};
                    break;
                }
            }
            std::vector<uint32_t> face_mat(obj->mesh.triangle_count());
            std::vector<Emission> face_em(obj->mesh.triangle_count());
            for (size_t t = 0; t < face_mat.size(); ++t) {
                uint32_t slot = obj->mesh.face_material[t];
                face_mat[t] = slot < slot_material.size() ? slot_material[slot] : default_material_;
                face_em[t] = slot < slot_emission.size() ? slot_emission[slot] : emission;
            }
            add_triangles(obj->mesh, xf, default_material_, emission, &face_mat, &face_em);
        } else if (ext == ".ply") {
            auto mesh = load_ply(resolved, r_.diag());
            if (!mesh || r_.diag().error_count() > errors_before) {
                r_.error(at, fpath, "cannot load mesh '" + resolved + "'");
                return;
            }
            if (smooth && mesh->normals.empty()) compute_smooth_normals(*mesh);
            add_triangles(*mesh, xf, mat.value_or(default_material_), emission);
        } else {
            r_.error(at, fpath, "unsupported mesh format '" + ext + "' (expected .obj or .ply)");
        }
    }

    static TriangleMesh quad_mesh(const Vec3f& a, const Vec3f& b, const Vec3f& c, const Vec3f& d) {
        TriangleMesh m;
        m.positions = {a, b, c, d};
        m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        m.indices = {0, 1, 2, 0, 2, 3};
        return m;
    }

    static TriangleMesh disk_mesh(int segments) {
        TriangleMesh m;
        m.positions.push_back({0, 0, 0});
        m.normals.push_back({0, 0, 1});
        m.uvs.push_back({0.5f, 0.5f});
        for (int i = 0; i < segments; ++i) {
            float phi = two_pi * float(i) / float(segments);
            m.positions.push_back({std::cos(phi), std::sin(phi), 0});
            m.normals.push_back({0, 0, 1});
            m.uvs.push_back({0.5f + 0.5f * std::cos(phi), 0.5f + 0.5f * std::sin(phi)});
        }
        for (int i = 0; i < segments; ++i)
            m.indices.insert(m.indices.end(), {0u, uint32_t(1 + i), uint32_t(1 + (i + 1) % segments)});
        return m;
    }

    void read_shapes(const Value& v, const std::string& path) {
        if (!v.is_array()) { r_.error(v, path, std::string("'shapes' must be an array, not ") + v.type_name()); return; }
        for (size_t i = 0; i < v.array.size(); ++i) {
            const Value& s = v.array[i];
            std::string p = index_path(path, i);
            if (!r_.expect_object(s, p, "a shape")) continue;
            auto type = r_.get_string(s, "type", p, true);
            if (!type) continue;
            const size_t lights_before = scene_.lights.size();
            auto mat = shape_material(s, p);
            Emission emission = read_emission(s, p);
            Transform xf;
            bool has_transform = false;
            if (const Value* t = s.find("transform")) { xf = read_transform(r_, *t, member_path(p, "transform")); has_transform = true; }
            std::vector<std::string> keys = {"type", "material", "emission", "two_sided", "transform"};
            if (*type == "mesh") {
                read_mesh(s, p, xf, mat, emission);
                keys.insert(keys.end(), {"file", "smooth_normals", "bump_scale"});
            } else if (*type == "sphere") {
                Vec3f c = r_.get_vec3(s, "center", p, false).value_or(Vec3f(0.0f));
                float radius = r_.get_float(s, "radius", p, 1, 0, infinity, true);
                if (has_transform) {
                    // Spheres stay analytic: only uniform scale, rotation and translation are meaningful.
                    Vec3f sx = xf.vector({1, 0, 0}), sy = xf.vector({0, 1, 0}), sz = xf.vector({0, 0, 1});
                    float lx = length(sx), ly = length(sy), lz = length(sz);
                    if (std::abs(lx - ly) > 1e-4f * lx || std::abs(lx - lz) > 1e-4f * lx)
                        r_.error(*s.find("transform"), member_path(p, "transform"), "a sphere's transform must scale uniformly");
                    c = xf.point(c);
                    radius *= lx;
                }
                Sphere sp{c, radius, mat.value_or(default_material_), -1};
                if (emission.present) {
                    scene_.lights.push_back(SphereLight{c, radius, emission.radiance, uint32_t(scene_.spheres.size()), emission.two_sided});
                    sp.light = int32_t(scene_.lights.size() - 1);
                }
                scene_.spheres.push_back(sp);
                keys.insert(keys.end(), {"center", "radius"});
            } else if (*type == "quad") {
                const Value* verts = s.find("vertices");
                std::string vp = member_path(p, "vertices");
                if (!verts) { r_.error(s, p, "missing required key 'vertices' (4 points)"); continue; }
                if (!verts->is_array() || verts->array.size() != 4) {
                    r_.error(*verts, vp, "a quad needs 'vertices': an array of 4 points");
                    continue;
                }
                Vec3f q[4];
                bool ok = true;
                for (size_t k = 0; k < 4; ++k) {
                    auto pt = r_.vec3(verts->array[k], index_path(vp, k));
                    if (!pt) { ok = false; break; }
                    q[k] = *pt;
                }
                if (!ok) continue;
                if (length_squared(cross(q[1] - q[0], q[2] - q[0])) == 0) r_.warning(*verts, vp, "quad is degenerate (zero area)");
                add_triangles(quad_mesh(q[0], q[1], q[2], q[3]), xf, mat.value_or(default_material_), emission);
                keys.push_back("vertices");
            } else if (*type == "rectangle") {
                // The square [-1, 1]^2 in the xy-plane facing +z, placed by its transform.
                add_triangles(quad_mesh({-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}), xf, mat.value_or(default_material_), emission);
            } else if (*type == "disk") {
                // The unit disk in the xy-plane facing +z, placed by its transform.
                int segments = r_.get_int(s, "segments", p, 64, 3, 1 << 16);
                add_triangles(disk_mesh(segments), xf, mat.value_or(default_material_), emission);
                keys.push_back("segments");
            } else if (*type == "teapot") {
                // The Utah teapot tessellated from Newell's Bezier patches (y up, about 6.4 x 3.2 x 4 units).
                int subdivisions = r_.get_int(s, "subdivisions", p, 8, 1, 256);
                add_triangles(make_utah_teapot(subdivisions), xf, mat.value_or(default_material_), emission);
                keys.push_back("subdivisions");
            } else {
                std::vector<std::string> known = {"mesh", "sphere", "quad", "rectangle", "disk", "teapot"};
                std::string near = closest_match(*type, known);
                r_.error(*s.find("type"), member_path(p, "type"), "unknown shape type '" + *type + "'" +
                         (near.empty() ? " (expected one of: " + list_names(known) + ")" : "; did you mean '" + near + "'?"));
                continue;
            }
            r_.check_keys(s, p, "a " + *type + " shape", keys);
            ++scene_.shape_count;
            if (scene_.lights.size() > lights_before) ++scene_.emitting_shape_count;
            // A few bytes of JSON can ask for any number of subdivided teapots: stop at the limit
            // rather than at the machine's memory (and before 32-bit vertex indices wrap).
            if (scene_.triangle_count() > max_triangles_ || scene_.positions.size() > max_triangles_ * 3) {
                r_.error(s, p, "the scene has " + std::to_string(scene_.triangle_count()) +
                                   " triangles after this shape, more than the limit of " +
                                   std::to_string(max_triangles_));
                return;
            }
        }
    }

    // ---------------------------------------------------------------- lights
    void read_lights(const Value& v, const std::string& path) {
        if (!v.is_array()) { r_.error(v, path, std::string("'lights' must be an array, not ") + v.type_name()); return; }
        for (size_t i = 0; i < v.array.size(); ++i) {
            const Value& l = v.array[i];
            std::string p = index_path(path, i);
            if (!r_.expect_object(l, p, "a light")) continue;
            auto type = r_.get_string(l, "type", p, true);
            if (!type) continue;
            std::vector<std::string> keys = {"type"};
            if (*type == "point") {
                Vec3f pos = r_.get_vec3(l, "position", p, true).value_or(Vec3f(0.0f));
                Spectrum I = r_.get_spectrum(l, "intensity", p, true).value_or(Spectrum(0.0f));
                scene_.lights.push_back(PointLight{pos, I});
                keys.insert(keys.end(), {"position", "intensity"});
            } else if (*type == "spot") {
                Vec3f pos = r_.get_vec3(l, "position", p, true).value_or(Vec3f(0.0f));
                Vec3f dir = r_.get_vec3(l, "direction", p, true).value_or(Vec3f(0, -1, 0));
                if (length_squared(dir) == 0) { r_.error(l, member_path(p, "direction"), "spot 'direction' must not be zero"); dir = {0, -1, 0}; }
                float angle = r_.get_float(l, "angle", p, 30, 0, 180, true);
                float falloff = r_.get_float(l, "falloff_start", p, angle, 0, angle);
                Spectrum I = r_.get_spectrum(l, "intensity", p, true).value_or(Spectrum(0.0f));
                scene_.lights.push_back(make_spot(pos, normalize(dir), angle, falloff, I));
                keys.insert(keys.end(), {"position", "direction", "angle", "falloff_start", "intensity"});
            } else if (*type == "directional") {
                Vec3f dir = r_.get_vec3(l, "direction", p, true).value_or(Vec3f(0, -1, 0));
                if (length_squared(dir) == 0) { r_.error(l, member_path(p, "direction"), "directional 'direction' must not be zero"); dir = {0, -1, 0}; }
                Spectrum E = r_.get_spectrum(l, "irradiance", p, true).value_or(Spectrum(0.0f));
                DirectionalLight d{};
                d.direction = normalize(dir);
                d.irradiance = E;
                scene_.lights.push_back(d);
                keys.insert(keys.end(), {"direction", "irradiance"});
            } else if (*type == "environment") {
                auto file = r_.get_string(l, "file", p, false);
                auto radiance = r_.get_spectrum(l, "radiance", p, false);
                float scale = r_.get_float(l, "scale", p, 1, 0);
                Transform xf;
                if (const Value* t = l.find("transform")) xf = read_transform(r_, *t, member_path(p, "transform"));
                if (file && radiance) r_.error(l, p, "an environment takes 'file' or 'radiance', not both");
                Image img;
                if (file) {
                    std::string resolved = r_.resolve(*file);
                    Diagnostics local;
                    auto im = read_image(resolved, local);
                    if (!im) {
                        std::string why = local.entries().empty() ? "unreadable" : local.entries().front().message;
                        r_.error(*l.find("file"), member_path(p, "file"), "cannot read environment map '" + resolved + "': " + why);
                    } else {
                        img = std::move(*im);
                    }
                }
                Spectrum s = radiance.value_or(Spectrum(1.0f)) * scale;
                scene_.lights.push_back(make_environment(s, std::move(img), xf));
                keys.insert(keys.end(), {"file", "radiance", "scale", "transform"});
            } else {
                std::vector<std::string> known = {"point", "spot", "directional", "environment"};
                std::string near = closest_match(*type, known);
                r_.error(*l.find("type"), member_path(p, "type"), "unknown light type '" + *type + "'" +
                         (near.empty() ? " (expected one of: " + list_names(known) + ")" : "; did you mean '" + near + "'?"));
                continue;
            }
            r_.check_keys(l, p, "a " + *type + " light", keys);
        }
    }
};

std::unique_ptr<Scene> build_scene(const Value& root, const std::string& name, const std::string& base_dir,
                                   Diagnostics& diag, const SceneLoadOptions& options) {
    auto scene = std::make_unique<Scene>();
    scene->file = name;
    Reader reader(name, base_dir, diag);
    SceneBuilder builder(reader, *scene, std::min(options.max_triangles, size_t(0xFFFFFFFFu / 3)));
    builder.build(root);
    if (diag.has_errors()) return nullptr;
    if (options.build_accel) scene->finalize(options.accel);
    return scene;
}

}  // namespace

std::unique_ptr<Scene> load_scene_from_string(std::string_view text, const std::string& name, const std::string& base_dir,
                                              Diagnostics& diag, const SceneLoadOptions& options) {
    auto root = json::parse(text, name, diag);
    if (!root) return nullptr;
    return build_scene(*root, name, base_dir, diag, options);
}

std::unique_ptr<Scene> load_scene(const std::string& path, Diagnostics& diag, const SceneLoadOptions& options) {
    std::string error;
    auto text = read_whole_file(path, error);
    if (!text) {
        diag.error(SourceLoc{path}, error);
        return nullptr;
    }
    std::string base = fs::path(path).parent_path().string();
    return load_scene_from_string(*text, path, base, diag, options);
}

}  // namespace neumann
