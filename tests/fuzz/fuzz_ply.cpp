// PLY bytes (ASCII, binary little and big endian) through the PLY loader.
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include "fuzz_target.h"
#include "scene/loaders/ply_loader.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    neumann::Diagnostics diag;
    auto m = neumann::load_ply_from_memory(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.ply", diag);
    if (m) {
        for (uint32_t i : m->indices)
            if (i >= m->positions.size()) __builtin_trap();
        if (!m->normals.empty() && m->normals.size() != m->positions.size()) __builtin_trap();
    }
    if (std::getenv("NEUMANN_FUZZ_VERBOSE")) diag.print(stderr);  // for triage
    return 0;
}
