// The body of the scene-file fuzz targets (JSON, pbrt-v4, Mitsuba 3): one input through a
// loader, resolving referenced files in the scratch folder.
#pragma once
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include "core/diagnostics.h"
#include "fuzz_scratch.h"
#include "scene_file/scene_file.h"

namespace neumann::fuzz {

/// One scene-loader input: text named `name`, loaded with `load` (load_scene_from_string or an
/// importer's twin) with a lowered triangle limit, so that one input stays fast. Traps when a
/// missing scene comes without an error or a scene with one.
template <class Load>
int fuzz_scene_text(Load load, const uint8_t* data, size_t size, const char* name) {
    Diagnostics diag;
    SceneLoadOptions options;
    options.max_triangles = 1 << 16;
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    auto scene = load(text, name, scratch_folder(), diag, options);
    if (!scene && !diag.has_errors()) __builtin_trap();  // no scene must mean an error was reported
    if (scene && diag.has_errors()) __builtin_trap();
    if (std::getenv("NEUMANN_FUZZ_VERBOSE")) diag.print(stderr);  // for triage
    return 0;
}

}  // namespace neumann::fuzz
