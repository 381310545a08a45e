// Meshes: each primitive's POSITION, NORMAL and TEXCOORD_0 and its indices (or none: the
// vertices in order), as triangles (strips and fans unrolled; points and lines skipped with a
// warning), placed with the node's transform and its material's emission. glTF's uv origin is
// the image's top-left, ours its bottom-left, so v is flipped on the way in.
#include "scene_file/gltf/importer.h"

namespace neumann::gltf {

void Importer::mesh(int mesh_index, int node_index, const Transform& to_world) {
    const tinygltf::Mesh& m = model_.meshes[size_t(mesh_index)];
    if (model_.nodes[size_t(node_index)].skin >= 0)
        diag_.warning(at({"nodes", node_index, "skin"}), "node " + std::to_string(node_index) + ": the skin is not applied (bind pose)");
    for (size_t p = 0; p < m.primitives.size(); ++p) {
        if (diag_.error_count() >= Diagnostics::max_errors || over_limit_) return;
        primitive(mesh_index, int(p), to_world);
    }
}

void Importer::primitive(int mesh_index, int prim_index, const Transform& to_world) {
    const tinygltf::Primitive& p = model_.meshes[size_t(mesh_index)].primitives[size_t(prim_index)];
    const std::string what = "meshes[" + std::to_string(mesh_index) + "].primitives[" + std::to_string(prim_index) + "]";
    const int mode = p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
        static const char* names[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
        const std::string name = mode >= 0 && mode <= 3 ? names[mode] : "unknown mode " + std::to_string(mode);
        diag_.warning(at({"meshes", mesh_index, "primitives", prim_index, "mode"}),
                      what + ": mode " + name + " is not a surface; the primitive is skipped");
        return;
    }
    if (!p.targets.empty())
        diag_.warning(at({"meshes", mesh_index, "primitives", prim_index, "targets"}),
                      what + ": morph targets are not supported; the base shape is rendered");
    auto pos = p.attributes.find("POSITION");
    if (pos == p.attributes.end()) {
        diag_.error(at({"meshes", mesh_index, "primitives", prim_index, "attributes"}), what + " has no POSITION attribute");
        return;
    }
    pbrt::ShapeRecord s;
    s.loc = at({"meshes", mesh_index, "primitives", prim_index});
    std::vector<float> f;
    if (!read_floats(pos->second, 3, false, f, {"meshes", mesh_index, "primitives", prim_index, "attributes", "POSITION"}, "POSITION"))
        return;
    const size_t n = f.size() / 3;
    for (size_t i = 0; i < n; ++i) s.mesh.positions.emplace_back(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
    for (const auto& [name, acc] : p.attributes) {
        const std::initializer_list<Key> where = {"meshes", mesh_index, "primitives", prim_index, "attributes", name.c_str()};
        if (name == "NORMAL" || name == "TEXCOORD_0") {
            const bool uv = name == "TEXCOORD_0";
            if (!read_floats(acc, uv ? 2 : 3, uv, f, where, name.c_str())) return;
            if (f.size() != n * (uv ? 2 : 3)) {
                diag_.error(at(where), what + ": " + name + " has " + std::to_string(f.size() / (uv ? 2 : 3)) + " elements, POSITION " +
                                           std::to_string(n));
                return;
            }
            for (size_t i = 0; i < n; ++i) {
                if (uv) s.mesh.uvs.emplace_back(f[2 * i], 1 - f[2 * i + 1]);
                else s.mesh.normals.emplace_back(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
            }
        }
        // TANGENT, COLOR_0, JOINTS_0, WEIGHTS_0, TEXCOORD_1...: no material here reads them.
    }
    std::vector<uint32_t> idx;
    if (p.indices >= 0) {
        if (!read_indices(p.indices, idx, {"meshes", mesh_index, "primitives", prim_index, "indices"})) return;
        for (size_t i = 0; i < idx.size(); ++i)
            if (idx[i] >= n) {
                diag_.error(at({"meshes", mesh_index, "primitives", prim_index, "indices"}),
                            what + ": index " + std::to_string(idx[i]) + " (element " + std::to_string(i) + " of accessor " +
                                std::to_string(p.indices) + ") is out of range; there are " + std::to_string(n) + " vertices");
                return;
            }
    } else {
        idx.resize(n);
        for (size_t i = 0; i < n; ++i) idx[i] = uint32_t(i);
    }
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        s.mesh.indices.assign(idx.begin(), idx.end() - std::ptrdiff_t(idx.size() % 3));
    } else {
        for (size_t i = 2; i < idx.size(); ++i) {
            if (mode == TINYGLTF_MODE_TRIANGLE_FAN) s.mesh.indices.insert(s.mesh.indices.end(), {idx[0], idx[i - 1], idx[i]});
            else if (i % 2 == 0) s.mesh.indices.insert(s.mesh.indices.end(), {idx[i - 2], idx[i - 1], idx[i]});
            else s.mesh.indices.insert(s.mesh.indices.end(), {idx[i - 1], idx[i - 2], idx[i]});  // keep the winding
        }
    }
    if (mode == TINYGLTF_MODE_TRIANGLES && idx.size() % 3 != 0)
        diag_.warning(at({"meshes", mesh_index, "primitives", prim_index}),
                      what + ": " + std::to_string(idx.size()) + " indices are not a whole number of triangles; the last " +
                          std::to_string(idx.size() % 3) + " are ignored");
    if (p.material >= int(model_.materials.size())) {
        diag_.error(at({"meshes", mesh_index, "primitives", prim_index, "material"}),
                    what + ": material " + std::to_string(p.material) + " does not exist");
        return;
    }
    const MadeMaterial& mat = material(p.material);
    s.material = mat.index;
    s.to_world = to_world;
    const size_t lights_before = scene_.lights.size();
    pbrt::place_shape(scene_, s, to_world, mat.emission.present ? &mat.emission : nullptr, diag_);
    if (scene_.lights.size() > lights_before) ++scene_.emitting_shape_count;
    pbrt::over_triangle_limit(scene_, max_triangles_, over_limit_, s.loc, diag_);
}

}  // namespace neumann::gltf
