// A glTF 2.0 file in memory (.gltf text or .glb bytes) through the whole importer: our JSON
// reader, tinygltf, accessors with their bounds, materials, lights, cameras and the accelerator
// build. The triangle limit is lowered so that one input stays fast.
#include "fuzz_scene.h"
#include "fuzz_target.h"
#include "scene_file/gltf/gltf_scene.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    neumann::fuzz::scratch_folder();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    return neumann::fuzz::fuzz_scene_text(neumann::load_gltf_scene_from_memory, data, size, "fuzz.gltf");
}
