// Mesh file dispatch by extension.
#include "scene/loaders/mesh_loader.h"

#include <cctype>
#include "scene/loaders/obj_loader.h"
#include "scene/loaders/ply_loader.h"

namespace neumann {

std::optional<TriangleMesh> load_mesh(const std::string& path, Diagnostics& diag) {
    const size_t dot = path.find_last_of('.');
    const size_t slash = path.find_last_of('/');
    std::string ext;
    if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) ext = path.substr(dot + 1);
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext == "obj") {
        auto r = load_obj(path, diag);
        if (!r) return std::nullopt;
        return std::move(r->mesh);
    }
    if (ext == "ply") return load_ply(path, diag);
    diag.error(SourceLoc{path, 0, 0, {}},
               ext.empty() ? std::string("mesh file has no extension (supported: .obj, .ply)")
                           : "unsupported mesh format '." + ext + "' (supported: .obj, .ply)");
    return std::nullopt;
}

}  // namespace neumann
