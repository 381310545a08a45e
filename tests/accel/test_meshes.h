// Meshes and ray sets for the accelerator tests: random soup, closed icosphere and UV sphere, a
// staircase of axis-aligned quads, an optional real mesh from the shared scenes, and rays aimed at
// random surface points so that most of them hit.
#pragma once
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>
#include "accel/accel.h"
#include "geometry/uv_sphere.h"
#include "math/rng.h"
#include "shared_data.h"

namespace neumann::test {

struct Mesh {
    std::string name;
    std::vector<Vec3f> positions;
    std::vector<uint32_t> indices;
    TriangleInput input() const { return {positions, indices}; }
    size_t triangles() const { return indices.size() / 3; }
    Bounds3f bounds() const {
        Bounds3f b;
        for (const Vec3f& p : positions) if (is_finite(p)) b.extend(p);
        return b;
    }
    void translate(const Vec3f& t) { for (Vec3f& p : positions) p += t; }
};

inline Vec3f random_in(Pcg32& rng, const Bounds3f& b) {
    const Vec3f d = b.diagonal();
    return {b.lo.x + d.x * rng.next_float(), b.lo.y + d.y * rng.next_float(), b.lo.z + d.z * rng.next_float()};
}

inline Vec3f random_direction(Pcg32& rng) {
    for (;;) {
        Vec3f v{2 * rng.next_float() - 1, 2 * rng.next_float() - 1, 2 * rng.next_float() - 1};
        const float l2 = length_squared(v);
        if (l2 > 1e-4f && l2 <= 1) return v / std::sqrt(l2);
    }
}

/// n triangles with random vertices in a unit cube; sizes vary over two orders of magnitude.
inline Mesh random_soup(size_t n, uint64_t seed) {
    Mesh m{"soup"};
    Pcg32 rng = Pcg32::stream(seed, 1);
    for (size_t i = 0; i < n; ++i) {
        const Vec3f c = random_in(rng, {{0, 0, 0}, {1, 1, 1}});
        const float size = 0.002f + 0.2f * sqr(rng.next_float());
        for (int k = 0; k < 3; ++k) {
            m.positions.push_back(c + random_direction(rng) * size);
            m.indices.push_back(uint32_t(m.positions.size() - 1));
        }
    }
    return m;
}

/// Closed icosphere (shared vertices, consistent winding) of radius r about c.
inline Mesh icosphere(int subdivisions, float r = 1, Vec3f c = {}) {
    Mesh m{"icosphere"};
    const float t = (1 + std::sqrt(5.0f)) / 2;
    std::vector<Vec3f> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                            {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    std::vector<uint32_t> f = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2,
                               10, 7, 6, 7, 1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5,
                               2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    for (Vec3f& p : v) p = normalize(p);
    for (int s = 0; s < subdivisions; ++s) {
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
        auto midpoint = [&](uint32_t a, uint32_t b) {
            auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            v.push_back(normalize((v[a] + v[b]) * 0.5f));
            return mid[key] = uint32_t(v.size() - 1);
        };
        std::vector<uint32_t> g;
        for (size_t i = 0; i < f.size(); i += 3) {
            const uint32_t a = f[i], b = f[i + 1], cc = f[i + 2];
            const uint32_t ab = midpoint(a, b), bc = midpoint(b, cc), ca = midpoint(cc, a);
            g.insert(g.end(), {a, ab, ca, b, bc, ab, cc, ca, bc, ab, bc, ca});
        }
        f = std::move(g);
    }
    for (Vec3f& p : v) p = c + p * r;
    m.positions = std::move(v);
    m.indices = std::move(f);
    return m;
}

/// Closed UV sphere: long thin triangles near the poles, fans meeting at one vertex.
inline Mesh uv_sphere(int rings, int segments, float r = 1) {
    TriangleMesh t = make_uv_sphere(rings, segments, [r](float, float) { return r; });
    return Mesh{"uvsphere", std::move(t.positions), std::move(t.indices)};
}

/// Staircase of axis-aligned steps (treads and risers as quads): many coplanar and
/// axis-parallel faces, the case where slab tests meet zero direction components.
inline Mesh staircase(int steps) {
    Mesh m{"staircase"};
    auto quad = [&](Vec3f a, Vec3f b, Vec3f c, Vec3f d) {
        const uint32_t base = uint32_t(m.positions.size());
        m.positions.insert(m.positions.end(), {a, b, c, d});
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    };
    for (int s = 0; s < steps; ++s) {
        const float y = float(s) * 0.25f, z = float(s) * 0.5f;
        quad({0, y, z}, {4, y, z}, {4, y + 0.25f, z}, {0, y + 0.25f, z});                   // riser
        quad({0, y + 0.25f, z}, {4, y + 0.25f, z}, {4, y + 0.25f, z + 0.5f}, {0, y + 0.25f, z + 0.5f});  // tread
    }
    return m;
}

/// Minimal OBJ reader for the tests (v and f lines, fan triangulation, negative indices).
inline bool read_obj(const std::string& path, Mesh& m) {
    std::ifstream f(path);
    if (!f) return false;
    m.name = path.substr(path.find_last_of('/') + 1);
    std::string line;
    while (std::getline(f, line)) {
        std::istringstream ss(line);
        std::string tag;
        ss >> tag;
        if (tag == "v") {
            Vec3f p;
            ss >> p.x >> p.y >> p.z;
            m.positions.push_back(p);
        } else if (tag == "f") {
            std::vector<uint32_t> poly;
            std::string tok;
            while (ss >> tok) {
                long i = std::strtol(tok.c_str(), nullptr, 10);
                poly.push_back(uint32_t(i < 0 ? long(m.positions.size()) + i : i - 1));
            }
            for (size_t k = 2; k < poly.size(); ++k) m.indices.insert(m.indices.end(), {poly[0], poly[k - 1], poly[k]});
        }
    }
    return !m.indices.empty();
}

/// Rays for agreement tests: half from random points of the enlarged box in random directions,
/// half aimed from outside at random points on random triangles (mostly hits).
inline std::vector<Ray> random_rays(const Mesh& m, size_t n, uint64_t seed) {
    Pcg32 rng = Pcg32::stream(seed, 2);
    Bounds3f b = m.bounds();
    const Vec3f pad = b.diagonal() * 0.25f;
    b = {b.lo - pad, b.hi + pad};
    std::vector<Ray> rays;
    rays.reserve(n);
    for (size_t i = 0; i < n; ++i) {
        Ray r;
        if (i % 2 == 0 || m.triangles() == 0) {
            r.o = random_in(rng, b);
            r.d = random_direction(rng);
        } else {
            const uint32_t t = rng.next_bounded(uint32_t(m.triangles()));
            float u = rng.next_float(), v = rng.next_float();
            if (u + v > 1) { u = 1 - u; v = 1 - v; }
            const Vec3f p0 = m.positions[m.indices[3 * t]], p1 = m.positions[m.indices[3 * t + 1]],
                        p2 = m.positions[m.indices[3 * t + 2]];
            const Vec3f target = p0 * (1 - u - v) + p1 * u + p2 * v;
            r.o = random_in(rng, b);
            r.d = target - r.o;
            if (length_squared(r.d) == 0) r.d = {0, 1, 0};
        }
        rays.push_back(r);
    }
    return rays;
}

}  // namespace neumann::test
