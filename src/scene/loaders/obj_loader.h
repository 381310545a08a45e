// Wavefront OBJ meshes and their MTL material libraries (the subset renderers use: v/vt/vn/f,
// usemtl, mtllib; Kd/Ks/Ke/Ns/Ni/illum/map_Kd). Polygons are fan-triangulated.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>
#include "core/diagnostics.h"
#include "geometry/mesh.h"
#include "math/spectrum.h"

namespace neumann {

struct ObjMaterial {
    std::string name;
    Spectrum kd{0.5f}, ks{0.f}, ke{0.f};
    float ns = 0, ni = 1.5f;
    int illum = 2;
    std::string map_kd;  // resolved against the OBJ file's folder; empty if none
    SourceLoc loc;       // the newmtl line
};

/// mesh.material_names[i] names an entry of materials (looked up by name; a name used by
/// usemtl but defined in no library has no entry, and a warning was issued). Faces before the
/// first usemtl get the name "" when other faces do have one; face_material stays empty when
/// the file has no usemtl at all.
struct ObjLoadResult {
    TriangleMesh mesh;
    std::vector<ObjMaterial> materials;
};

/// Loads an OBJ file. Vertices are re-indexed so positions/normals/uvs are per-vertex arrays:
/// one output vertex per distinct (v, vt, vn) tuple, or the file's v list unchanged when no face
/// uses vt or vn. Triangle i is the i-th triangle of the fan triangulation in face order.
/// Errors (with file:line:col) make the result nullopt; a missing mtllib is only a warning.
std::optional<ObjLoadResult> load_obj(const std::string& path, Diagnostics& diag);

/// Same, from text in memory; name labels the messages and base_dir resolves mtllib/map_Kd.
std::optional<ObjLoadResult> load_obj_from_string(std::string_view text, const std::string& name,
                                                  Diagnostics& diag, const std::string& base_dir = "");

/// Parses MTL text into materials; texture names are resolved against texture_dir.
/// Returns false (after reporting) when the text has errors; materials parsed so far are kept.
bool parse_mtl(std::string_view text, const std::string& name, const std::string& texture_dir,
               std::vector<ObjMaterial>& materials, Diagnostics& diag);

}  // namespace neumann
