// A Mitsuba 3 scene file in memory through the whole importer: XML, properties and $defaults,
// includes and refs, meshes and images (resolved in the scratch folder), lights and the
// accelerator build. The triangle limit is lowered so that one input stays fast.
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include "fuzz_scratch.h"
#include "fuzz_target.h"
#include "scene_file/mitsuba/mitsuba_scene.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    neumann::fuzz::scratch_folder();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    neumann::Diagnostics diag;
    neumann::SceneLoadOptions options;
    options.max_triangles = 1 << 16;
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    auto scene = neumann::load_mitsuba_scene_from_string(text, "fuzz.xml", neumann::fuzz::scratch_folder(), diag, options);
    if (!scene && !diag.has_errors()) __builtin_trap();  // no scene must mean an error was reported
    if (scene && diag.has_errors()) __builtin_trap();
    if (std::getenv("NEUMANN_FUZZ_VERBOSE")) diag.print(stderr);  // for triage
    return 0;
}
