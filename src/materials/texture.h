// Image textures as materials use them: a bilinear lookup with repeat wrapping, and the slot of a
// material that refers to one with its uv transform.
#pragma once
#include <string>
#include "core/image.h"
#include "math/vec.h"

namespace neumann {

/// An image texture sampled bilinearly with repeat wrapping; uv (0,0) is the bottom-left corner.
struct Texture {
    Image image;
    std::string path;
    Spectrum lookup(Vec2f uv) const;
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
