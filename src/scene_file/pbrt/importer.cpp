// pbrt-v4 directives: the loop over a file's tokens, the transform and attribute stacks, named
// coordinate systems, Include/Import, and object instancing (an object becomes one prototype in
// its own space, each ObjectInstance an instance of it: scene/mesh_instance.h).
#include "scene_file/pbrt/importer.h"

#include <cmath>
#include <filesystem>

#include "core/read_file.h"

namespace neumann::pbrt {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string>& directive_names() {
    static const std::vector<std::string> names = {
        "Accelerator", "ActiveTransform", "AreaLightSource", "Attribute", "AttributeBegin", "AttributeEnd",
        "Camera", "ColorSpace", "ConcatTransform", "CoordinateSystem", "CoordSysTransform", "Film", "Identity",
        "Import", "Include", "Integrator", "LightSource", "LookAt", "MakeNamedMaterial", "MakeNamedMedium",
        "Material", "MediumInterface", "NamedMaterial", "ObjectBegin", "ObjectEnd", "ObjectInstance", "Option",
        "PixelFilter", "ReverseOrientation", "Rotate", "Sampler", "Scale", "Shape", "Texture", "Transform",
        "TransformBegin", "TransformEnd", "TransformTimes", "Translate", "WorldBegin", "WorldEnd"};
    return names;
}

/// pbrt's 16 matrix numbers list the columns; ours are rows.
Mat4 matrix_from_pbrt(const std::vector<float>& v) {
    Mat4 m;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) m.m[i][j] = v[size_t(j * 4 + i)];
    return m;
}

}  // namespace

Importer::Importer(Scene& scene, RenderSettings& settings, Diagnostics& diag, std::string base_dir, size_t max_triangles)
    : scene_(scene), settings_(settings), diag_(diag), base_dir_(std::move(base_dir)), max_triangles_(max_triangles) {
    // pbrt-v4's defaults where they differ from the JSON format's: 16 spp, maxdepth 5, a Gaussian
    // filter, and images written as radiance (a PNG is only clipped and sRGB-encoded).
    settings_.spp = 16;
    settings_.max_depth = 5;
    settings_.filter = FilterKind::Gaussian;
    settings_.tonemap = ToneMap::None;
    settings_.output = "pbrt.exr";
    scene_.materials.push_back(Material{"", Bsdf(Lambert{.albedo = Spectrum(0.5f)})});
    default_material_ = 0;
    gs_.material = default_material_;
}

std::string Importer::resolve(const std::string& file) const {
    fs::path p(file);
    if (p.is_absolute() || base_dir_.empty()) return file;
    return (fs::path(base_dir_) / p).lexically_normal().string();
}

void Importer::parse_file(const std::string& path, const SourceLoc* included_from) {
    std::string error;
    auto text = read_whole_file(path, error);
    if (!text) {
        if (included_from) diag_.error(*included_from, "cannot include '" + path + "': " + error);
        else diag_.error(SourceLoc{path}, error);
        return;
    }
    parse_text(*text, path);
}

void Importer::parse_text(std::string_view text, const std::string& name) {
    Tokenizer tok(text, name, diag_);
    run(tok);
}

void Importer::run(Tokenizer& tok) {
    for (;;) {
        if (diag_.error_count() >= Diagnostics::max_errors || over_limit_) return;
        Token d = tok.next();
        if (d.kind == Token::Kind::End) return;
        if (d.kind != Token::Kind::Word) {
            diag_.error(tok.loc(d), std::string("expected a directive, got ") + token_kind_name(d.kind) +
                                        (d.kind == Token::Kind::String ? " \"" + d.text + "\"" : d.kind == Token::Kind::Number ? " " + d.text : ""));
            // Resynchronise at the next word, so that one stray value gives one message.
            while (tok.peek().kind != Token::Kind::Word && tok.peek().kind != Token::Kind::End) tok.next();
            continue;
        }
        if (!directive(tok, d)) {
            while (tok.peek().kind != Token::Kind::Word && tok.peek().kind != Token::Kind::End) tok.next();
        }
    }
}

