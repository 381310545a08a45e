// Stanford PLY triangle meshes: ascii, binary_little_endian and binary_big_endian; vertex
// positions with optional normals and uvs, polygon faces fan-triangulated, other data skipped.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include "core/diagnostics.h"
#include "geometry/mesh.h"

namespace neumann {

/// Loads a PLY file. Errors name the header line, the ascii data line, or the byte offset of a
/// binary record; the result is nullopt after any error.
std::optional<TriangleMesh> load_ply(const std::string& path, Diagnostics& diag);

/// Same, from the file's bytes in memory; name labels the messages.
std::optional<TriangleMesh> load_ply_from_memory(std::string_view bytes, const std::string& name, Diagnostics& diag);

}  // namespace neumann
