// A closed latitude-longitude sphere about the origin, y up: one vertex at each pole, rings of
// `segments` vertices between them, triangles wound so that geometric normals point outward.
// The radius may vary with direction (bumpy spheres for accelerator benchmarks).
#pragma once
#include "geometry/mesh.h"

namespace neumann {

/// radius(theta, phi): theta from +y in [0, pi], phi in [0, 2 pi) measured from +x towards +z.
template <class RadiusFn>
TriangleMesh make_uv_sphere(int rings, int segments, const RadiusFn& radius) {
    TriangleMesh m;
    m.positions.push_back({0, radius(0.0f, 0.0f), 0});
    for (int i = 1; i < rings; ++i) {
        const float th = pi * float(i) / float(rings);
        for (int j = 0; j < segments; ++j) {
            const float ph = two_pi * float(j) / float(segments), r = radius(th, ph);
            m.positions.push_back({r * std::sin(th) * std::cos(ph), r * std::cos(th), r * std::sin(th) * std::sin(ph)});
        }
    }
    m.positions.push_back({0, -radius(pi, 0.0f), 0});
    const uint32_t south = uint32_t(m.positions.size() - 1);
    auto ring = [&](int i, int j) { return uint32_t(1 + (i - 1) * segments + (j % segments)); };
    for (int j = 0; j < segments; ++j) m.indices.insert(m.indices.end(), {0, ring(1, j + 1), ring(1, j)});
    for (int i = 1; i < rings - 1; ++i)
        for (int j = 0; j < segments; ++j) {
            m.indices.insert(m.indices.end(), {ring(i, j), ring(i, j + 1), ring(i + 1, j)});
            m.indices.insert(m.indices.end(), {ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j)});
        }
    for (int j = 0; j < segments; ++j) m.indices.insert(m.indices.end(), {south, ring(rings - 1, j), ring(rings - 1, j + 1)});
    return m;
}

}  // namespace neumann