bool Importer::read_numbers(Tokenizer& tok, const Token& d, size_t count, std::vector<float>& out, bool brackets_allowed) {
    out.clear();
    const bool bracketed = brackets_allowed && tok.peek().kind == Token::Kind::OpenBracket;
    if (bracketed) tok.next();
    while (out.size() < count && tok.peek().kind == Token::Kind::Number) out.push_back(float(tok.next().number));
    if (bracketed && out.size() == count && tok.peek().kind == Token::Kind::CloseBracket) { tok.next(); return true; }
    if (out.size() < count || bracketed) {
        if (tok.failed()) return false;
        const Token& t = tok.peek();
        std::string found = t.kind == Token::Kind::Word || t.kind == Token::Kind::Number ? "'" + t.text + "'" : token_kind_name(t.kind);
        if (bracketed && out.size() == count)
            diag_.error(tok.loc(d), d.text + " needs ']' after its " + std::to_string(count) + " numbers, found " + found);
        else
            diag_.error(tok.loc(d), d.text + " needs " + std::to_string(count) + " numbers, got " +
                                       std::to_string(out.size()) + " (then " + found + ")");
        return false;
    }
    for (float f : out)
        if (!std::isfinite(f)) { diag_.error(tok.loc(d), d.text + ": a number is out of the range of a float"); return false; }
    return true;
}

std::optional<std::string> Importer::read_string(Tokenizer& tok, const Token& d, const char* what) {
    if (tok.peek().kind == Token::Kind::String) return tok.next().text;
    if (tok.failed()) return std::nullopt;
    const Token& t = tok.peek();
    diag_.error(tok.loc(d), d.text + " needs " + what + " in quotes, got " +
                               (t.kind == Token::Kind::Word || t.kind == Token::Kind::Number ? "'" + t.text + "'" : token_kind_name(t.kind)));
    return std::nullopt;
}

bool Importer::require_world(const SourceLoc& at, const std::string& what, bool inside) {
    if (world_begun_ == inside) return true;
    diag_.error(at, what + (inside ? " is only allowed after WorldBegin" : " is only allowed before WorldBegin"));
    return false;
}

void Importer::attribute_begin(const SourceLoc& at, char kind) { stack_.push_back({gs_, kind, at}); }

void Importer::attribute_end(const SourceLoc& at, char kind, const char* directive_name) {
    if (stack_.empty() || stack_.back().kind != kind) {
        const char* begin = kind == 'a' ? "AttributeBegin" : kind == 't' ? "TransformBegin" : "ObjectBegin";
        std::string msg = std::string(directive_name) + " without a matching " + begin;
        if (!stack_.empty()) {
            const char* open = stack_.back().kind == 'a' ? "AttributeBegin" : stack_.back().kind == 't' ? "TransformBegin" : "ObjectBegin";
            msg += std::string(" (the innermost open block is the ") + open + " at " + stack_.back().loc.to_string() + ")";
        }
        diag_.error(at, msg);
        return;
    }
    if (kind == 't') gs_.ctm = stack_.back().state.ctm;  // TransformEnd restores the transform only
    else gs_ = stack_.back().state;
    stack_.pop_back();
}

void Importer::include(Tokenizer& tok, const Token& d) {
    auto file = read_string(tok, d, "a file name");
    if (!file) return;
    const SourceLoc at = tok.loc(d);
    if (include_depth_ >= 32) {
        diag_.error(at, "Include nested more than 32 deep (does a file include itself?)");
        return;
    }
    ++include_depth_;
    parse_file(resolve(*file), &at);
    --include_depth_;
}

void Importer::object_begin(const std::string& name, const SourceLoc& at) {
    if (!current_object_.empty()) {
        diag_.error(at, "ObjectBegin \"" + name + "\" inside the definition of \"" + current_object_ + "\" (started at " +
                            objects_[current_object_].loc.to_string() + ")");
        return;
    }
    if (auto it = objects_.find(name); it != objects_.end()) {
        diag_.error(at, "object \"" + name + "\" is defined twice (first at " + it->second.loc.to_string() + ")");
        return;
    }
    attribute_begin(at, 'o');
    objects_[name].loc = at;
    current_object_ = name;
}

void Importer::object_end(const SourceLoc& at) {
    if (current_object_.empty()) { diag_.error(at, "ObjectEnd without a matching ObjectBegin"); return; }
    attribute_end(at, 'o', "ObjectEnd");
    current_object_.clear();
}

