// A Mitsuba 3 scene file in memory through the whole importer: XML, properties and $defaults,
// includes and refs, meshes and images (resolved in the scratch folder), lights and the
// accelerator build. The triangle limit is lowered so that one input stays fast.
#include "fuzz_scene.h"
#include "fuzz_target.h"
#include "scene_file/mitsuba/mitsuba_scene.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    neumann::fuzz::scratch_folder();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    return neumann::fuzz::fuzz_scene_text(neumann::load_mitsuba_scene_from_string, data, size, "fuzz.xml");
}
