// Mitsuba 3 shapes as neumann geometry: obj and ply meshes, rectangle, cube and disk as triangle
// meshes, sphere analytic (scene_file/pbrt's place_shape, shared). Mitsuba's geometric normal is
// the winding of the world-space triangle (flip_normals reverses it); uv's v runs down the image
// in Mitsuba and up in neumann, so uv is flipped on the way in.
#include <cmath>

#include "scene/loaders/obj_loader.h"
#include "scene/loaders/ply_loader.h"
#include "scene_file/mitsuba/importer.h"

namespace neumann::mitsuba {

namespace {

/// A quad [-1, 1]^2 at z = z0 with normal +z (Mitsuba's rectangle), Mitsuba uv with v flipped.
void add_quad(TriangleMesh& m, const Vec3f& o, const Vec3f& du, const Vec3f& dv) {
    const uint32_t b = uint32_t(m.positions.size());
    const Vec3f n = normalize(cross(du, dv));
    const Vec3f p[4] = {o - du - dv, o + du - dv, o + du + dv, o - du + dv};
    const Vec2f uv[4] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};  // Mitsuba (0,0), (1,0), (1,1), (0,1)
    for (int i = 0; i < 4; ++i) {
        m.positions.push_back(p[i]);
        m.normals.push_back(n);
        m.uvs.push_back(uv[i]);
    }
    m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
}

TriangleMesh disk_mesh(int segments) {
    TriangleMesh m;
    m.positions.push_back({0, 0, 0});
    m.normals.push_back({0, 0, 1});
    m.uvs.push_back({0, 0.5f});
    for (int i = 0; i < segments; ++i) {
        const float phi = two_pi * float(i) / float(segments);
        m.positions.push_back({std::cos(phi), std::sin(phi), 0});
        m.normals.push_back({0, 0, 1});
        m.uvs.push_back({1, 1 - float(i) / float(segments)});  // Mitsuba's (radius, angle / 2 pi), v flipped
    }
    for (int i = 0; i < segments; ++i) m.indices.insert(m.indices.end(), {0u, uint32_t(1 + i), uint32_t(1 + (i + 1) % segments)});
    return m;
}

const std::vector<std::string>& shape_types() {
    static const std::vector<std::string> t = {"obj", "ply", "rectangle", "cube", "sphere", "disk", "serialized", "cylinder",
                                               "shapegroup", "instance", "bsplinecurve", "linearcurve", "sdfgrid", "mesh"};
    return t;
}

}  // namespace

