// The glTF file as a whole: parsing (our JSON reader first, for line:col, then tinygltf), the
// extensions and features neumann does not render, the node hierarchy of the default scene with
// its transforms (matrix, or translation * rotation * scale), cameras, and the checks at the end.
#include "scene_file/gltf/importer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>

namespace neumann::gltf {

namespace {

constexpr uint32_t glb_magic = 0x46546C67;       // "glTF"
constexpr uint32_t glb_json_chunk = 0x4E4F534A;  // "JSON"

uint32_t read_u32(std::string_view b, size_t at) {
    uint32_t v = 0;
    std::memcpy(&v, b.data() + at, 4);
    return v;
}

/// tinygltf's messages, one per line, without the trailing newline.
std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    size_t start = 0;
    while (start < text.size()) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        std::string line = text.substr(start, end - start);
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        if (!line.empty()) out.push_back(line);
        start = end + 1;
    }
    return out;
}

const std::set<std::string>& supported_extensions() {
    static const std::set<std::string> s = {"KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_materials_transmission",
                                            "KHR_materials_ior", "KHR_materials_specular"};
    return s;
}

}  // namespace

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

/// tinygltf's image callback: keep the encoded bytes; the baseColor textures are decoded once
/// they are known to be used (and as sRGB), the others never.
bool store_image_bytes(tinygltf::Image* image, const int index, std::string*, std::string*, int, int, const unsigned char* bytes,
                       int size, void* user) {
    auto* self = static_cast<Importer*>(user);
    self->image_bytes_[index] = std::string(reinterpret_cast<const char*>(bytes), size_t(std::max(size, 0)));
    image->width = image->height = 0;
    return true;
}

Importer::Importer(Scene& scene, RenderSettings& settings, Diagnostics& diag, size_t max_triangles)
    : scene_(scene), settings_(settings), diag_(diag), max_triangles_(max_triangles) {
    // Material 0 is the scenes' unnamed default, as in the other formats (`neumann info` does not
    // count it); a primitive without a material gets glTF's own default (make_material(-1)).
    scene_.materials.push_back(Material{"", Bsdf(Lambert{.albedo = Spectrum(0.5f)})});
}

SourceLoc Importer::at(std::initializer_list<Key> path) const {
    SourceLoc loc{name_};
    const json::Value* v = json_ ? &*json_ : nullptr;
    if (v) { loc.line = v->line; loc.column = v->column; }
    std::string spelled;
    for (const Key& k : path) {
        spelled += k.name ? (spelled.empty() ? "" : ".") + std::string(k.name) : "[" + std::to_string(k.index) + "]";
        if (!v) continue;
        const json::Value* next = nullptr;
        if (k.name && v->is_object()) {
            for (size_t i = 0; i < v->object.size(); ++i)
                if (v->object[i].first == k.name) next = &v->object[i].second;
        } else if (!k.name && v->is_array() && k.index >= 0 && size_t(k.index) < v->array.size()) {
            next = &v->array[size_t(k.index)];
        }
        v = next;
        if (v) { loc.line = v->line; loc.column = v->column; }
    }
    loc.json_path = spelled;
    return loc;
}

bool Importer::parse(std::string_view bytes, const std::string& base_dir) {
    const bool binary = bytes.size() >= 4 && read_u32(bytes, 0) == glb_magic;
    std::string_view json_text = bytes;
    if (binary) {
        // 12-byte header, then the JSON chunk: its length, its type, its text.
        if (bytes.size() < 20 || read_u32(bytes, 16) != glb_json_chunk || size_t(read_u32(bytes, 12)) > bytes.size() - 20) {
            diag_.error(SourceLoc{name_}, "not a valid .glb file: its first chunk is not a JSON chunk inside the file");
            return false;
        }
        json_text = bytes.substr(20, read_u32(bytes, 12));
    }
    // Our reader first: its syntax errors carry line:col (in a .glb, of the JSON chunk's text).
    json_ = json::parse(json_text, name_, diag_);
    if (!json_) return false;
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(store_image_bytes, this);
    std::string err, warn;
    const bool ok = binary ? loader.LoadBinaryFromMemory(&model_, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                                                         unsigned(bytes.size()), base_dir)
                           : loader.LoadASCIIFromString(&model_, &err, &warn, bytes.data(), unsigned(bytes.size()), base_dir);
    for (const std::string& w : lines_of(warn)) diag_.warning(SourceLoc{name_}, w);
    for (const std::string& e : lines_of(err)) diag_.error(SourceLoc{name_}, e);
    if (!ok && !diag_.has_errors()) diag_.error(SourceLoc{name_}, "tinygltf could not read the file");
    return ok && !diag_.has_errors();
}

