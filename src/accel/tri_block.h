// Leaf triangles stored a second time, in the order traversal reads them, as SoA blocks of eight
// so one AVX2 pass runs the watertight test (Woop et al. 2013) on a whole block. Unused lanes hold
// NaN vertices, which fail every ordered comparison and so never hit.
#pragma once
#include <vector>
#include "accel/build_input.h"
#include "geometry/hit.h"

namespace neumann::detail {

inline constexpr int k_block_width = 8;

struct alignas(32) TriBlock8 {
    float p[3][3][k_block_width];       // [vertex][axis][lane]
    uint32_t prim[k_block_width];       // input triangle index, invalid_prim for unused lanes
};
static_assert(sizeof(TriBlock8) == 320, "ten 32-byte rows");

inline int blocks_for(size_t count) { return int((count + k_block_width - 1) / k_block_width); }

/// Appends the blocks for `count` triangles; returns the index of the first block.
inline uint32_t append_blocks(std::vector<TriBlock8>& blocks, const TriangleInput& in, const uint32_t* prims,
                              size_t count) {
    const uint32_t first = uint32_t(blocks.size());
    for (size_t base = 0; base < count; base += k_block_width) {
        TriBlock8 b;
        for (int lane = 0; lane < k_block_width; ++lane) {
            const bool used = base + lane < count;
            const uint32_t prim = used ? prims[base + lane] : invalid_prim;
            b.prim[lane] = prim;
            for (int k = 0; k < 3; ++k) {
                const Vec3f v = used ? tri_vertex(in, prim, k) : Vec3f(std::numeric_limits<float>::quiet_NaN());
                for (int a = 0; a < 3; ++a) b.p[k][a][lane] = v[a];
            }
        }
        blocks.push_back(b);
    }
    return first;
}

/// Scalar test of one block (the fallback kernel); same arithmetic as the AVX2 kernel, so both
/// give identical t. Closest hit narrows tmax; any hit returns at the first lane that hits. Like
/// the SIMD kernels, all lanes are tested against the tmax the block was entered with and the
/// first lane of the smallest t wins, so a tie between coincident triangles picks the same one.
template <bool AnyHit>
inline bool intersect_block_scalar(const TriBlock8& b, const RayShear& s, float tmin, float& tmax, Hit& hit) {
    const float tmax_in = tmax;
    bool found = false;
    for (int lane = 0; lane < k_block_width; ++lane) {
        if (b.prim[lane] == invalid_prim) break;  // unused lanes are at the end
        const Vec3f p0{b.p[0][0][lane], b.p[0][1][lane], b.p[0][2][lane]};
        const Vec3f p1{b.p[1][0][lane], b.p[1][1][lane], b.p[1][2][lane]};
        const Vec3f p2{b.p[2][0][lane], b.p[2][1][lane], b.p[2][2][lane]};
        TriangleHit th;
        if (intersect_triangle(s, p0, p1, p2, tmin, tmax_in, th) && (!found || th.t < tmax)) {
            if constexpr (AnyHit) return true;
            tmax = th.t;
            hit = {th.t, b.prim[lane], th.u, th.v};
            found = true;
        }
    }
    return found;
}

}  // namespace neumann::detail
