// pbrt-v4 shapes as neumann geometry: trianglemesh, plymesh, bilinearmesh (two triangles per
// patch), disk (a fan of triangles) and sphere (analytic). Triangles are wound so that their
// geometric normal is pbrt's: towards the shading normals when the mesh has them, otherwise
// flipped by ReverseOrientation and by transforms that swap handedness.
#include <cmath>

#include "geometry/uv_sphere.h"
#include "scene/loaders/ply_loader.h"
#include "scene_file/pbrt/importer.h"

namespace neumann::pbrt {

namespace {

TriangleMesh disk_mesh(float radius, float height, int segments) {
    TriangleMesh m;
    m.positions.push_back({0, 0, height});
    m.normals.push_back({0, 0, 1});
    m.uvs.push_back({0.5f, 0.5f});
    for (int i = 0; i < segments; ++i) {
        const float phi = two_pi * float(i) / float(segments);
        m.positions.push_back({radius * std::cos(phi), radius * std::sin(phi), height});
        m.normals.push_back({0, 0, 1});
        m.uvs.push_back({0.5f + 0.5f * std::cos(phi), 0.5f + 0.5f * std::sin(phi)});
    }
    for (int i = 0; i < segments; ++i) m.indices.insert(m.indices.end(), {0u, uint32_t(1 + i), uint32_t(1 + (i + 1) % segments)});
    return m;
}

/// Checks that every index is a vertex; false after an error naming the first bad one.
bool check_indices(const std::vector<int>& indices, size_t vertex_count, const SourceLoc& at, Diagnostics& diag) {
    for (size_t i = 0; i < indices.size(); ++i)
        if (indices[i] < 0 || size_t(indices[i]) >= vertex_count) {
            diag.error(at, "index " + std::to_string(indices[i]) + " (entry " + std::to_string(i) + ") is not a vertex; the mesh has " +
                               std::to_string(vertex_count));
            return false;
        }
    return true;
}

}  // namespace

bool over_triangle_limit(const Scene& scene, size_t max_triangles, bool& reported, const SourceLoc& at,
                         Diagnostics& diag) {
    if (scene.triangle_count() <= max_triangles && scene.positions.size() <= max_triangles * 3) return false;
    if (!reported)
        diag.error(at, "the scene has " + std::to_string(scene.triangle_count()) + " triangles after this shape, more than the limit of " +
                           std::to_string(max_triangles));
    reported = true;
    return true;
}

bool Importer::over_triangle_limit(const SourceLoc& at) {
    if (scene_.triangle_count() + prototype_triangles_ > max_triangles_ && !over_limit_) {
        diag_.error(at, "the scene has " + std::to_string(scene_.triangle_count() + prototype_triangles_) +
                            " triangles after this shape, more than the limit of " + std::to_string(max_triangles_));
        over_limit_ = true;
    }
    return over_limit_ || pbrt::over_triangle_limit(scene_, max_triangles_, over_limit_, at, diag_);
}

void Importer::place_shape(const ShapeRecord& s, const Transform& xf, const AreaLightDesc* light) {
    pbrt::place_shape(scene_, s, xf, light, diag_);
}

void place_shape(Scene& scene, const ShapeRecord& s, const Transform& xf, const AreaLightDesc* light, Diagnostics& diag) {
    const bool flip = s.reverse_orientation != xf.swaps_handedness();
    if (s.is_sphere) {
        const Vec3f sx = xf.vector({1, 0, 0}), sy = xf.vector({0, 1, 0}), sz = xf.vector({0, 0, 1});
        const float lx = length(sx), ly = length(sy), lz = length(sz);
        const bool uniform = std::abs(lx - ly) <= 1e-4f * lx && std::abs(lx - lz) <= 1e-4f * lx &&
                             std::abs(dot(sx, sy)) <= 1e-4f * lx * ly && std::abs(dot(sx, sz)) <= 1e-4f * lx * lz &&
                             std::abs(dot(sy, sz)) <= 1e-4f * ly * lz;
        if (uniform && !(light && s.reverse_orientation)) {
            Sphere sp{xf.point({0, 0, 0}), s.radius * lx, s.material, -1};
            if (light) {
                Spectrum L = light->L;
                if (light->power > 0) L = L * (light->power / ((light->two_sided ? 2 : 1) * 4 * pi * sqr(sp.radius) * pi));
                scene.lights.push_back(SphereLight{sp.center, sp.radius, L, uint32_t(scene.spheres.size()), light->two_sided});
                sp.light = int32_t(scene.lights.size() - 1);
            }
            scene.spheres.push_back(sp);
            return;
        }
        // A sphere under a shear or non-uniform scale (or emitting inwards) becomes triangles.
        diag.warning(s.loc, uniform ? "an emitting sphere with ReverseOrientation is tessellated into triangles"
                                     : "a sphere under a non-uniform scale or shear is tessellated into triangles");
        ShapeRecord mesh = s;
        mesh.is_sphere = false;
        const float r = s.radius;
        mesh.mesh = make_uv_sphere(64, 128, [r](float, float) { return r; });
        for (const Vec3f& p : mesh.mesh.positions) mesh.mesh.normals.push_back(p / r);  // smooth shading
        if (s.reverse_orientation)
            for (Vec3f& n : mesh.mesh.normals) n = -n;  // pbrt's normal then points inwards
        place_shape(scene, mesh, xf, light, diag);
        return;
    }
    const TriangleMesh& m = s.mesh;
    const uint32_t base = uint32_t(scene.positions.size());
    const bool has_normals = m.normals.size() == m.positions.size();
    for (size_t i = 0; i < m.positions.size(); ++i) {
        scene.positions.push_back(xf.point(m.positions[i]));
        Vec3f n(0.0f);
        if (has_normals) {
            n = xf.normal(m.normals[i]);
            const float l = length(n);
            n = l > 0 && std::isfinite(l) ? n / l : Vec3f(0.0f);
        }
        scene.normals.push_back(n);
        scene.uvs.push_back(i < m.uvs.size() ? m.uvs[i] : Vec2f(0, 0));
    }
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        uint32_t i0 = base + m.indices[3 * t], i1 = base + m.indices[3 * t + 1], i2 = base + m.indices[3 * t + 2];
        const Vec3f &p0 = scene.positions[i0], &p1 = scene.positions[i1], &p2 = scene.positions[i2];
        const Vec3f ng = cross(p1 - p0, p2 - p0);
        const bool swap = has_normals ? dot(ng, scene.normals[i0] + scene.normals[i1] + scene.normals[i2]) < 0 : flip;
        if (swap) std::swap(i1, i2);
        const uint32_t prim = uint32_t(scene.tri_material.size());
        scene.indices.insert(scene.indices.end(), {i0, i1, i2});
        scene.tri_material.push_back(s.material);
        int32_t light_index = -1;
        const float area = 0.5f * length(ng);
        if (light && area > 0) {
            // pbrt-v4 makes one light per triangle, so 'power' is what each triangle emits.
            Spectrum L = light->L;
            if (light->power > 0) L = L * (light->power / ((light->two_sided ? 2 : 1) * area * pi));
            scene.lights.push_back(make_triangle_light(scene.positions[i0], scene.positions[i1], scene.positions[i2], L,
                                                        light->two_sided, prim));
            light_index = int32_t(scene.lights.size() - 1);
        }
        scene.tri_light.push_back(light_index);
    }
}

