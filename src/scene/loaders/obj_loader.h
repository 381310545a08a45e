// Wavefront OBJ meshes and their MTL material libraries (the subset renderers use: v/vt/vn/f,
// usemtl, mtllib; Kd/Ks/Ke/Ns/Ni/d/Tr/illum and the maps map_Kd/map_Ks/map_Ns/map_d/bump/norm).
// Polygons are fan-triangulated.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>
#include "core/diagnostics.h"
#include "geometry/mesh.h"
#include "math/spectrum.h"

namespace neumann {

/// One map_ statement: the file and the options this renderer applies.
struct ObjTexture {
    std::string file;                // resolved against the OBJ file's folder; empty if none
    Vec2f offset{0, 0}, scale{1, 1};  // -o and -s (u, v; the w component is ignored): uv * scale + offset
    float bump_multiplier = 1;       // -bm (bump maps only)
    SourceLoc loc;                   // the statement
    bool empty() const { return file.empty(); }
};

struct ObjMaterial {
    std::string name;
    Spectrum kd{0.5f}, ks{0.f}, ke{0.f};
    float ns = 0, ni = 1.5f;
    float d = 1;  // dissolve (opacity); from 'Tr' as 1 - Tr when the material has no 'd'
    int illum = 2;
    ObjTexture map_kd;    // diffuse colour (sRGB)
    ObjTexture map_ks;    // specular colour (sRGB), multiplies Ks
    ObjTexture map_ns;    // specular exponent (raw), multiplies Ns
    ObjTexture map_d;     // opacity (raw): the alpha channel, or the luminance without one
    ObjTexture bump;      // height map (raw luminance): 'bump' or 'map_Bump', scaled by -bm
    ObjTexture normal;    // tangent-space normal map (raw): 'norm' or 'map_Kn'
    SourceLoc loc;        // the newmtl line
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
/// Statements and map options the renderer cannot honour are warned about once per file
/// (ambient Ka/map_Ka, white Tf and no-op options are ignored silently). Returns false (after reporting) when the text has errors; materials parsed so far are kept.
bool parse_mtl(std::string_view text, const std::string& name, const std::string& texture_dir,
               std::vector<ObjMaterial>& materials, Diagnostics& diag);

}  // namespace neumann