void Importer::warn_unsupported() {
    const auto& known = supported_extensions();
    for (size_t i = 0; i < model_.extensionsRequired.size(); ++i) {
        const std::string& e = model_.extensionsRequired[i];
        if (!known.count(e))
            diag_.error(at({"extensionsRequired", int(i)}), "extension '" + e + "' is required by the file and not supported");
    }
    for (size_t i = 0; i < model_.extensionsUsed.size(); ++i) {
        const std::string& e = model_.extensionsUsed[i];
        const bool required = std::find(model_.extensionsRequired.begin(), model_.extensionsRequired.end(), e) !=
                              model_.extensionsRequired.end();
        if (!known.count(e) && !required)
            diag_.warning(at({"extensionsUsed", int(i)}), "extension '" + e + "' is not supported; it is ignored");
    }
    if (!model_.skins.empty())
        diag_.warning(at({"skins"}), "skins are not supported; skinned meshes are rendered in their bind pose");
    if (!model_.animations.empty())
        diag_.warning(at({"animations"}), "animations are not supported; the scene is rendered without them");
}

std::optional<Transform> Importer::local_transform(const tinygltf::Node& n, int index) {
    Mat4 m;
    if (n.matrix.size() == 16) {
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m.m[r][c] = float(n.matrix[size_t(c * 4 + r)]);  // column-major
    } else {
        // T * R * S, the rotation a unit quaternion (x, y, z, w).
        Mat4 t, r, s;
        if (n.translation.size() == 3)
            for (int i = 0; i < 3; ++i) t.m[i][3] = float(n.translation[size_t(i)]);
        if (n.scale.size() == 3)
            for (int i = 0; i < 3; ++i) s.m[i][i] = float(n.scale[size_t(i)]);
        if (n.rotation.size() == 4) {
            double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
            const double len = std::sqrt(x * x + y * y + z * z + w * w);
            if (len > 0) { x /= len; y /= len; z /= len; w /= len; }
            const double q[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                                    {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                                    {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) r.m[i][j] = float(q[i][j]);
        }
        m = t * r * s;
    }
    auto inv = m.inverse();
    if (!inv) {
        diag_.warning(at({"nodes", index}), "node " + std::to_string(index) + " has a singular transform (a zero scale); "
                                            "it and its children are not rendered");
        return std::nullopt;
    }
    return Transform(m, *inv);
}

void Importer::node(int index, const Transform& parent, std::vector<int>& stack) {
    if (diag_.error_count() >= Diagnostics::max_errors || over_limit_) return;
    if (std::find(stack.begin(), stack.end(), index) != stack.end()) {
        diag_.error(at({"nodes", stack.back(), "children"}), "node " + std::to_string(index) + " is its own ancestor");
        return;
    }
    const tinygltf::Node& n = model_.nodes[size_t(index)];
    const std::optional<Transform> local = local_transform(n, index);
    if (!local) return;
    const Transform to_world = parent * *local;
    stack.push_back(index);
    if (n.mesh >= 0) {
        if (size_t(n.mesh) >= model_.meshes.size()) diag_.error(at({"nodes", index, "mesh"}), "mesh " + std::to_string(n.mesh) + " does not exist");
        else mesh(n.mesh, index, to_world);
    }
    if (n.camera >= 0) {
        if (size_t(n.camera) >= model_.cameras.size())
            diag_.error(at({"nodes", index, "camera"}), "camera " + std::to_string(n.camera) + " does not exist");
        else camera(n.camera, index, to_world);
    }
    if (auto it = n.extensions.find("KHR_lights_punctual"); it != n.extensions.end() && it->second.Has("light")) {
        const int li = it->second.Get("light").GetNumberAsInt();
        if (li < 0 || size_t(li) >= model_.lights.size())
            diag_.error(at({"nodes", index, "extensions", "KHR_lights_punctual", "light"}), "light " + std::to_string(li) + " does not exist");
        else light(li, index, to_world);
    }
    for (size_t c = 0; c < n.children.size(); ++c) {
        const int child = n.children[c];
        if (child < 0 || size_t(child) >= model_.nodes.size())
            diag_.error(at({"nodes", index, "children", int(c)}), "node " + std::to_string(child) + " does not exist");
        else node(child, to_world, stack);
    }
    stack.pop_back();
}

void Importer::camera(int camera_index, int node_index, const Transform& to_world) {
    if (camera_made_) { ++cameras_skipped_; return; }
    const tinygltf::Camera& c = model_.cameras[size_t(camera_index)];
    CameraDesc d;
    d.position = to_world.point({0, 0, 0});
    // glTF's camera looks down its local -z with +y up and +x to the image's right.
    const Vec3f forward = normalize(to_world.vector({0, 0, -1})), up = normalize(to_world.vector({0, 1, 0}));
    d.look_at = d.position + forward;
    d.up = up;
    d.mirrored = dot(to_world.vector({1, 0, 0}), cross(forward, up)) < 0;
    // glTF gives no resolution: 512 rows, and columns for the camera's aspect ratio.
    auto columns = [](double aspect) { return std::clamp(int(std::lround(512 * aspect)), 1, 16384); };
    d.height = 512;
    if (c.type == "perspective") {
        const double yfov = c.perspective.yfov;
        if (!(yfov > 0 && yfov < pi)) {
            diag_.error(at({"cameras", camera_index, "perspective", "yfov"}), "'yfov' must be in (0, pi) radians, got " + num(yfov));
            return;
        }
        d.width = c.perspective.aspectRatio > 0 ? columns(c.perspective.aspectRatio) : 512;
        // Our fov spans the shorter side; glTF's yfov the height.
        const double t = std::tan(yfov / 2) * (d.width < d.height ? double(d.width) / d.height : 1.0);
        d.fov_deg = float(2 * std::atan(t) * 180 / pi);
    } else if (c.type == "orthographic") {
        const double xmag = std::abs(c.orthographic.xmag), ymag = std::abs(c.orthographic.ymag);
        if (!(xmag > 0 && ymag > 0)) {
            diag_.error(at({"cameras", camera_index, "orthographic"}), "'xmag' and 'ymag' must not be zero");
            return;
        }
        d.width = columns(xmag / ymag);
        d.projection = Projection::Orthographic;
        // xmag and ymag are half the view's width and height.
        d.ortho_extent = float(2 * (d.width < d.height ? xmag : ymag));
    } else {
        diag_.error(at({"cameras", camera_index, "type"}), "camera type '" + c.type + "' is not perspective or orthographic");
        return;
    }
    scene_.camera = Camera(d);
    camera_made_ = true;
    const std::string& nn = model_.nodes[size_t(node_index)].name;
    camera_node_ = "node " + std::to_string(node_index) + (nn.empty() ? "" : " '" + nn + "'");
}

void Importer::default_camera() {
    Bounds3f b;
    for (const Vec3f& p : scene_.positions) b.extend(p);
    CameraDesc d;
    d.fov_deg = 40;
    if (!scene_.positions.empty()) {
        // Back along +z until the bounding sphere fits the field of view.
        const Vec3f c = 0.5f * (b.lo + b.hi);
        const float r = std::max(0.5f * length(b.hi - b.lo), 1e-3f);
        d.look_at = c;
        d.position = c + Vec3f(0, 0, r / std::sin(radians(d.fov_deg) * 0.5f));
    }
    scene_.camera = Camera(d);
    diag_.warning(SourceLoc{name_}, "the file has no camera; one looking down -z frames the scene's bounds (fov 40 degrees, 512x512)");
}

void Importer::finish() {
    if (!camera_made_) default_camera();
    else if (cameras_skipped_ > 0)
        diag_.warning(SourceLoc{name_}, "the scene has " + std::to_string(cameras_skipped_ + 1) + " cameras; the first one met (" +
                                            camera_node_ + ") is used");
    if (scene_.lights.empty())
        diag_.warning(SourceLoc{name_}, "the scene has no lights (no KHR_lights_punctual light, no emissive material); it will render black");
}

void Importer::run(std::string_view bytes, const std::string& name, const std::string& base_dir) {
    name_ = name;
    // glTF files carry no render settings: the JSON format's defaults, and no tone curve (as for
    // Mitsuba files; glTF viewers differ in their tone mapping).
    settings_.tonemap = ToneMap::None;
    if (!parse(bytes, base_dir)) return;
    warn_unsupported();
    if (diag_.has_errors()) return;
    std::vector<int> roots;
    if (model_.scenes.empty()) {
        // No scene: every node that is nobody's child.
        std::vector<bool> child(model_.nodes.size(), false);
        for (const tinygltf::Node& n : model_.nodes)
            for (int c : n.children)
                if (c >= 0 && size_t(c) < child.size()) child[size_t(c)] = true;
        for (size_t i = 0; i < child.size(); ++i)
            if (!child[i]) roots.push_back(int(i));
        if (!roots.empty()) diag_.warning(SourceLoc{name_}, "the file has no scenes; its root nodes are rendered");
    } else {
        int s = model_.defaultScene;
        if (s >= int(model_.scenes.size())) {
            diag_.error(at({"scene"}), "scene " + std::to_string(s) + " does not exist");
            return;
        }
        if (s < 0) s = 0;
        const std::vector<int>& nodes = model_.scenes[size_t(s)].nodes;
        for (size_t i = 0; i < nodes.size(); ++i) {
            if (nodes[i] < 0 || size_t(nodes[i]) >= model_.nodes.size())
                diag_.error(at({"scenes", s, "nodes", int(i)}), "node " + std::to_string(nodes[i]) + " does not exist");
            else roots.push_back(nodes[i]);
        }
    }
    std::vector<int> stack;
    for (int r : roots) node(r, Transform{}, stack);
    if (diag_.has_errors()) return;
    finish();
}

}  // namespace neumann::gltf