void Importer::object_instance(const std::string& name, const SourceLoc& at) {
    if (!current_object_.empty()) {
        diag_.error(at, "ObjectInstance \"" + name + "\" inside the definition of \"" + current_object_ + "\"");
        return;
    }
    auto it = objects_.find(name);
    if (it == objects_.end()) {
        std::vector<std::string> names;
        for (const auto& [n, o] : objects_) names.push_back(n);
        std::string msg = "object \"" + name + "\" is not defined";
        const std::string near = closest_match(name, names);
        if (!near.empty()) msg += "; did you mean \"" + near + "\"?";
        diag_.error(at, msg);
        return;
    }
    ObjectDef& obj = it->second;
    if (obj.prototype < 0) {
        // First use: the object's triangles once, in instance space, as a prototype; spheres stay
        // analytic and are placed at every instance (Scene::finalize flattens single uses).
        Scene scratch;
        for (const ShapeRecord& s : obj.shapes)
            if (!s.is_sphere) pbrt::place_shape(scratch, s, s.to_world, nullptr, diag_);
        MeshPrototype proto;
        proto.name = name;
        proto.positions = std::move(scratch.positions);
        proto.normals = std::move(scratch.normals);
        proto.uvs = std::move(scratch.uvs);
        proto.indices = std::move(scratch.indices);
        proto.tri_material = std::move(scratch.tri_material);
        prototype_triangles_ += proto.triangle_count();
        obj.prototype = int32_t(scene_.prototypes.size());
        scene_.prototypes.push_back(std::move(proto));
    }
    for (const ShapeRecord& s : obj.shapes)
        if (s.is_sphere) place_shape(s, gs_.ctm * s.to_world, nullptr);
    // pbrt orients a mirrored copy by its transformed normals, which its flattening got by
    // swapping the winding (place_shape); the instance keeps that orientation.
    if (scene_.prototypes[size_t(obj.prototype)].triangle_count() > 0)
        scene_.instances.push_back({uint32_t(obj.prototype), gs_.ctm, -1, gs_.ctm.swaps_handedness()});
    if (scene_.instances.size() > max_triangles_) diag_.error(at, "more than " + std::to_string(max_triangles_) + " object instances");
    over_triangle_limit(at);
}

