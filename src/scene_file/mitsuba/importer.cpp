// The <scene> element of a Mitsuba 3 file: <default> values, <include>, ids and <ref>, and the
// dispatch of top-level elements. Pass 1 reads defaults, includes and ids in file order; pass 2
// makes the objects, so a <ref> may name an element defined later in the file, as in Mitsuba.
#include "scene_file/mitsuba/importer.h"

#include <algorithm>
#include <filesystem>

#include "core/read_file.h"

namespace neumann::mitsuba {

namespace fs = std::filesystem;

Importer::Importer(Scene& scene, RenderSettings& settings, Diagnostics& diag, size_t max_triangles,
                   const std::vector<std::pair<std::string, std::string>>& defines)
    : scene_(scene), settings_(settings), diag_(diag), max_triangles_(max_triangles), sub_(diag), defines_(defines) {
    // As in Mitsuba, a -D value is there before any <default>, so the <default> of that name
    // does not replace it (the first value stands); a later -D of the same name wins.
    for (const auto& [name, value] : defines_) sub_.values[name] = value;
    // Mitsuba 3's defaults where they differ from the JSON format's: 4 samples (independent
    // sampler), unlimited depth, a Gaussian filter, and images written as radiance.
    settings_.spp = 4;
    settings_.sampler = SamplerKind::Independent;
    settings_.max_depth = 1024;
    settings_.filter = FilterKind::Gaussian;
    settings_.tonemap = ToneMap::None;
    scene_.materials.push_back(Material{"", Bsdf(Lambert{.albedo = Spectrum(0.5f)})});
    default_material_ = 0;
}

const XmlDocument* Importer::load(const std::string& path, const SourceLoc* included_from) {
    std::string error;
    auto text = read_whole_file(path, error);
    if (!text) {
        if (included_from) diag_.error(*included_from, "cannot include '" + path + "': " + error);
        else diag_.error(SourceLoc{path}, error);
        return nullptr;
    }
    docs_.push_back(std::make_unique<XmlDocument>(*text, path, diag_));
    return docs_.back()->ok() ? docs_.back().get() : nullptr;
}

void Importer::parse_file(const std::string& path) {
    main_folder_ = fs::path(path).parent_path().string();
    if (const XmlDocument* doc = load(path, nullptr)) {
        std::error_code ec;
        open_files_.push_back(fs::weakly_canonical(path, ec).string());
        collect(*doc, true);
        open_files_.pop_back();
    }
    run_queue();
}

void Importer::parse_text(std::string_view text, const std::string& name, const std::string& base_dir) {
    main_folder_ = base_dir;
    docs_.push_back(std::make_unique<XmlDocument>(text, name, diag_));
    if (docs_.back()->ok()) collect(*docs_.back(), true);
    run_queue();
}

void Importer::run_queue() {
    for (const Element& e : queue_) {
        if (diag_.error_count() >= Diagnostics::max_errors || over_limit_) return;
        top_level(e);
    }
    // Bsdfs and textures with an id are made where a <ref> names them; those no <ref> names are
    // made now, so that their mistakes are reported too.
    for (const Element& e : queue_) {
        if (diag_.error_count() >= Diagnostics::max_errors || over_limit_) return;
        const std::string tag = e.tag();
        if (!e.has("id") || referenced_.count(e.node.internal_object())) continue;
        if (tag == "bsdf") bsdf(e);
        else if (tag == "texture") texture(e);
        else if (tag == "emitter" && std::string(e.node.attribute("type").value()) == "area")
            diag_.warning(e.loc(), "this area emitter is named by no shape's <ref>; it emits nothing");
    }
}

std::string Importer::resolve(const Element& at, const std::string& file) const {
    fs::path p(file);
    if (p.is_absolute()) return file;
    // Mitsuba resolves against the main file's folder; a file that is only next to the file that
    // names it (an included one elsewhere) is found there too.
    std::error_code ec;  // a path the file system cannot answer for is "not there"
    const fs::path main = main_folder_.empty() ? p : fs::path(main_folder_) / p;
    if (fs::exists(main, ec) || !at.doc || at.doc->folder() == main_folder_) return main.lexically_normal().string();
    const fs::path local = at.doc->folder().empty() ? p : fs::path(at.doc->folder()) / p;
    return fs::exists(local, ec) ? local.lexically_normal().string() : main.lexically_normal().string();
}

void Importer::collect(const XmlDocument& doc, bool main_file) {
    const Element root{doc.root(), &doc};
    if (root.tag() != "scene") {
        diag_.error(root.loc(), "the " + std::string(main_file ? "file" : "included file") + "'s root element must be <scene>, not <" +
                                    root.tag() + ">");
        return;
    }
    if (auto version = sub_.attr(root, "version")) {
        const int major = std::atoi(version->c_str());
        if (major < 2)
            diag_.warning(root.loc("version"), "scene version " + *version + " is read with Mitsuba 3's plugin and property names; "
                                               "older names (e.g. 'toWorld', 'sampleCount') are not translated");
    }
    for (pugi::xml_node c = doc.root().first_child(); c; c = c.next_sibling()) {
        if (c.type() != pugi::node_element) continue;
        const Element e{c, &doc};
        const std::string tag = e.tag();
        if (tag == "default") {
            auto name = sub_.attr(e, "name");
            auto value = sub_.attr(e, "value");
            if (name) default_names_.insert(*name);
            if (name && value) sub_.values.emplace(*name, *value);  // the first value stands
        } else if (tag == "include") {
            include(e);
        } else if (tag == "path") {
            diag_.warning(e.loc(), "<path> is not supported; files are found next to the main file and the file naming them");
        } else {
            if (e.has("id")) {
                if (auto id = sub_.attr(e, "id")) {
                    auto [it, fresh] = ids_.emplace(*id, e);
                    if (!fresh) {
                        diag_.error(e.loc("id"), "id '" + *id + "' is used twice (first at " + it->second.loc("id").to_string() + ")");
                        continue;
                    }
                }
            }
            queue_.push_back(e);
        }
    }
}

void Importer::include(const Element& e) {
    auto file = sub_.attr(e, "filename");
    if (!file) return;
    const std::string path = resolve(e, *file);
    const SourceLoc at = e.loc("filename");
    std::error_code ec;
    const std::string canonical = fs::weakly_canonical(path, ec).string();
    for (const std::string& open : open_files_)
        if (open == canonical) {
            diag_.error(at, "'" + path + "' includes itself (an include loop)");
            return;
        }
    if (open_files_.size() >= 32) {
        diag_.error(at, "<include> nested more than 32 deep");
        return;
    }
    if (const XmlDocument* doc = load(path, &at)) {
        open_files_.push_back(canonical);
        collect(*doc, false);
        open_files_.pop_back();
    }
}

std::optional<Element> Importer::deref(const Element& ref, std::initializer_list<const char*> tags) {
    if (ref.tag() != "ref") return ref;
    auto id = sub_.attr(ref, "id");
    if (!id) return std::nullopt;
    auto it = ids_.find(*id);
    std::string expected;
    for (const char* t : tags) expected += std::string(expected.empty() ? "" : " or ") + "<" + t + ">";
    if (it == ids_.end()) {
        std::vector<std::string> names;
        for (const auto& [k, v] : ids_)
            for (const char* t : tags)
                if (v.tag() == t) names.push_back(k);
        std::string msg = "no element has the id '" + *id + "'";
        const std::string near = closest_match(*id, names);
        if (!near.empty()) msg += "; did you mean '" + near + "'?";
        diag_.error(ref.loc("id"), msg);
        return std::nullopt;
    }
    for (const char* t : tags)
        if (it->second.tag() == t) {
            referenced_.insert(it->second.node.internal_object());
            return it->second;
        }
    diag_.error(ref.loc("id"), "id '" + *id + "' names a <" + it->second.tag() + "> (at " + it->second.loc().to_string() + "), not " + expected);
    return std::nullopt;
}

void Importer::top_level(const Element& e) {
    const std::string tag = e.tag();
    if (tag == "integrator") integrator(e);
    else if (tag == "sensor") sensor(e);
    else if (tag == "shape") shape(e);
    else if (tag == "emitter") {
        // An area emitter with an id waits for the shape whose <ref> names it.
        if (!(e.has("id") && std::string(e.node.attribute("type").value()) == "area")) emitter(e);
    } else if (tag == "bsdf" || tag == "texture") {
        if (!e.has("id")) diag_.warning(e.loc(), "a top-level <" + tag + "> without an id cannot be used; it is ignored");
    }
    else if (tag == "medium" || tag == "phase" || tag == "volume")
        diag_.warning(e.loc(), "<" + tag + "> is not supported (neumann renders no participating media); it is ignored");
    else {
        const std::vector<std::string> known = {"integrator", "sensor", "shape", "emitter", "bsdf", "texture", "default", "include", "medium"};
        std::string msg = "unknown element <" + tag + "> in <scene>";
        const std::string near = closest_match(tag, known);
        if (!near.empty()) msg += "; did you mean <" + near + ">?";
        diag_.error(e.loc(), msg);
    }
}

void Importer::finish(const SourceLoc& end) {
    make_camera();
    // Mitsuba takes a -D the scene never asks for in silence; here it is a warning, since it is
    // most often a misspelt name (the scene then renders with its own default).
    for (const auto& [name, value] : defines_) {
        if (default_names_.count(name) || sub_.used.count(name)) continue;
        std::vector<std::string> known(default_names_.begin(), default_names_.end());
        std::string msg = "-D " + name + "=" + value + ": the scene has no <default name=\"" + name + "\"> and no $" + name +
                          "; the value is not used";
        const std::string near = closest_match(name, known);
        if (!near.empty()) msg += "; did you mean '" + near + "'?";
        diag_.warning(SourceLoc{end.file}, msg);
    }
    if (!one_sided_.empty()) {
        std::string others;
        for (size_t i = 1; i < one_sided_.size(); ++i) {
            const SourceLoc& l = one_sided_[i].loc;
            others += std::string(i == 1 ? "" : ", ") + (l.file == one_sided_[0].loc.file ? std::to_string(l.line) + ":" + std::to_string(l.column) : l.to_string());
        }
        diag_.warning(one_sided_[0].loc, one_sided_[0].what + " is not inside a 'twosided'" +
                                             (others.empty() ? "" : " (nor are the bsdfs at " + others + ")") +
                                             ": Mitsuba renders the back side black, neumann scatters on both sides");
    }
    // Mitsuba's camera sees nothing nearer than near_clip or farther than far_clip; ours has no
    // clipping planes, which matters only where the scene reaches past them.
    if (camera_.present && !diag_.has_errors()) {
        Bounds3f b;
        for (const Vec3f& p : scene_.positions) b.extend(p);
        for (const Sphere& s : scene_.spheres) {
            b.extend(s.center - Vec3f(s.radius));
            b.extend(s.center + Vec3f(s.radius));
        }
        if (!scene_.positions.empty() || !scene_.spheres.empty()) {
            const Vec3f eye = camera_.to_world.point({0, 0, 0});
            float farthest = 0;
            for (int c = 0; c < 8; ++c) {
                const Vec3f corner{c & 1 ? b.hi.x : b.lo.x, c & 2 ? b.hi.y : b.lo.y, c & 4 ? b.hi.z : b.lo.z};
                farthest = std::max(farthest, length(corner - eye));
            }
            const Vec3f nearest_point{std::clamp(eye.x, b.lo.x, b.hi.x), std::clamp(eye.y, b.lo.y, b.hi.y), std::clamp(eye.z, b.lo.z, b.hi.z)};
            if (farthest > camera_.far_clip)
                diag_.warning(camera_.far_loc, "the scene reaches " + fmt(farthest) + " from the camera, beyond 'far_clip' " +
                                                   fmt(camera_.far_clip) + ": Mitsuba clips what lies farther, neumann does not clip");
            if (length(nearest_point - eye) < camera_.near_clip)
                diag_.warning(camera_.near_loc, "the scene comes nearer to the camera than 'near_clip' " + fmt(camera_.near_clip) +
                                                    ": Mitsuba clips what lies nearer, neumann does not clip");
        }
    }
    if (!camera_.present && !diag_.has_errors())
        diag_.warning(end, "the scene has no <sensor>; a perspective camera at the origin looks along +z");
    if (scene_.lights.empty() && !diag_.has_errors())
        diag_.warning(end, "the scene has no lights and no emitting shapes; it will render black");
}

bool Importer::over_triangle_limit(const SourceLoc& at) {
    // Shapegroups' triangles are stored once each and count once.
    if (scene_.triangle_count() + prototype_triangles_ > max_triangles_ && !over_limit_) {
        diag_.error(at, "the scene has " + std::to_string(scene_.triangle_count() + prototype_triangles_) +
                            " triangles after this shape, more than the limit of " + std::to_string(max_triangles_));
        over_limit_ = true;
    }
    return over_limit_ || pbrt::over_triangle_limit(scene_, max_triangles_, over_limit_, at, diag_);
}

}  // namespace neumann::mitsuba
