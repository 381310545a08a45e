// Image textures as materials use them: a bilinear lookup with repeat wrapping, and the slot of a
// material that refers to one with its uv transform.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include "core/image.h"
#include "math/vec.h"

namespace neumann {

/// An image texture sampled bilinearly with repeat wrapping; uv (0,0) is the bottom-left corner.
struct Texture {
    Image image;  // after compact(), only its width and height when the texels were packed
    std::string path;
    Spectrum lookup(Vec2f uv) const;
    /// Starts loading the texels lookup(uv) reads (their two rows), without waiting for them:
    /// issued as soon as a hit's uv is known, the misses of several textures overlap.
    void prefetch(Vec2f uv) const;
    /// The central differences of the luminance one texel wide, as a bump map takes them:
    /// (h(s + ds, t) - h(s - ds, t), h(s, t + dt) - h(s, t - dt)) with h the bilinear luminance
    /// and ds, dt half a texel. The four lookups share one 3x3 block of texels, so it is fetched
    /// once (nine texels instead of sixteen); equal to four lookup() calls up to rounding.
    Vec2f luminance_differences(Vec2f st) const;
    /// Stores an image of at most 256 distinct channel values (every 8-bit texture, whatever its
    /// decoding) as one byte per channel into a palette of those values: 4 bytes per texel instead
    /// of 12, the same lookups bit for bit. Lookups in large textures wait on memory (Sponza's
    /// textures took 40 % of its path-tracing time), so fewer bytes are fewer waits. Images with
    /// more distinct values (HDR, 16-bit) are left as they are.
    void compact();
    bool is_packed() const { return !packed.empty(); }

    std::vector<uint32_t> packed;  // per texel: palette indices of r | g << 8 | b << 16
    std::vector<float> palette;    // the distinct channel values, up to 256
};

/// A texture as one material slot uses it: which image, and the uv transform of MTL's -s/-o.
struct TextureRef {
    int index = -1;  // into the scene's textures, or -1
    Vec2f scale{1, 1}, offset{0, 0};
    TextureRef() = default;
    TextureRef(int i) : index(i) {}  // NOLINT(google-explicit-constructor): an index, identity transform
    bool present() const { return index >= 0; }
    Vec2f map(Vec2f uv) const { return {uv.x * scale.x + offset.x, uv.y * scale.y + offset.y}; }
};

}  // namespace neumann
