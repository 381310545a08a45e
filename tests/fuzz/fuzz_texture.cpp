// The texture path: the first byte picks the format a texture file may have (PNG, JPEG, BMP,
// TGA through stb_image; OpenEXR) and whether 8-bit values are sRGB-decoded; the rest is the
// file. A decoded image is then looked up as a Texture at a few uv, wrapping included.
#include "fuzz_image.h"
#include "fuzz_target.h"
#include "scene/scene.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    static constexpr std::string_view formats[] = {"png", "jpg", "bmp", "tga", "exr"};
    const std::string_view ext = formats[(data[0] & 0x7f) % 5];
    const bool srgb = (data[0] & 0x80) != 0;
    if (auto img = neumann::fuzz::decode_and_check(data + 1, size - 1, ext, srgb)) {
        neumann::Texture t{std::move(*img), "fuzz." + std::string(ext)};
        volatile float sink = 0;
        for (float u : {0.0f, 0.5f, 0.999f, -3.25f, 7.5f})
            for (float v : {0.0f, 0.5f, 1.0f, -0.1f})
                sink = sink + t.lookup({u, v}).r;
    }
    return 0;
}
