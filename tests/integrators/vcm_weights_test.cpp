// The MIS weights of vertex connection and merging, summed over every technique that can make one
// path: they must add up to one. Random diffuse paths x0 (on an area light) ... xk (the camera)
// are weighted with the recursion and weight functions the walks run (vcm/vertex_connection.h),
// each technique with the partial quantities its two subpaths would carry had they been sampled
// through exactly these vertices: every connection (s, t) (emitter hit, next-event estimation,
// light tracing and s, t > 1) and every merge at an interior vertex. vcm needs both families, bdpt
// (merging off) the connections alone and bpm (connections off) the merges alone. A dVC recursion
// without its merging term must break the sum.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "integrators/vcm/vertex_connection.h"
#include "math/rng.h"
#include "stat/seed.h"

namespace neumann {
namespace {

using namespace vc;

struct DiffusePath {
    std::vector<Vec3f> x, n;  // x[0] on the light, x[k] the camera; n: surface normals (x[1..k-1], x[0])
    std::vector<float> cont;  // Russian-roulette continuation at each surface vertex
    float light_area = 2, pick = 0.5f;
    float cam_dir = 0;        // the camera's solid-angle density toward x[k-1]
};

float abs_cos_at(const DiffusePath& p, int i, int j) {
    return std::abs(dot(p.n[size_t(i)], normalize(p.x[size_t(j)] - p.x[size_t(i)])));
}
float dist2(const DiffusePath& p, int i, int j) { return distance_squared(p.x[size_t(i)], p.x[size_t(j)]); }
/// A Lambertian vertex's density of sampling the direction toward x[j], continuation included.
float lambert(const DiffusePath& p, int i, int j) { return abs_cos_at(p, i, j) / pi * p.cont[size_t(i)]; }

DiffusePath random_path(Pcg32& rng, int k) {
    for (;;) {
        DiffusePath p;
        auto u = [&] { return rng.next_float(); };
        for (int i = 0; i <= k; ++i) {
            p.x.push_back({4 * u() - 2, 4 * u() - 2, 4 * u() - 2});
            const float z = 2 * u() - 1, phi = 2 * pi * u(), r = std::sqrt(std::max(0.0f, 1 - z * z));
            p.n.push_back({r * std::cos(phi), r * std::sin(phi), z});
            p.cont.push_back(0.3f + 0.7f * u());
        }
        p.cam_dir = 0.5f + 4 * u();
        // Cosines near zero make densities that float cannot hold to the tolerance: draw again.
        bool ok = true;
        for (int i = 0; i < k && ok; ++i)
            ok = abs_cos_at(p, i, i + 1) > 0.1f && (i == 0 || abs_cos_at(p, i, i - 1) > 0.1f) &&
                 dist2(p, i, i + 1) > 0.25f;
        if (ok) return p;
    }
}

/// The partial quantities of the light subpath x0 .. xi at xi (after arriving there).
PartialMis light_partial(const DiffusePath& p, int i, const WalkSettings& ws) {
    const float pos = 1 / p.light_area, dir = abs_cos_at(p, 0, 1) / pi;
    PartialMis m = light_start(p.pick * pos, p.pick * pos * dir, abs_cos_at(p, 0, 1), true, false, ws);
    for (int j = 1;; ++j) {
        arrive(m, dist2(p, j - 1, j), true, abs_cos_at(p, j, j - 1));
        if (j == i) return m;
        m = scatter(m, abs_cos_at(p, j, j + 1), lambert(p, j, j + 1), lambert(p, j, j - 1), ws);
    }
}

/// The partial quantities of the camera subpath xk .. xi at xi (after arriving there).
PartialMis camera_partial(const DiffusePath& p, int i, const WalkSettings& ws) {
    const int k = int(p.x.size()) - 1;
    PartialMis m = camera_start(p.cam_dir, ws);
    for (int j = k - 1;; --j) {
        const float cos_in = j == 0 ? abs_cos_at(p, 0, 1) : abs_cos_at(p, j, j + 1);
        arrive(m, dist2(p, j + 1, j), true, cos_in);
        if (j == i) return m;
        m = scatter(m, abs_cos_at(p, j, j - 1), lambert(p, j, j - 1), lambert(p, j, j + 1), ws);
    }
}

/// The weights of every connection technique (s = 0 .. k light vertices, t = k + 1 - s).
double connection_weights(const DiffusePath& p, const WalkSettings& ws) {
    const int k = int(p.x.size()) - 1;
    const float pos = 1 / p.light_area;
    double sum = 0;
    // s = 0: the camera subpath hits the light at x0.
    sum += emitter_hit_weight(camera_partial(p, 0, ws), p.pick * pos, p.pick * pos * abs_cos_at(p, 0, 1) / pi);
    // s = 1: next-event estimation from x1.
    {
        LightDensities d;
        d.cos_light = abs_cos_at(p, 0, 1);
        d.emission_w = pos * d.cos_light / pi;
        d.direct_w = pos * dist2(p, 0, 1) / d.cos_light;
        sum += nee_weight(camera_partial(p, 1, ws), d, p.pick, lambert(p, 1, 0), lambert(p, 1, 2), abs_cos_at(p, 1, 0), ws);
    }
    // 2 <= s <= k - 1: light vertex x[s-1] joined to camera vertex x[s].
    for (int s = 2; s <= k - 1; ++s) {
        const int l = s - 1, c = s;
        const float d2 = dist2(p, l, c);
        const float cam_dir_a = lambert(p, c, l) * abs_cos_at(p, l, c) / d2;
        const float light_dir_a = lambert(p, l, c) * abs_cos_at(p, c, l) / d2;
        sum += connection_weight(light_partial(p, l, ws), camera_partial(p, c, ws), cam_dir_a, lambert(p, c, c + 1),
                                 light_dir_a, lambert(p, l, l - 1), ws);
    }
    // s = k (t = 1): light tracing from x[k-1] to the lens. The camera's area density there is its
    // solid-angle density toward x[k-1] over the distance squared, times the cosine at x[k-1].
    {
        const int l = k - 1;
        const float camera_a = p.cam_dir * ws.pixels * abs_cos_at(p, l, k) / dist2(p, l, k);
        sum += lens_weight(light_partial(p, l, ws), camera_a, lambert(p, l, l - 1), ws);
    }
    return sum;
}

/// The weights of merging at every interior vertex x1 .. x[k-1].
double merge_weights(const DiffusePath& p, const WalkSettings& ws) {
    const int k = int(p.x.size()) - 1;
    double sum = 0;
    for (int i = 1; i <= k - 1; ++i)
        sum += merge_weight(light_partial(p, i, ws), camera_partial(p, i, ws), lambert(p, i, i - 1), lambert(p, i, i + 1), ws);
    return sum;
}

WalkSettings settings(float eta, bool connect, bool merge) {
    WalkSettings ws;
    ws.max_segments = 64;
    ws.mis_vm = merge ? mis(eta) : 0;
    ws.mis_vc = connect ? mis(1 / eta) : 0;
    ws.connect = connect;
    ws.pixels = 512.0f * 512.0f;
    ws.n_light = ws.pixels;
    return ws;
}

TEST(VcmWeights, EveryTechniqueOfARandomPathSumsToOne) {
    Pcg32 rng = Pcg32::stream(stat::test_seed(750), 1);
    int paths = 0;
    for (int k = 3; k <= 7; ++k)
        for (int trial = 0; trial < 200; ++trial) {
            const DiffusePath p = random_path(rng, k);
            for (float eta : {0.01f, 0.3f, 5.0f, 100.0f}) {
                const WalkSettings vcm = settings(eta, true, true), bdpt = settings(eta, true, false),
                                   bpm = settings(eta, false, true);
                const double all = connection_weights(p, vcm) + merge_weights(p, vcm);
                ASSERT_NEAR(all, 1.0, 1e-4) << "vcm, k " << k << ", eta " << eta << ", trial " << trial;
                ASSERT_NEAR(connection_weights(p, bdpt), 1.0, 1e-4) << "bdpt, k " << k << ", trial " << trial;
                ASSERT_NEAR(merge_weights(p, bpm), 1.0, 1e-4) << "bpm, k " << k << ", eta " << eta << ", trial " << trial;
            }
            ++paths;
        }
    EXPECT_EQ(paths, 1000);
}

TEST(VcmWeights, ADvcRecursionWithoutItsMergingTermDoesNotSumToOne) {
    // The defect the drop_vm test hook makes in the renders (vcm_test.cpp), here on the weights:
    // most paths of four or more vertices must miss one by more than the tolerance above.
    Pcg32 rng = Pcg32::stream(stat::test_seed(751), 1);
    int off = 0, paths = 0;
    for (int k = 3; k <= 7; ++k)
        for (int trial = 0; trial < 100; ++trial, ++paths) {
            const DiffusePath p = random_path(rng, k);
            WalkSettings ws = settings(100.0f, true, true);
            ws.drop_vm = true;
            if (std::abs(connection_weights(p, ws) + merge_weights(p, ws) - 1) > 1e-3) ++off;
        }
    EXPECT_GT(off, paths * 9 / 10) << off << " of " << paths << " paths";
}

}  // namespace
}  // namespace neumann
