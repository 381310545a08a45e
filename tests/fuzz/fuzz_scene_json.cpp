// A scene file in memory through the whole scene loader: JSON parser, validation, referenced
// meshes and images (resolved in the scratch folder), procedural shapes, lights and the
// accelerator build. The triangle limit is lowered so that one input stays fast.
#include "fuzz_scene.h"
#include "fuzz_target.h"
#include "scene_file/scene_file.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    neumann::fuzz::scratch_folder();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    return neumann::fuzz::fuzz_scene_text(neumann::load_scene_from_string, data, size, "fuzz.json");
}
