// Instanced geometry: a mesh kept once in its own object space (a prototype) and placed any number
// of times by instances, each with its object-to-world transform and optionally a material of its
// own. Scene::finalize builds one structure per prototype and a top-level one over the instances
// (accel/instance_bvh.h), so memory grows with the prototypes' triangles, not with the placements.
#pragma once
#include <string>
#include <vector>
#include "math/transform.h"

namespace neumann {

struct MeshPrototype {
    std::string name;
    std::vector<Vec3f> positions;       // object space
    std::vector<Vec3f> normals;         // per vertex, unit length in object space; empty or zero where none
    std::vector<Vec2f> uvs;             // per vertex; empty where none
    std::vector<uint32_t> indices;      // 3 per triangle
    std::vector<uint32_t> tri_material; // per triangle index into Scene::materials
    size_t triangle_count() const { return indices.size() / 3; }
};

struct MeshInstance {
    uint32_t prototype = 0;   // index into Scene::prototypes
    Transform object_to_world;
    int32_t material = -1;    // >= 0: replaces every triangle's material
    // The geometric normal is the cross product of the world-space corners, which a mirroring
    // transform reverses; true reverses it back (pbrt: orientation follows the transformed
    // normal, so its flattening swaps the winding of mirrored copies).
    bool flip_winding = false;
};

}  // namespace neumann
