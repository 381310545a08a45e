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
        {"cornell-box", 0x1445d7c3d8dd1a67ull},
        {"cornell-spheres", 0xbb8917449ff56347ull},
        {"cornell-empty", 0x713bbd89cf287532ull},
        {"furnace", 0x7082d4e7fee9de64ull},
        {"teapot", 0xd7403695c9fa9b7eull},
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
