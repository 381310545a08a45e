// A pbrt-v4 scene file in memory through the whole importer: tokenizer, parameter lists,
// directives, Include and meshes and images (resolved in the scratch folder), lights and the
// accelerator build. The triangle limit is lowered so that one input stays fast.
#include "fuzz_scene.h"
#include "fuzz_target.h"
#include "scene_file/pbrt/pbrt_scene.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    neumann::fuzz::scratch_folder();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    return neumann::fuzz::fuzz_scene_text(neumann::load_pbrt_scene_from_string, data, size, "fuzz.pbrt");
}
