// Every structure against the brute-force oracle on randomised rays over several meshes, plus the
// adversarial cases: vertices and shared edges, axis-parallel rays, rays starting on a surface,
// tmin/tmax clipping, tiny and huge triangles, empty and single-triangle scenes.
#include "accel_test_util.h"

#include "core/parallel.h"

using namespace neumann;
using namespace neumann::test;

namespace {

class AccelAgreement : public ::testing::TestWithParam<Subject> {
  protected:
    // Embree is not watertight and rounds differently, so it is held to the random rays only: the
    // adversarial cases it is exempt from are listed here, each is still run and its disagreements
    // printed, and a case outside the list cannot be exempted quietly.
    void expect_agrees(const Mesh& m, const std::vector<Ray>& rays, const char* what, bool adversarial = true) {
        auto oracle = build_accel(AccelKind::BruteForce, m.input());
        auto subject = build_subject(GetParam(), m.input());
        ASSERT_TRUE(subject) << "structure unavailable";
        const Agreement a = compare(*oracle, *subject, rays);
        if (adversarial && GetParam().kind == AccelKind::Embree) {
            static const std::set<std::string> embree_exempt = {"vertex/edge rays", "axis-parallel rays", "clipped rays",
                                                                "rays from inside"};
            ASSERT_TRUE(embree_exempt.count(what)) << "'" << what << "' is not in Embree's list of exempt cases";
            ++exempted_;
            std::printf("embree exempt (%zu): %s on %s: %zu of %zu rays disagree, %zu any-hit disagreements\n", exempted_,
                        what, m.name.c_str(), a.mismatches, a.rays, a.any_hit_disagreements);
            return;
        }
        EXPECT_EQ(a.mismatches, 0u) << what << " on " << m.name << " (" << m.triangles() << " tris): " << a.first_failure;
        EXPECT_EQ(a.any_hit_disagreements, 0u) << what << " on " << m.name;
        EXPECT_EQ(subject->stats().skipped_triangles, oracle->stats().skipped_triangles);
    }
    void TearDown() override {
        if (exempted_ > 0) std::printf("embree: %zu adversarial cases not held to the oracle in this test\n", exempted_);
        if (GetParam().kind != AccelKind::Embree) {
            EXPECT_EQ(exempted_, 0u);
        }
    }
    size_t exempted_ = 0;
};

std::vector<Ray> vertex_and_edge_rays(const Mesh& m, size_t n, uint64_t seed) {
    Pcg32 rng = Pcg32::stream(seed, 3);
    Bounds3f b = m.bounds();
    const Vec3f pad = b.diagonal();
    b = {b.lo - pad, b.hi + pad};
    std::vector<Ray> rays;
    for (size_t i = 0; i < n; ++i) {
        const uint32_t t = rng.next_bounded(uint32_t(m.triangles()));
        const Vec3f p0 = m.positions[m.indices[3 * t]], p1 = m.positions[m.indices[3 * t + 1]];
        const Vec3f target = i % 2 ? p0 : (p0 + p1) * 0.5f;
        const Vec3f o = random_in(rng, b);
        rays.push_back({o, target - o});
    }
    return rays;
}

std::vector<Ray> axis_parallel_rays(const Mesh& m, size_t n, uint64_t seed) {
    Pcg32 rng = Pcg32::stream(seed, 4);
    const Bounds3f b = m.bounds();
    std::vector<Ray> rays;
    for (size_t i = 0; i < n; ++i) {
        Vec3f d{0, 0, 0};
        d[int(i % 3)] = (i / 3) % 2 ? 1.0f : -1.0f;
        Vec3f o = random_in(rng, b);
        // Some origins exactly on vertex coordinates: the ray grazes box faces and edges.
        if (i % 5 == 0) {
            const Vec3f v = m.positions[m.indices[rng.next_bounded(uint32_t(m.indices.size()))]];
            o[int((i + 1) % 3)] = v[int((i + 1) % 3)];
            o[int((i + 2) % 3)] = v[int((i + 2) % 3)];
        }
        rays.push_back({o, d});
    }
    return rays;
}

/// Rays that start on the surface (at a previous hit) with tmin = 0 and tmin > 0, and rays
/// whose [tmin, tmax] window clips the first or second hit.
std::vector<Ray> clipped_rays(const Mesh& m, size_t n, uint64_t seed) {
    auto oracle = build_accel(AccelKind::BruteForce, m.input());
    std::vector<Ray> rays;
    Pcg32 rng = Pcg32::stream(seed, 5);
    for (const Ray& r : random_rays(m, n, seed)) {
        Hit h;
        if (!oracle->intersect(r, h)) continue;
        Ray s = r;  // window ends just before / at the hit
        s.tmax = h.t * (rng.next_float() < 0.5f ? 0.999f : 1.0f);
        rays.push_back(s);
        s = r;      // window starts beyond the first hit
        s.tmin = h.t * 1.001f;
        rays.push_back(s);
        Ray on{r.at(h.t), random_direction(rng)};  // starts on the surface
        rays.push_back(on);
        on.tmin = 1e-3f;
        rays.push_back(on);
    }
    return rays;
}

}  // namespace