bool Importer::directive(Tokenizer& tok, const Token& d) {
    const std::string& name = d.text;
    const SourceLoc at = tok.loc(d);
    std::vector<float> v;
    // Directives that name a type and take parameters: Shape "sphere" "float radius" 2
    auto typed = [&](const char* what, auto&& handler) {
        auto type = read_string(tok, d, what);
        if (!type) return false;
        const int errors_before = diag_.error_count();
        ParamSet ps = parse_params(tok, diag_);
        // After a malformed parameter the directive is dropped, and so are the values left of it.
        if (diag_.error_count() > errors_before) return false;
        handler(*type, ps);
        return true;
    };
    if (name == "Translate") {
        if (!read_numbers(tok, d, 3, v, false)) return false;
        apply(Transform::translate({v[0], v[1], v[2]}));
    } else if (name == "Scale") {
        if (!read_numbers(tok, d, 3, v, false)) return false;
        if (v[0] == 0 || v[1] == 0 || v[2] == 0) { diag_.error(at, "Scale by zero makes the transform singular"); return true; }
        apply(Transform::scale({v[0], v[1], v[2]}));
    } else if (name == "Rotate") {
        if (!read_numbers(tok, d, 4, v, false)) return false;
        if (v[1] == 0 && v[2] == 0 && v[3] == 0) { diag_.error(at, "Rotate about a zero axis"); return true; }
        apply(Transform::rotate(v[0], {v[1], v[2], v[3]}));
    } else if (name == "LookAt") {
        if (!read_numbers(tok, d, 9, v, false)) return false;
        const Vec3f eye{v[0], v[1], v[2]}, look{v[3], v[4], v[5]}, up{v[6], v[7], v[8]};
        if (length_squared(look - eye) == 0) { diag_.error(at, "LookAt: the eye and the point looked at coincide"); return true; }
        const Vec3f dir = normalize(look - eye);
        if (length_squared(up) == 0 || length_squared(cross(normalize(up), dir)) < 1e-12f) {
            diag_.error(at, "LookAt: the up vector is zero or parallel to the viewing direction");
            return true;
        }
        // pbrt's camera space: x = up x dir (left-handed with y up and z forward).
        const Vec3f right = normalize(cross(normalize(up), dir));
        const Vec3f new_up = cross(dir, right);
        apply(Transform::from_basis(right, new_up, dir, eye).inverse());
    } else if (name == "Transform" || name == "ConcatTransform") {
        if (!read_numbers(tok, d, 16, v, true)) return false;
        auto inv = matrix_from_pbrt(v).inverse();
        if (!inv) { diag_.error(at, name + ": the matrix is singular"); return true; }
        const Transform t(matrix_from_pbrt(v), *inv);
        if (name == "Transform") gs_.ctm = t;
        else apply(t);
    } else if (name == "Identity") {
        gs_.ctm = Transform();
    } else if (name == "CoordinateSystem") {
        auto n = read_string(tok, d, "a name");
        if (!n) return false;
        named_coordinate_systems_[*n] = gs_.ctm;
    } else if (name == "CoordSysTransform") {
        auto n = read_string(tok, d, "a name");
        if (!n) return false;
        auto it = named_coordinate_systems_.find(*n);
        if (it == named_coordinate_systems_.end()) {
            std::vector<std::string> names;
            for (const auto& [k, t] : named_coordinate_systems_) names.push_back(k);
            diag_.warning(at, "coordinate system \"" + *n + "\" is not defined (defined: " + list_of(names) + "); the transform is unchanged");
        } else {
            gs_.ctm = it->second;
        }
    } else if (name == "ReverseOrientation") {
        gs_.reverse_orientation = !gs_.reverse_orientation;
    } else if (name == "AttributeBegin") {
        attribute_begin(at, 'a');
    } else if (name == "AttributeEnd") {
        attribute_end(at, 'a', "AttributeEnd");
    } else if (name == "TransformBegin") {
        attribute_begin(at, 't');
    } else if (name == "TransformEnd") {
        attribute_end(at, 't', "TransformEnd");
    } else if (name == "Include" || name == "Import") {
        include(tok, d);
    } else if (name == "WorldBegin") {
        if (world_begun_) { diag_.error(at, "WorldBegin appears twice"); return true; }
        make_camera();
        world_begun_ = true;
        gs_.ctm = Transform();
        named_coordinate_systems_["world"] = Transform();
    } else if (name == "WorldEnd") {
        // pbrt-v3 files end with it; pbrt-v4 ends the world at the end of the file.
    } else if (name == "ObjectBegin") {
        auto n = read_string(tok, d, "an object name");
        if (!n) return false;
        if (require_world(at, "ObjectBegin", true)) object_begin(*n, at);
    } else if (name == "ObjectEnd") {
        object_end(at);
    } else if (name == "ObjectInstance") {
        auto n = read_string(tok, d, "an object name");
        if (!n) return false;
        if (require_world(at, "ObjectInstance", true)) object_instance(*n, at);
    } else if (name == "Camera") {
        return typed("a camera type", [&](const std::string& t, ParamSet& ps) { if (require_world(at, "Camera", false)) camera(t, ps, at); });
    } else if (name == "Film") {
        return typed("a film type", [&](const std::string& t, ParamSet& ps) { if (require_world(at, "Film", false)) film(t, ps, at); });
    } else if (name == "Sampler") {
        return typed("a sampler type", [&](const std::string& t, ParamSet& ps) { if (require_world(at, "Sampler", false)) sampler(t, ps, at); });
    } else if (name == "PixelFilter") {
        return typed("a filter type", [&](const std::string& t, ParamSet& ps) { if (require_world(at, "PixelFilter", false)) pixel_filter(t, ps, at); });
    } else if (name == "Integrator") {
        return typed("an integrator type", [&](const std::string& t, ParamSet& ps) { if (require_world(at, "Integrator", false)) integrator(t, ps, at); });
    } else if (name == "Accelerator") {
        // Which acceleration structure pbrt builds does not change the image; ours is --accel.
        return typed("an accelerator type", [&](const std::string&, ParamSet&) {});
    } else if (name == "Shape") {
        return typed("a shape type", [&](const std::string& t, ParamSet& ps) { if (require_world(at, "Shape", true)) shape(t, ps, at); });
    } else if (name == "Material") {
        return typed("a material type", [&](const std::string& t, ParamSet& ps) { if (require_world(at, "Material", true)) material(t, ps, at); });
    } else if (name == "MakeNamedMaterial") {
        return typed("a material name", [&](const std::string& n, ParamSet& ps) { if (require_world(at, "MakeNamedMaterial", true)) make_named_material(n, ps, at); });
    } else if (name == "NamedMaterial") {
        auto n = read_string(tok, d, "a material name");
        if (!n) return false;
        if (require_world(at, "NamedMaterial", true)) named_material(*n, at);
    } else if (name == "Texture") {
        auto n = read_string(tok, d, "a texture name");
        if (!n) return false;
        auto kind = read_string(tok, d, "a texture type (\"spectrum\" or \"float\")");
        if (!kind) return false;
        auto cls = read_string(tok, d, "a texture class");
        if (!cls) return false;
        const int errors_before = diag_.error_count();
        ParamSet ps = parse_params(tok, diag_);
        if (diag_.error_count() > errors_before) return false;
        if (require_world(at, "Texture", true)) texture(*n, *kind, *cls, ps, at);
    } else if (name == "LightSource") {
        return typed("a light type", [&](const std::string& t, ParamSet& ps) { if (require_world(at, "LightSource", true)) light_source(t, ps, at); });
    } else if (name == "AreaLightSource") {
        return typed("an area light type", [&](const std::string& t, ParamSet& ps) { if (require_world(at, "AreaLightSource", true)) area_light_source(t, ps, at); });
    } else if (name == "MakeNamedMedium") {
        return typed("a medium name", [&](const std::string& n, ParamSet&) {
            diag_.warning(at, "participating media are not supported; medium \"" + n + "\" is ignored");
        });
    } else if (name == "MediumInterface") {
        // One or two medium names; the media themselves were reported at MakeNamedMedium.
        if (!read_string(tok, d, "a medium name")) return false;
        if (tok.peek().kind == Token::Kind::String) tok.next();
    } else if (name == "ColorSpace") {
        auto n = read_string(tok, d, "a colour space name");
        if (!n) return false;
        if (*n != "srgb") diag_.warning(at, "ColorSpace \"" + *n + "\" is not supported; RGB values are read as linear sRGB");
    } else if (name == "Option") {
        auto n = read_string(tok, d, "an option");
        if (!n) return false;
        tok.next();  // its value
        diag_.warning(at, "Option \"" + *n + "\" is not supported; it is ignored");
    } else if (name == "Attribute") {
        return typed("an attribute target", [&](const std::string& t, ParamSet&) {
            diag_.warning(at, "Attribute \"" + t + "\" (default parameters) is not supported; it is ignored");
        });
    } else if (name == "ActiveTransform") {
        if (tok.peek().kind != Token::Kind::Word) { diag_.error(at, "ActiveTransform needs All, StartTime or EndTime"); return false; }
        const Token which = tok.next();
        if (which.text != "All") diag_.warning(at, "ActiveTransform " + which.text + ": motion blur is not supported; both times share one transform");
    } else if (name == "TransformTimes") {
        if (!read_numbers(tok, d, 2, v, false)) return false;
        diag_.warning(at, "TransformTimes: motion blur is not supported; it is ignored");
    } else {
        std::string msg = "unknown directive '" + name + "'";
        const std::string near = closest_match(name, directive_names());
        if (!near.empty()) msg += "; did you mean '" + near + "'?";
        diag_.error(at, msg);
        return false;
    }
    return true;
}

void Importer::finish(const SourceLoc& end) {
    if (!world_begun_) make_camera();
    if (!current_object_.empty()) diag_.error(objects_[current_object_].loc, "ObjectBegin \"" + current_object_ + "\" has no ObjectEnd");
    for (const StackEntry& e : stack_)
        if (e.kind != 'o')
            diag_.warning(e.loc, std::string(e.kind == 'a' ? "AttributeBegin" : "TransformBegin") + " has no matching " +
                                     (e.kind == 'a' ? "AttributeEnd" : "TransformEnd") + " before the end of the scene");
    for (const auto& [name, p] : pending_materials_) {
        std::vector<std::string> names;
        for (const auto& [n, i] : named_materials_) names.push_back(n);
        std::string msg = "named material \"" + name + "\" is not defined";
        const std::string near = closest_match(name, names);
        if (!near.empty()) msg += "; did you mean \"" + near + "\"?";
        diag_.error(p.first_use, msg);
    }
    if (scene_.lights.empty() && !diag_.has_errors())
        diag_.warning(end, "the scene has no lights and no emitting shapes; it will render black");
}

std::string list_of(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "" : ", ") + ("\"" + n + "\"");
    return s.empty() ? "none" : s;
}

}  // namespace neumann::pbrt