void Importer::shape(const std::string& type, ParamSet& ps, const SourceLoc& at) {
    ShapeRecord s;
    s.loc = at;
    s.to_world = gs_.ctm;
    s.reverse_orientation = gs_.reverse_orientation;
    s.material = gs_.material;
    const std::string what = "shape \"" + type + "\"";
    if (type == "trianglemesh" || type == "bilinearmesh") {
        const bool bilinear = type == "bilinearmesh";
        const size_t per_face = bilinear ? 4 : 3;
        std::vector<Vec3f> P = ps.get_vec3s("P", "point3", diag_);
        if (P.empty()) { diag_.error(at, what + " needs \"point3 P\""); return; }
        std::vector<int> indices = ps.get_ints("indices", diag_);
        const Param* ip = ps.peek("indices");
        if (indices.empty()) {
            if (P.size() != per_face) { diag_.error(at, what + " needs \"integer indices\" (it has " + std::to_string(P.size()) + " vertices)"); return; }
            for (size_t i = 0; i < per_face; ++i) indices.push_back(int(i));
        }
        if (indices.size() % per_face != 0) {
            diag_.error(ip->loc, "'indices' of a " + type + " needs a multiple of " + std::to_string(per_face) + " entries, got " +
                                     std::to_string(indices.size()));
            return;
        }
        if (!check_indices(indices, P.size(), ip ? ip->loc : at, diag_)) return;
        std::vector<Vec3f> N = ps.get_vec3s("N", "normal3", diag_);
        std::vector<Vec2f> uv = ps.get_vec2s("uv", diag_);
        if (uv.empty()) uv = ps.get_vec2s("st", diag_);
        if (!N.empty() && N.size() != P.size()) { diag_.error(ps.peek("N")->loc, "'N' needs one normal per vertex (" + std::to_string(P.size()) + "), got " + std::to_string(N.size())); return; }
        if (!uv.empty() && uv.size() != P.size()) { diag_.error((ps.peek("uv") ? ps.peek("uv") : ps.peek("st"))->loc, "'uv' needs one pair per vertex (" + std::to_string(P.size()) + "), got " + std::to_string(uv.size())); return; }
        s.mesh.positions = std::move(P);
        s.mesh.normals = std::move(N);
        s.mesh.uvs = std::move(uv);
        if (bilinear) {
            // Patch vertices p00, p10, p01, p11: pbrt's normal is (p10 - p00) x (p01 - p00), which
            // the triangles (p00, p10, p11) and (p00, p11, p01) share.
            bool warned = false;
            for (size_t q = 0; q < indices.size(); q += 4) {
                const uint32_t a = uint32_t(indices[q]), b = uint32_t(indices[q + 1]), c = uint32_t(indices[q + 2]), d = uint32_t(indices[q + 3]);
                s.mesh.indices.insert(s.mesh.indices.end(), {a, b, d, a, d, c});
                const Vec3f* p = s.mesh.positions.data();
                const Vec3f n = cross(p[b] - p[a], p[c] - p[a]);
                const float off = std::abs(dot(p[d] - p[a], n)) / std::max(length(n), 1e-30f);
                if (!warned && off > 1e-4f * std::max({length(p[b] - p[a]), length(p[c] - p[a]), 1e-30f})) {
                    diag_.warning(at, "a bilinear patch that is not planar is rendered as two flat triangles");
                    warned = true;
                }
            }
        } else {
            s.mesh.indices.assign(indices.begin(), indices.end());
        }
        for (const char* k : {"S", "faceIndices"}) ps.find(k);  // tangents and face ids: nothing we shade with
    } else if (type == "plymesh") {
        const std::string file = ps.get_string("filename", "", diag_);
        if (file.empty()) { diag_.error(at, what + " needs \"string filename\""); return; }
        Diagnostics local;
        auto mesh = load_ply(resolve(file), local);
        if (!mesh) {
            std::string why = "unreadable";
            if (!local.entries().empty()) {
                const auto& e = local.entries().front();
                why = e.message + (e.loc.line ? " (at " + e.loc.to_string() + ")" : "");
            }
            diag_.error(ps.peek("filename")->loc, "cannot load '" + resolve(file) + "': " + why);
            return;
        }
        s.mesh = std::move(*mesh);
        if (const Param* p = ps.find("displacement")) diag_.warning(p->loc, "plymesh displacement is not supported; it is ignored");
        ps.find("edgelength");
    } else if (type == "sphere") {
        s.is_sphere = true;
        s.radius = ps.get_float("radius", 1, diag_);
        if (!(s.radius > 0)) { diag_.error(ps.peek("radius")->loc, "a sphere's 'radius' must be positive, got " + fmt(s.radius)); return; }
        const float zmin = ps.get_float("zmin", -s.radius, diag_), zmax = ps.get_float("zmax", s.radius, diag_);
        const float phimax = ps.get_float("phimax", 360, diag_);
        if (zmin > -s.radius || zmax < s.radius || phimax < 360)
            diag_.warning(at, "partial spheres (zmin, zmax, phimax) are not supported; the whole sphere is rendered");
    } else if (type == "disk") {
        const float radius = ps.get_float("radius", 1, diag_), height = ps.get_float("height", 0, diag_);
        if (!(radius > 0)) { diag_.error(ps.peek("radius")->loc, "a disk's 'radius' must be positive, got " + fmt(radius)); return; }
        if (ps.get_float("innerradius", 0, diag_) != 0 || ps.get_float("phimax", 360, diag_) < 360)
            diag_.warning(at, "disk 'innerradius' and 'phimax' are not supported; the whole disk is rendered");
        // 256 segments: the polygon's area is 0.01 % short of the disk's.
        s.mesh = disk_mesh(radius, height, 256);
    } else if (type == "loopsubdiv") {
        std::vector<Vec3f> P = ps.get_vec3s("P", "point3", diag_);
        std::vector<int> indices = ps.get_ints("indices", diag_);
        ps.find("levels");
        if (P.empty() || indices.size() % 3 != 0 || !check_indices(indices, P.size(), at, diag_)) {
            diag_.error(at, what + " needs \"point3 P\" and triangle \"integer indices\"");
            return;
        }
        diag_.warning(at, "loop subdivision surfaces are not supported; the control mesh is rendered unsubdivided");
        s.mesh.positions = std::move(P);
        s.mesh.indices.assign(indices.begin(), indices.end());
    } else if (type == "cylinder" || type == "curve" || type == "cone" || type == "paraboloid" || type == "hyperboloid") {
        for (Param& p : ps.params) p.used = true;
        diag_.warning(at, what + " is not supported; it is skipped");
        return;
    } else {
        const std::vector<std::string> known = {"trianglemesh", "plymesh", "bilinearmesh", "sphere", "disk", "loopsubdiv",
                                                "cylinder", "curve"};
        std::string msg = "unknown shape type \"" + type + "\"";
        const std::string near = closest_match(type, known);
        if (!near.empty()) msg += "; did you mean \"" + near + "\"?";
        diag_.error(at, msg);
        return;
    }
    // A constant alpha of 0 hides the shape; pbrt's stochastic partial alpha has no counterpart.
    if (const Param* p = ps.peek("alpha")) {
        if (p->type == "float") {
            const float alpha = ps.get_float("alpha", 1, diag_);
            if (alpha <= 0) { ps.warn_unused(what, diag_); return; }
            if (alpha < 1) diag_.warning(p->loc, "a partial 'alpha' (" + fmt(alpha) + ") is not supported; the shape is opaque");
        } else {
            ps.find("alpha");
            diag_.warning(p->loc, "a textured 'alpha' is not supported; the shape is opaque");
        }
    }
    ps.warn_unused(what, diag_);
    if (gs_.interface_material) return;  // it only bounds a medium, which neumann does not render
    ++scene_.shape_count;
    if (!current_object_.empty()) {
        if (gs_.area_light.present) diag_.warning(at, "area lights inside ObjectBegin are not supported (as in pbrt-v4); the shape does not emit");
        objects_[current_object_].shapes.push_back(std::move(s));
        return;
    }
    const size_t lights_before = scene_.lights.size();
    place_shape(s, s.to_world, gs_.area_light.present ? &gs_.area_light : nullptr);
    if (scene_.lights.size() > lights_before) ++scene_.emitting_shape_count;
    over_triangle_limit(at);
}

}  // namespace neumann::pbrt
