// Triangle meshes as flat arrays, the form loaders produce and the accelerators consume.
#pragma once
#include <string>
#include <vector>
#include "math/bounds.h"

namespace neumann {

struct TriangleMesh {
    std::vector<Vec3f> positions;
    std::vector<Vec3f> normals;      // per vertex, empty or positions.size()
    std::vector<Vec2f> uvs;          // per vertex, empty or positions.size()
    std::vector<uint32_t> indices;   // 3 per triangle, into positions/normals/uvs
    std::vector<uint32_t> face_material;  // per triangle index into material_names, or empty
    std::vector<std::string> material_names;  // from usemtl (OBJ); empty for PLY

    size_t triangle_count() const { return indices.size() / 3; }
    Bounds3f bounds() const {
        Bounds3f b;
        for (const auto& p : positions) b.extend(p);
        return b;
    }
};

}  // namespace neumann
