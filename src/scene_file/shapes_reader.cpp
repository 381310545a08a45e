// Shapes of a scene file: meshes (OBJ, PLY), spheres, quads, rectangles, disks and teapots, merged
// into the scene's triangle arrays in world space; emitting shapes become lights.
#include "scene_file/scene_builder.h"

#include <cmath>
#include <filesystem>

#include "geometry/teapot.h"
#include "scene/loaders/obj_loader.h"
#include "scene/loaders/ply_loader.h"

namespace neumann {

using json::Value;

namespace fs = std::filesystem;

namespace {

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

TriangleMesh quad_mesh(const Vec3f& a, const Vec3f& b, const Vec3f& c, const Vec3f& d) {
    TriangleMesh m;
    m.positions = {a, b, c, d};
    m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

TriangleMesh disk_mesh(int segments) {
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

bool is_identity(const Mat4& m) {
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            if (m.m[i][j] != (i == j ? 1.0f : 0.0f)) return false;
    return true;
}

}  // namespace


SceneBuilder::Emission SceneBuilder::read_emission(const Value& shape, const std::string& path) {
    Emission e;
    if (auto s = r_.get_spectrum(shape, "emission", path, false)) {
        e.radiance = *s;
        e.present = !s->is_black();
    }
    e.two_sided = r_.get_bool(shape, "two_sided", path, false);
    return e;
}

void SceneBuilder::add_triangles(const TriangleMesh& mesh, const Transform& xf, uint32_t mat, const Emission& emission,
                                 const std::vector<uint32_t>* face_materials,
                                 const std::vector<Emission>* face_emission) {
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

void SceneBuilder::read_mesh(const Value& s, const std::string& path, const Transform& xf, std::optional<uint32_t> mat, const Emission& emission) {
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

void SceneBuilder::read_shapes(const Value& v, const std::string& path) {
    if (!v.is_array()) { r_.error(v, path, std::string("'shapes' must be an array, not ") + v.type_name()); return; }
    for (size_t i = 0; i < v.array.size(); ++i)
        if (!read_shape(v.array[i], index_path(path, i), Transform{}, std::nullopt)) return;
}

void SceneBuilder::read_prototypes(const Value& v, const std::string& path) {
    if (!v.is_array()) { r_.error(v, path, std::string("'prototypes' must be an array, not ") + v.type_name()); return; }
    for (size_t i = 0; i < v.array.size(); ++i) {
        const Value& s = v.array[i];
        const std::string p = index_path(path, i);
        if (!r_.expect_object(s, p, "a prototype")) continue;
        auto name = r_.get_string(s, "name", p, true);
        if (!name) continue;
        if (prototypes_.count(*name)) {
            r_.error(*s.find("name"), member_path(p, "name"), "prototype '" + *name + "' is defined twice");
            continue;
        }
        // Read the shape as any other, into empty triangle arrays that become the prototype's
        // object space; what emits (lights sample world-space triangles) or is analytic (spheres)
        // is kept as JSON instead and read again, flattened, at each instance.
        Prototype proto{&s, p, -1};
        std::vector<Vec3f> positions, normals;
        std::vector<Vec2f> uvs;
        std::vector<uint32_t> indices, tri_material;
        std::vector<int32_t> tri_light;
        std::swap(positions, scene_.positions); std::swap(normals, scene_.normals); std::swap(uvs, scene_.uvs);
        std::swap(indices, scene_.indices); std::swap(tri_material, scene_.tri_material); std::swap(tri_light, scene_.tri_light);
        const size_t lights_before = scene_.lights.size(), spheres_before = scene_.spheres.size();
        const size_t shapes_before = scene_.shape_count, emitting_before = scene_.emitting_shape_count;
        read_shape(s, p, Transform{}, std::nullopt, /*prototype=*/true);
        std::swap(positions, scene_.positions); std::swap(normals, scene_.normals); std::swap(uvs, scene_.uvs);
        std::swap(indices, scene_.indices); std::swap(tri_material, scene_.tri_material); std::swap(tri_light, scene_.tri_light);
        const bool flatten = scene_.lights.size() > lights_before || scene_.spheres.size() > spheres_before;
        scene_.lights.resize(lights_before);
        scene_.spheres.resize(spheres_before);
        scene_.shape_count = shapes_before;
        scene_.emitting_shape_count = emitting_before;
        prototype_triangles_ += indices.size() / 3;
        if (!flatten) {
            MeshPrototype mp;
            mp.name = *name;
            mp.positions = std::move(positions);
            mp.normals = std::move(normals);
            mp.uvs = std::move(uvs);
            mp.indices = std::move(indices);
            mp.tri_material = std::move(tri_material);
            proto.index = int32_t(scene_.prototypes.size());
            scene_.prototypes.push_back(std::move(mp));
        }
        prototypes_.emplace(*name, proto);
    }
}

void SceneBuilder::read_instance(const Value& s, const std::string& p, const Transform& xf, std::optional<uint32_t> mat) {
    auto name = r_.get_string(s, "prototype", p, true);
    if (!name) return;
    const auto it = prototypes_.find(*name);
    if (it == prototypes_.end()) {
        std::vector<std::string> known;
        for (const auto& [n, unused] : prototypes_) known.push_back(n);
        const std::string near = closest_match(*name, known);
        r_.error(*s.find("prototype"), member_path(p, "prototype"), "prototype '" + *name + "' is not defined" +
                 (near.empty() ? " (defined: " + list_names(known) + ")" : "; did you mean '" + near + "'?"));
        return;
    }
    const Prototype& proto = it->second;
    if (proto.index < 0) {
        // Emitting or analytic prototypes are read again at every placement (flattened).
        read_shape(*proto.shape, proto.path, xf, mat);
        return;
    }
    if (xf.matrix().inverse() == std::nullopt) {
        r_.error(*s.find("transform"), member_path(p, "transform"), "an instance's transform must be invertible");
        return;
    }
    scene_.instances.push_back({uint32_t(proto.index), xf, mat ? int32_t(*mat) : -1});
    ++scene_.shape_count;
    // One record each: a limit far above any real scene that still stops a runaway generator.
    if (scene_.instances.size() > max_triangles_) r_.error(s, p, "more than " + std::to_string(max_triangles_) + " instances");
}

bool SceneBuilder::read_shape(const Value& s, const std::string& p, const Transform& parent,
                              std::optional<uint32_t> material_override, bool prototype) {
    {
        if (!r_.expect_object(s, p, "a shape")) return true;
        auto type = r_.get_string(s, "type", p, true);
        if (!type) return true;
        const size_t lights_before = scene_.lights.size();
        auto mat = shape_material(s, p);
        if (material_override) mat = material_override;
        Emission emission = read_emission(s, p);
        Transform xf = parent;
        bool has_transform = !is_identity(parent.matrix());
        if (const Value* t = s.find("transform")) { xf = parent * read_transform(r_, *t, member_path(p, "transform")); has_transform = true; }
        std::vector<std::string> keys = {"type", "material", "emission", "two_sided", "transform"};
        if (prototype) keys.push_back("name");
        if (*type == "instance") {
            if (prototype) { r_.error(*s.find("type"), member_path(p, "type"), "a prototype cannot be an instance"); return true; }
            if (emission.present) r_.error(*s.find("emission"), member_path(p, "emission"), "an instance cannot emit; give its prototype the emission");
            read_instance(s, p, xf, mat);
            r_.check_keys(s, p, "an instance shape", {"type", "prototype", "material", "transform"});
            return true;
        }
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
            if (!verts) { r_.error(s, p, "missing required key 'vertices' (4 points)"); return true; }
            if (!verts->is_array() || verts->array.size() != 4) {
                r_.error(*verts, vp, "a quad needs 'vertices': an array of 4 points");
                return true;
            }
            Vec3f q[4];
            bool ok = true;
            for (size_t k = 0; k < 4; ++k) {
                auto pt = r_.vec3(verts->array[k], index_path(vp, k));
                if (!pt) { ok = false; break; }
                q[k] = *pt;
            }
            if (!ok) return true;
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
            std::vector<std::string> known = {"mesh", "sphere", "quad", "rectangle", "disk", "teapot", "instance"};
            std::string near = closest_match(*type, known);
            r_.error(*s.find("type"), member_path(p, "type"), "unknown shape type '" + *type + "'" +
                     (near.empty() ? " (expected one of: " + list_names(known) + ")" : "; did you mean '" + near + "'?"));
            return true;
        }
        r_.check_keys(s, p, "a " + *type + " shape", keys);
        ++scene_.shape_count;
        if (scene_.lights.size() > lights_before) ++scene_.emitting_shape_count;
        // A few bytes of JSON can ask for any number of subdivided teapots: stop at the limit
        // rather than at the machine's memory (and before 32-bit vertex indices wrap).
        if (scene_.triangle_count() + prototype_triangles_ > max_triangles_ || scene_.positions.size() > max_triangles_ * 3) {
            r_.error(s, p, "the scene has " + std::to_string(scene_.triangle_count() + prototype_triangles_) +
                               " triangles after this shape, more than the limit of " +
                               std::to_string(max_triangles_));
            return false;
        }
    }
    return true;
}

}  // namespace neumann
