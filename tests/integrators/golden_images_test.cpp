// Path-traced images of the bundled scenes at fixed seeds, as stored hashes: restructuring the
// integrators must not change a single bit of them. A change that is meant to change images (a
// new sampler, a fixed bias) updates the hashes in the same commit and says why.
#include <cstdio>
#include <cstring>

#include "render_helpers.h"

using namespace neumann;
using namespace neumann::test;

namespace {

// FNV-1a over the float bits of every pixel, in order.
uint64_t image_hash(const Image& img) {
    uint64_t h = 1469598103934665603ull;
    for (const Spectrum& p : img.pixels)
        for (int c = 0; c < 3; ++c) {
            const float v = p[c];
            uint32_t bits;
            std::memcpy(&bits, &v, 4);
            for (int k = 0; k < 4; ++k) {
                h ^= (bits >> (8 * k)) & 0xffu;
                h *= 1099511628211ull;
            }
        }
    return h;
}

struct Golden {
    const char* scene;
    uint64_t hash;
};

}  // namespace

TEST(GoldenImages, PathTracedBundledScenesKeepTheirBits) {
    const Golden goldens[] = {
        {"cornell-box", 0xd49dc4c8512f16e0ull},
        {"cornell-spheres", 0xeab14603301d6d00ull},
        {"cornell-empty", 0xff78edce41015a85ull},
        {"furnace", 0x189a8d9821f178f8ull},
        {"teapot", 0x32aac282c0e202adull},
    };
    for (const Golden& g : goldens) {
        Diagnostics diag;
        auto scene = load_scene(std::string(NEU_SOURCE_DIR) + "/scenes/" + g.scene + ".json", diag);
        ASSERT_TRUE(scene) << diag.to_string();
        CameraDesc d = scene.scene->camera.desc();
        d.width = 40;
        d.height = 30;
        scene.scene->camera = Camera(d);
        const RenderResult r = render(scene, "path", 4, 7, 6);
        const uint64_t h = image_hash(r.image);
        EXPECT_EQ(h, g.hash) << g.scene << ": path-traced image changed; its hash is now 0x" << std::hex << h;
        double sum = 0;
        for (const Spectrum& p : r.image.pixels) sum += p.average();
        EXPECT_GT(sum, 0) << g.scene;
    }
}
