// OBJ text (with its MTL libraries resolved in an empty scratch folder) through the OBJ loader.
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include "fuzz_scratch.h"
#include "fuzz_target.h"
#include "scene/loaders/obj_loader.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    neumann::fuzz::scratch_folder();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    neumann::Diagnostics diag;
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    auto r = neumann::load_obj_from_string(text, "fuzz.obj", diag, neumann::fuzz::scratch_folder());
    // A loaded mesh must be self-consistent: every index in range.
    if (r) {
        for (uint32_t i : r->mesh.indices)
            if (i >= r->mesh.positions.size()) __builtin_trap();
    }
    if (std::getenv("NEUMANN_FUZZ_VERBOSE")) diag.print(stderr);  // for triage
    return 0;
}