void Importer::shape(const Element& e) {
    PropertyList ps(e, sub_);
    const auto type_attr = sub_.attr(e, "type");
    if (!type_attr) return;
    const std::string& type = *type_attr;
    const std::string what = "shape '" + type + "'";
    pbrt::ShapeRecord s;
    s.loc = e.loc();
    s.material = default_material_;
    bool ok = true;
    const Transform to_world = ps.get_transform("to_world", ok);
    if (!ok) return;
    const bool flip_normals = ps.get_bool("flip_normals", false);
    // Mitsuba keeps the world-space winding; place_shape follows the object-space normal through
    // mirroring transforms unless told to reverse it.
    s.reverse_orientation = flip_normals != to_world.swaps_handedness();
    s.to_world = to_world;
    if (type == "obj" || type == "ply") {
        const std::string file = ps.get_string("filename", "");
        if (file.empty()) { diag_.error(e.loc(), what + " needs <string name=\"filename\">"); return; }
        const std::string path = resolve(e, file);
        Diagnostics local;
        std::optional<TriangleMesh> mesh;
        if (type == "obj") {
            // Mitsuba ignores the .mtl library: the shape's bsdf is the material.
            if (auto r = load_obj(path, local)) mesh = std::move(r->mesh);
        } else {
            mesh = load_ply(path, local);
        }
        if (!mesh) {
            std::string why = "unreadable";
            for (const auto& en : local.entries())
                if (en.severity == Severity::Error) { why = en.message + (en.loc.line ? " (at " + en.loc.to_string() + ")" : ""); break; }
            diag_.error(ps.loc_of("filename"), "cannot load '" + path + "': " + why);
            return;
        }
        s.mesh = std::move(*mesh);
        s.mesh.face_material.clear();
        s.mesh.material_names.clear();
        if (ps.get_bool("face_normals", false)) s.mesh.normals.clear();
        // OBJ's v runs up, as ours does; Mitsuba flips it (flip_tex_coords) to its own downward v.
        const bool flip_tex = ps.get_bool("flip_tex_coords", type == "obj");
        if (flip_tex != (type == "obj"))
            for (Vec2f& uv : s.mesh.uvs) uv.y = 1 - uv.y;
    } else if (type == "rectangle") {
        add_quad(s.mesh, {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    } else if (type == "cube") {
        for (int axis = 0; axis < 3; ++axis)
            for (float side : {-1.0f, 1.0f}) {
                Vec3f n(0.0f), du(0.0f), dv(0.0f);
                (axis == 0 ? n.x : axis == 1 ? n.y : n.z) = side;
                (axis == 0 ? du.y : axis == 1 ? du.z : du.x) = 1;
                dv = cross(n, du);  // du x dv = n: outward
                add_quad(s.mesh, n, du, dv);
            }
    } else if (type == "disk") {
        // 256 segments: the polygon's area is 0.01 % short of the disk's.
        s.mesh = disk_mesh(256);
    } else if (type == "sphere") {
        s.is_sphere = true;
        s.radius = ps.get_float("radius", 1);
        if (!(s.radius > 0)) { diag_.error(ps.loc_of("radius"), "a sphere's 'radius' must be positive, got " + fmt(s.radius)); return; }
        const Vec3f center = ps.get_vec3("center").value_or(Vec3f(0.0f));
        s.to_world = to_world * Transform::translate(center);
        s.reverse_orientation = flip_normals;  // an analytic sphere's normal points out under any transform
    } else if (type == "shapegroup") {
        shape_group(e);  // built here unless an instance already needed it
        for (Property& p : ps.props) p.used = true;
        for (auto& o : ps.objects) o.used = true;
        return;
    } else if (type == "instance") {
        instance(ps, to_world);
        return;
    } else if (type == "serialized") {
        diag_.error(e.loc("type"), what + " is not supported (convert the mesh to .ply or .obj)");
        return;
    } else if (type == "cylinder" || type == "bsplinecurve" || type == "linearcurve" || type == "sdfgrid") {
        for (Property& p : ps.props) p.used = true;
        for (auto& o : ps.objects) o.used = true;
        diag_.warning(e.loc("type"), what + " is not supported; it is skipped");
        return;
    } else {
        std::string msg = "unknown shape type '" + type + "'";
        const std::string near = closest_match(type, shape_types());
        if (!near.empty()) msg += "; did you mean '" + near + "'?";
        diag_.error(e.loc("type"), msg);
        return;
    }
    if (flip_normals && !s.is_sphere)
        for (Vec3f& n : s.mesh.normals) n = -n;
    pbrt::AreaLightDesc light;
    bool have_bsdf = false;
    for (PropertyList::Object& o : ps.objects) {
        if (!o.name.empty() && o.name != "bsdf" && o.name != "emitter") continue;
        auto target = deref(o.el, {"bsdf", "emitter", "medium"});
        o.used = true;
        if (!target) continue;
        if (target->tag() == "bsdf") {
            if (have_bsdf) diag_.warning(target->loc(), what + " has a second <bsdf>; the first is used");
            else s.material = bsdf(*target);
            have_bsdf = true;
        } else if (target->tag() == "emitter") {
            const auto etype = sub_.attr(*target, "type");
            if (!etype) continue;
            if (*etype != "area") {
                diag_.error(target->loc("type"), "a shape's <emitter> must be of type 'area', not '" + *etype + "'");
                continue;
            }
            light = area_emitter(*target);
        } else {
            diag_.warning(target->loc(), "media are not supported (neumann renders no participating media); the <medium> is ignored");
        }
    }
    ps.warn_unused(what);
    if (diag_.error_count() >= Diagnostics::max_errors) return;
    ++scene_.shape_count;
    const size_t lights_before = scene_.lights.size();
    pbrt::place_shape(scene_, s, s.to_world, light.present ? &light : nullptr, diag_);
    if (scene_.lights.size() > lights_before) ++scene_.emitting_shape_count;
    over_triangle_limit(e.loc());
}

int32_t Importer::shape_group(const Element& g) {
    const void* key = g.node.internal_object();
    if (auto it = groups_.find(key); it != groups_.end()) return it->second;
    groups_[key] = -1;  // a group that (through refs) contains itself finds -1
    // The group's shapes are read as any others, into empty arrays that become the prototype's
    // object space; Mitsuba keeps the world-space winding, so instances do not flip it.
    Scene scratch;
    std::swap(scratch.positions, scene_.positions); std::swap(scratch.normals, scene_.normals);
    std::swap(scratch.uvs, scene_.uvs); std::swap(scratch.indices, scene_.indices);
    std::swap(scratch.tri_material, scene_.tri_material); std::swap(scratch.tri_light, scene_.tri_light);
    const size_t lights_before = scene_.lights.size(), spheres_before = scene_.spheres.size();
    const size_t shapes_before = scene_.shape_count, emitting_before = scene_.emitting_shape_count;
    PropertyList ps(g, sub_);
    for (PropertyList::Object& o : ps.objects) {
        o.used = true;
        auto child = deref(o.el, {"shape"});
        if (!child) continue;
        if (std::string(child->node.attribute("type").value()) == "shapegroup" ||
            std::string(child->node.attribute("type").value()) == "instance") {
            diag_.error(child->loc("type"), "a shapegroup cannot hold another shapegroup or an instance");
            continue;
        }
        shape(*child);
    }
    ps.warn_unused("shape 'shapegroup'");
    std::swap(scratch.positions, scene_.positions); std::swap(scratch.normals, scene_.normals);
    std::swap(scratch.uvs, scene_.uvs); std::swap(scratch.indices, scene_.indices);
    std::swap(scratch.tri_material, scene_.tri_material); std::swap(scratch.tri_light, scene_.tri_light);
    if (scene_.lights.size() > lights_before || scene_.spheres.size() > spheres_before)
        diag_.error(g.loc(), "a shapegroup may hold only meshes (no emitters and no spheres): instances of it would need "
                             "their own lights");
    scene_.lights.resize(lights_before);
    scene_.spheres.resize(spheres_before);
    scene_.shape_count = shapes_before;
    scene_.emitting_shape_count = emitting_before;
    MeshPrototype proto;
    proto.name = g.has("id") ? g.node.attribute("id").value() : "";
    proto.positions = std::move(scratch.positions);
    proto.normals = std::move(scratch.normals);
    proto.uvs = std::move(scratch.uvs);
    proto.indices = std::move(scratch.indices);
    proto.tri_material = std::move(scratch.tri_material);
    prototype_triangles_ += proto.triangle_count();
    const int32_t index = int32_t(scene_.prototypes.size());
    scene_.prototypes.push_back(std::move(proto));
    groups_[key] = index;
    over_triangle_limit(g.loc());
    return index;
}

void Importer::instance(PropertyList& ps, const Transform& to_world) {
    std::optional<Element> group;
    for (PropertyList::Object& o : ps.objects) {
        o.used = true;
        auto target = deref(o.el, {"shape"});
        if (!target) return;  // reported
        if (std::string(target->node.attribute("type").value()) != "shapegroup") {
            diag_.error(o.el.loc(), std::string("an instance must name a shapegroup, not a shape of type '") +
                                        target->node.attribute("type").value() + "'");
            return;
        }
        if (group) { diag_.error(o.el.loc(), "an instance names one shapegroup; this is a second"); return; }
        group = target;
    }
    ps.warn_unused("shape 'instance'");
    if (!group) { diag_.error(ps.plugin.loc(), "an instance needs a <ref id=\"...\"/> to a shapegroup"); return; }
    const int32_t proto = shape_group(*group);
    if (proto < 0) { diag_.error(ps.plugin.loc(), "the shapegroup contains an instance of itself"); return; }
    if (to_world.matrix().inverse() == std::nullopt) { diag_.error(ps.plugin.loc(), "an instance's to_world must be invertible"); return; }
    if (scene_.prototypes[size_t(proto)].triangle_count() == 0) return;
    scene_.instances.push_back({uint32_t(proto), to_world, -1, false});
    ++scene_.shape_count;
}

}  // namespace neumann::mitsuba
