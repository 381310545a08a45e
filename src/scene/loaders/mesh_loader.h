// One entry point for triangle-mesh files, picking the reader by file extension.
#pragma once
#include <optional>
#include <string>
#include "core/diagnostics.h"
#include "geometry/mesh.h"

namespace neumann {

/// Loads .obj or .ply (extension compared case-insensitively). OBJ materials are reduced to
/// mesh.material_names / face_material; use load_obj for the MTL contents.
std::optional<TriangleMesh> load_mesh(const std::string& path, Diagnostics& diag);

}  // namespace neumann