TEST_P(AccelAgreement, RandomSoup) {
    const Mesh m = random_soup(3000, 1);
    expect_agrees(m, random_rays(m, 3000, 2), "random rays", false);
}

TEST_P(AccelAgreement, ClosedSpheres) {
    const Mesh ico = icosphere(4);
    expect_agrees(ico, random_rays(ico, 2000, 3), "random rays", false);
    expect_agrees(ico, vertex_and_edge_rays(ico, 2000, 4), "vertex/edge rays");
    const Mesh uv = uv_sphere(40, 64);
    expect_agrees(uv, random_rays(uv, 2000, 5), "random rays", false);
    expect_agrees(uv, vertex_and_edge_rays(uv, 2000, 6), "vertex/edge rays");
}

TEST_P(AccelAgreement, Staircase) {
    const Mesh m = staircase(40);
    expect_agrees(m, random_rays(m, 2000, 7), "random rays", false);
    expect_agrees(m, axis_parallel_rays(m, 3000, 8), "axis-parallel rays");
    expect_agrees(m, vertex_and_edge_rays(m, 2000, 9), "vertex/edge rays");
}

TEST_P(AccelAgreement, TminTmaxAndSurfaceOrigins) {
    const Mesh m = icosphere(3);
    expect_agrees(m, clipped_rays(m, 1000, 10), "clipped rays");
    const Mesh s = staircase(10);
    expect_agrees(s, clipped_rays(s, 1000, 11), "clipped rays");
}

TEST_P(AccelAgreement, TinyAndHugeScales) {
    // The watertight test forms products of three coordinates, so 1e-12..1e12 is its float range.
    for (float scale : {1e-9f, 1e11f}) {
        Mesh m = random_soup(500, 12);
        for (Vec3f& p : m.positions) p = p * scale;
        m.name = scale < 1 ? "tiny soup" : "huge soup";
        expect_agrees(m, random_rays(m, 1000, 13), "random rays", false);
    }
    // Mixed: huge floor and ceiling triangles (1e5 across) around many small ones, with rays
    // starting among the small ones, so every hit is well above float's resolution at 1e5.
    Mesh m = random_soup(800, 14);
    for (float y : {-0.5f, 1.5f}) {
        const uint32_t base = uint32_t(m.positions.size());
        m.positions.insert(m.positions.end(), {{-1e5f, y, -1e5f}, {1e5f, y, -1e5f}, {0, y, 1e5f}});
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2});
    }
    m.name = "soup with huge triangles";
    Pcg32 rng(15, 1);
    std::vector<Ray> rays;
    for (int i = 0; i < 1500; ++i) rays.push_back({random_in(rng, {{0, 0, 0}, {1, 1, 1}}), random_direction(rng)});
    expect_agrees(m, rays, "rays from inside");
}

TEST_P(AccelAgreement, EmptyAndSingleTriangle) {
    const Mesh empty{"empty"};
    auto a = build_subject(GetParam(), empty.input());
    ASSERT_TRUE(a);
    Hit h;
    EXPECT_FALSE(a->intersect({{0, 0, 0}, {0, 0, 1}}, h));
    EXPECT_FALSE(a->occluded({{0, 0, 0}, {0, 0, 1}}));
    Mesh one{"single"};
    one.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    one.indices = {0, 1, 2};
    // Many start in its plane; Embree agrees here too, so it is held to it.
    expect_agrees(one, random_rays(one, 1000, 16), "random rays", false);
    auto b = build_subject(GetParam(), one.input());
    ASSERT_TRUE(b->intersect({{0.2f, 0.3f, 1}, {0, 0, -1}}, h));
    EXPECT_EQ(h.prim, 0u);
    EXPECT_NEAR(h.t, 1.0f, 1e-6f);
    EXPECT_NEAR(h.u, 0.2f, 1e-6f);
    EXPECT_NEAR(h.v, 0.3f, 1e-6f);
}

TEST_P(AccelAgreement, RealMesh) {
    const std::string path = shared_scenes_dir() + "/teapot/teapot.obj";
    NEU_REQUIRE_SHARED_FILE(path);
    Mesh m;
    ASSERT_TRUE(read_obj(path, m)) << path << " is there but does not parse";
    expect_agrees(m, random_rays(m, 1500, 17), "random rays", false);
    expect_agrees(m, vertex_and_edge_rays(m, 1000, 18), "vertex/edge rays");
}

INSTANTIATE_TEST_SUITE_P(All, AccelAgreement, ::testing::ValuesIn(subjects()), subject_name);

// A structure that answers wrongly must be caught by the same comparison (negative control):
// a "subject" that drops every tenth triangle disagrees with the oracle.
TEST(AccelAgreementControl, DroppedTrianglesAreDetected) {
    Mesh m = random_soup(2000, 19);
    Mesh broken = m;
    for (size_t t = 0; t < broken.triangles(); t += 10) broken.indices[3 * t + 1] = broken.indices[3 * t];  // zero area
    auto oracle = build_accel(AccelKind::BruteForce, m.input());
    auto bvh = build_accel(AccelKind::Bvh, broken.input());
    const Agreement a = compare(*oracle, *bvh, random_rays(m, 2000, 20));
    EXPECT_GT(a.mismatches, 20u);
}
