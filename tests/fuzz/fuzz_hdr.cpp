// Radiance RGBE (.hdr) bytes, flat and run-length encoded, through the image reader.
#include "fuzz_image.h"
#include "fuzz_target.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    neumann::fuzz::decode_and_check(data, size, "hdr", false);
    return 0;
}
