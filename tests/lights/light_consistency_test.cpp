// Per-sample consistency of the light interface (docs/TESTING.md): sample_Li's pdf equals pdf_Li for
// the same direction, its radiance equals L_emitted / Le_infinite there, sample_Le's densities equal
// pdf_Le; plus the equirectangular convention, emission geometry of infinite lights, and degenerate
// input that must give zero densities rather than NaN or Inf.
#include <gtest/gtest.h>
#include <string>
#include <vector>
#include "light_test_util.h"
#include "test_images.h"

using namespace neumann;
using namespace neumann::test;

namespace {

struct Case {
    std::string name;
    Light light;
    Vec3f ref;
};

Bounds3f unit_bounds() {
    Bounds3f b;
    b.extend(Vec3f(-1, -0.5f, -2));
    b.extend(Vec3f(3, 1.5f, 1));
    return b;
}

std::vector<Case> cases() {
    std::vector<Case> c = {
        {"point", PointLight{{1, 2, 3}, Spectrum(5, 4, 3)}, {0, 0, 0}},
        {"spot soft", make_spot({0, 3, 0}, {-1, -1, 0.5f}, 45, 20, Spectrum(10)), {-0.5f, 0, 0.3f}},
        {"directional", DirectionalLight{normalize(Vec3f(1, -2, 0.5f)), Spectrum(2), {}, 1}, {0.2f, 0, 0}},
        {"triangle one-sided", make_triangle_light({-0.5f, 1, -0.3f}, {0.6f, 1.2f, -0.4f}, {0.1f, 0.9f, 0.7f}, Spectrum(3), false, 7), {0.1f, 0, 0.05f}},
        {"triangle two-sided, behind", make_triangle_light({0, 1, 0}, {0, 1, 1}, {1, 1, 0}, Spectrum(1, 2, 3), true, 1), {0.2f, 2, 0.3f}},
        {"triangle grazing", make_triangle_light({-1, 0, -1}, {1, 0, -1}, {0, 0, 1}, Spectrum(1), false, 0), {-2.5f, 0.08f, 0.1f}},
        {"sphere near", SphereLight{{0, 0, 0}, 1, Spectrum(2), 0}, {0.2f, 1.3f, 0.45f}},
        {"sphere far", SphereLight{{3, -2, 10}, 0.5f, Spectrum(2), 0}, {0, 0, 0}},
        {"sphere very far (d = 2000 r)", SphereLight{{0, 0, 200}, 0.1f, Spectrum(2), 0}, {0, 0, 0}},
        {"sphere inside", SphereLight{{0, 0, 0}, 1, Spectrum(2), 0}, {0.3f, -0.2f, 0.5f}},
        {"sphere two-sided, near", SphereLight{{0, 0, 0}, 1, Spectrum(2), 0, true}, {0.2f, 1.3f, 0.45f}},
        {"sphere two-sided, inside", SphereLight{{1, -2, 0.5f}, 0.8f, Spectrum(2, 1, 3), 0, true}, {1.3f, -2.2f, 0.9f}},
        {"env constant", make_environment(Spectrum(0.7f), Image{}, {}), {0, 0, 0}},
        {"env bright spot, rotated", make_environment(Spectrum(1), bright_spot_image(), Transform::rotate(30, {1, 1, 0})), {0, 0, 0}},
        {"env gradient", make_environment(Spectrum(2, 1, 0.5f), gradient_image(), {}), {0, 0, 0}},
    };
    for (Case& k : c) preprocess_light(k.light, unit_bounds());
    return c;
}

bool rel_eq(float a, float b, float tol = 1e-4f) { return std::abs(a - b) <= tol * std::max(std::abs(a), std::abs(b)); }
bool spectrum_eq(const Spectrum& a, const Spectrum& b) { return rel_eq(a.r, b.r, 1e-5f) && rel_eq(a.g, b.g, 1e-5f) && rel_eq(a.b, b.b, 1e-5f); }

}  // namespace

TEST(LightConsistency, SampleLiAgreesWithPdfLiAndEmission) {
    for (const Case& c : cases()) {
        Pcg32 rng(test_seed(31), 0);
        int pdf_mismatch = 0, radiance_mismatch = 0, bad = 0, samples = 0;
        float worst = 0;
        for (int k = 0; k < 20000; ++k) {
            const LightSample s = sample_Li(c.light, c.ref, {rng.next_float(), rng.next_float()});
            if (!s.radiance.is_valid() || !std::isfinite(s.pdf_w) || s.pdf_w < 0 || !is_finite(s.wi) || !is_finite(s.p_light) ||
                !is_finite(s.n_light) || std::isnan(s.distance)) {
                ++bad;
                continue;
            }
            if (s.pdf_w == 0) continue;
            ++samples;
            if (std::abs(length(s.wi) - 1) > 1e-5f) ++bad;
            EXPECT_EQ(s.is_delta, is_delta_light(c.light));
            if (s.is_delta) {
                EXPECT_EQ(s.pdf_w, 1.0f);
                EXPECT_EQ(pdf_Li(c.light, c.ref, s.wi, s.p_light, s.n_light), 0.0f) << c.name;
                continue;
            }
            const float p = pdf_Li(c.light, c.ref, s.wi, s.p_light, s.n_light);
            if (!rel_eq(p, s.pdf_w)) ++pdf_mismatch;
            worst = std::max(worst, std::abs(p - s.pdf_w) / s.pdf_w);
            const Spectrum expected = is_infinite_light(c.light) ? Le_infinite(c.light, s.wi) : L_emitted(c.light, s.n_light, -s.wi);
            if (!spectrum_eq(expected, s.radiance)) ++radiance_mismatch;
            if (!is_infinite_light(c.light)) {
                // The point on the light lies where wi and distance say, and on the light's surface.
                EXPECT_LT(distance(c.ref + s.wi * s.distance, s.p_light), 1e-4f * (1 + s.distance)) << c.name;
            } else {
                EXPECT_EQ(s.distance, infinity);
            }
        }
        EXPECT_EQ(bad, 0) << c.name;
        EXPECT_EQ(pdf_mismatch, 0) << c.name << ": worst relative pdf difference " << worst;
        EXPECT_EQ(radiance_mismatch, 0) << c.name;
        EXPECT_GT(samples, 19000) << c.name << ": too many failed samples";
    }
}

TEST(LightConsistency, EscapedRayLookupEqualsItsTwoQueries) {
    // Le_infinite(light, dir, pdf) serves escaped paths with one lookup; it must give what the two
    // separate queries give, bit for bit, so that an integrator may use either.
    for (const Case& c : cases()) {
        if (!is_infinite_light(c.light)) continue;
        Pcg32 rng(test_seed(37), 0);
        for (int k = 0; k < 2000; ++k) {
            const Vec3f dir = square_to_uniform_sphere({rng.next_float(), rng.next_float()});
            float pdf = -1;
            const Spectrum Le = Le_infinite(c.light, dir, pdf);
            const Spectrum Le_alone = Le_infinite(c.light, dir);
            ASSERT_EQ(Le.r, Le_alone.r) << c.name;
            ASSERT_EQ(Le.g, Le_alone.g) << c.name;
            ASSERT_EQ(Le.b, Le_alone.b) << c.name;
            ASSERT_EQ(pdf, pdf_Li(c.light, c.ref, dir, {}, {})) << c.name;
        }
    }
}

TEST(LightConsistency, SampleLeAgreesWithPdfLe) {
    for (const Case& c : cases()) {
        Pcg32 rng(test_seed(32), 0);
        int mismatch = 0, bad = 0;
        for (int k = 0; k < 20000; ++k) {
            // Drawn in statements of their own: a call's arguments are evaluated in no fixed order.
            const Vec2f u_pos{rng.next_float(), rng.next_float()};
            const Vec2f u_dir{rng.next_float(), rng.next_float()};
            const EmitSample e = sample_Le(c.light, u_pos, u_dir);
            if (!e.Le.is_valid() || !std::isfinite(e.pdf_pos_a) || !std::isfinite(e.pdf_dir_w) || !is_finite(e.ray.o) ||
                !is_finite(e.ray.d) || !is_finite(e.n_light)) {
                ++bad;
                continue;
            }
            if (e.pdf_pos_a == 0 || e.pdf_dir_w == 0) continue;
            if (std::abs(length(e.ray.d) - 1) > 1e-5f || e.ray.tmin != 0) ++bad;
            EXPECT_EQ(e.delta_pos, std::holds_alternative<PointLight>(c.light) || std::holds_alternative<SpotLight>(c.light));
            EXPECT_EQ(e.delta_dir, std::holds_alternative<DirectionalLight>(c.light));
            float pos = -1, dir = -1;
            pdf_Le(c.light, e.ray, e.n_light, pos, dir);
            if (!rel_eq(pos, e.pdf_pos_a) || !rel_eq(dir, e.pdf_dir_w)) ++mismatch;
        }
        EXPECT_EQ(bad, 0) << c.name;
        EXPECT_EQ(mismatch, 0) << c.name;
    }
}

// Low-discrepancy samplers start at (0, 0) and put points on the edges of the square: those must
// give ordinary samples too (an environment map's pole, a triangle's vertex, a cone's axis).
TEST(LightConsistency, CornerRandomNumbersGiveValidSamples) {
    const float e = one_minus_epsilon;
    const Vec2f corners[] = {{0, 0}, {0, e}, {e, 0}, {e, e}, {0.5f, 0}, {0, 0.5f}, {0.5f, e}, {e, 0.5f}};
    for (const Case& c : cases()) {
        for (Vec2f u : corners) {
            const LightSample s = sample_Li(c.light, c.ref, u);
            EXPECT_GT(s.pdf_w, 0.0f) << c.name << " u = (" << u.x << ", " << u.y << ")";
            EXPECT_TRUE(std::isfinite(s.pdf_w) && s.radiance.is_valid() && is_finite(s.wi)) << c.name;
            if (!s.is_delta && s.pdf_w > 0) {
                EXPECT_TRUE(rel_eq(pdf_Li(c.light, c.ref, s.wi, s.p_light, s.n_light), s.pdf_w)) << c.name << " u = (" << u.x << ", " << u.y << ")";
            }
            const EmitSample em = sample_Le(c.light, u, u);
            EXPECT_GT(em.pdf_pos_a, 0.0f) << c.name;
            EXPECT_TRUE(std::isfinite(em.pdf_dir_w) && em.Le.is_valid() && is_finite(em.ray.d)) << c.name;
        }
    }
}

// Directional and environment emission: origins on a disk of radius R facing the direction, one
// radius outside the bounding sphere, so every ray that could hit the scene starts outside it.
TEST(LightConsistency, InfiniteLightsEmitFromADiskOutsideTheScene) {
    const Bounds3f b = unit_bounds();
    const Vec3f center = b.center();
    const float radius = length(b.hi - center);
    for (const Case& c : cases()) {
        if (!is_infinite_light(c.light)) continue;
        Pcg32 rng(test_seed(33), 0);
        for (int k = 0; k < 5000; ++k) {
            // Drawn in statements of their own: a call's arguments are evaluated in no fixed order.
            const Vec2f u_pos{rng.next_float(), rng.next_float()};
            const Vec2f u_dir{rng.next_float(), rng.next_float()};
            const EmitSample e = sample_Le(c.light, u_pos, u_dir);
            if (e.pdf_dir_w == 0) continue;
            const Vec3f rel = e.ray.o - center;
            const float along = -dot(rel, e.ray.d);  // height of the disk above the centre, toward the light
            EXPECT_NEAR(along, radius, 1e-4f * radius) << c.name;
            EXPECT_LE(length(rel + e.ray.d * along), radius * (1 + 1e-5f)) << c.name;
            EXPECT_NEAR(e.pdf_pos_a, 1 / (pi * radius * radius), 1e-5f * e.pdf_pos_a) << c.name;
        }
    }
}

namespace {

// The direction of image coordinates (u, v) by the documented convention, written out here
// independently of the light: theta = pi v, phi = 2 pi (u - 0.5) from -z toward +x.
Vec3f equirect_direction(double u, double v) {
    const double theta = k_pi * v, phi = 2 * k_pi * (u - 0.5);
    return normalize(Vec3f(float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)), float(-std::sin(theta) * std::cos(phi))));
}

}  // namespace

TEST(EnvironmentLight, EquirectangularConvention) {
    // Every pixel distinct: value = 1 + x + 10 y.
    Image img(8, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x) img.at(x, y) = Spectrum(float(1 + x + 10 * y));
    const Light env = make_environment(Spectrum(1), img, {});
    auto value = [&](Vec3f d) { return Le_infinite(env, normalize(d)).r; };
    // At a pixel's centre the interpolation returns the pixel itself.
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x)
            EXPECT_NEAR(value(equirect_direction((x + 0.5) / 8, (y + 0.5) / 4)), 1 + x + 10 * y, 2e-3) << x << ", " << y;
    // Straight up is row 0, straight down the last row (clamped: only u interpolates there).
    EXPECT_EQ(int(value({0.01f, 1, -0.02f})) / 10, 0);
    EXPECT_EQ(int(value({0.01f, -1, -0.02f})) / 10, 3);
    // The horizon (v = 0.5) is the edge between rows 1 and 2. The image centre u = 0.5 looks down
    // -z, between columns 3 and 4; u grows toward +x (u = 0.75, between columns 5 and 6), -x is
    // u = 0.25, and +z is the seam, between the last column and the first. Each value is the mean
    // of the four pixels around the point, worked out by hand.
    EXPECT_NEAR(value({0, 0, -1}), (14 + 15 + 24 + 25) / 4.0, 1e-4);
    EXPECT_NEAR(value({1, 0, 0}), (16 + 17 + 26 + 27) / 4.0, 1e-4);
    EXPECT_NEAR(value({-1, 0, 0}), (12 + 13 + 22 + 23) / 4.0, 1e-4);
    EXPECT_NEAR(value({0, 0, 1}), (18 + 11 + 28 + 21) / 4.0, 1e-4);
    // to_world rotates the map: +90 degrees about y takes local +x to world -z.
    const Light rotated = make_environment(Spectrum(1), img, Transform::rotate(90, {0, 1, 0}));
    EXPECT_NEAR(Le_infinite(rotated, Vec3f(0, 0, -1)).r, (16 + 17 + 26 + 27) / 4.0, 1e-4);
    // The scale multiplies the image.
    const Light scaled = make_environment(Spectrum(2, 3, 4), img, {});
    const Spectrum s = Le_infinite(scaled, equirect_direction(4.5 / 8, 1.5 / 4));
    EXPECT_NEAR(s.r, 30, 1e-2);
    EXPECT_NEAR(s.g, 45, 1e-2);
    EXPECT_NEAR(s.b, 60, 1e-2);
}

TEST(EnvironmentLight, InterpolatesBilinearlyBetweenPixelCentres) {
    // A 4 x 3 map, each value typed in; the expected values are the bilinear formula worked out
    // for each point with the four pixels named explicitly.
    const float px[3][4] = {{1, 2, 4, 8}, {3, 0, 5, 7}, {6, 9, 2, 1}};
    Image img(4, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 4; ++x) img.at(x, y) = Spectrum(px[y][x], 2 * px[y][x], 0.5f * px[y][x]);
    const Light env = make_environment(Spectrum(1), img, {});
    struct Point { double u, v, expected; };
    // x = 4u - 0.5 and y = 3v - 0.5 in pixel units; weights (1 - fx, fx) x (1 - fy, fy).
    const Point checked[] = {
        {0.3, 0.4, 0.3 * 0.3 * 1 + 0.7 * 0.3 * 2 + 0.3 * 0.7 * 3 + 0.7 * 0.7 * 0},  // (0,0) (1,0) (0,1) (1,1)
        {0.55, 0.75, 0.3 * 0.25 * 0 + 0.7 * 0.25 * 5 + 0.3 * 0.75 * 9 + 0.7 * 0.75 * 2},  // (1,1) (2,1) (1,2) (2,2)
        {0.05, 0.5, 0.3 * 7 + 0.7 * 3},   // x = -0.3: (3,1) weight 0.3, (0,1) weight 0.7 (across the seam)
        {0.95, 0.5, 0.7 * 7 + 0.3 * 3},   // x = 3.3: (3,1) weight 0.7, (0,1) weight 0.3
        {0.6, 0.05, 0.1 * 2 + 0.9 * 4},   // y = -0.35 clamps to row 0; x = 1.9: (1,0) 0.1, (2,0) 0.9
        {0.6, 0.97, 0.1 * 9 + 0.9 * 2},   // y = 2.41 clamps to row 2: (1,2) 0.1, (2,2) 0.9
    };
    for (const Point& p : checked) {
        const Spectrum L = Le_infinite(env, equirect_direction(p.u, p.v));
        EXPECT_NEAR(L.r, p.expected, 2e-4 * (1 + p.expected)) << "u " << p.u << " v " << p.v;
        EXPECT_NEAR(L.g, 2 * p.expected, 4e-4 * (1 + p.expected)) << "u " << p.u << " v " << p.v;
        EXPECT_NEAR(L.b, 0.5 * p.expected, 1e-4 * (1 + p.expected)) << "u " << p.u << " v " << p.v;
    }
}

TEST(EnvironmentLight, RadianceIsContinuousAcrossPixelEdgesAndTheSeam) {
    // Neighbouring pixels differ by up to 7; nearest-pixel lookups would jump by that much.
    Image img(8, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x) img.at(x, y) = Spectrum(float((3 * x + 5 * y) % 8));
    const Light env = make_environment(Spectrum(1), img, Transform::rotate(40, {0.3f, 1, -0.2f}));
    const EnvironmentLight& e = std::get<EnvironmentLight>(env);
    const double h = 1e-4;  // each side of the edge, in u or v
    // The slope of the interpolation is at most 7 per pixel, i.e. 7 W per unit of u: across 2h
    // the change is at most 7 W 2h (0.0112 here), plus float rounding of the direction.
    const double bound = 7 * 8 * 2 * h * 1.05 + 1e-3;
    for (int yc = 0; yc < 4; ++yc)
        for (int xe = 0; xe <= 8; ++xe) {  // vertical pixel edges, xe = 0 and 8 being the seam
            const double v = (yc + 0.3) / 4, u = double(xe) / 8;
            const Vec3f a = e.to_world.vector(equirect_direction(u == 0 ? 1 - h : u - h, v));
            const Vec3f b = e.to_world.vector(equirect_direction(u == 1 ? h : u + h, v));
            EXPECT_LE(std::abs(Le_infinite(env, a).r - Le_infinite(env, b).r), bound) << "edge u = " << u << ", v = " << v;
        }
    for (int ye = 1; ye < 4; ++ye)  // horizontal pixel edges
        for (int xc = 0; xc < 8; ++xc) {
            const double u = (xc + 0.6) / 8, v = double(ye) / 4;
            const Vec3f a = e.to_world.vector(equirect_direction(u, v - h)), b = e.to_world.vector(equirect_direction(u, v + h));
            EXPECT_LE(std::abs(Le_infinite(env, a).r - Le_infinite(env, b).r), 7 * 4 * 2 * h * 1.05 + 1e-3) << "edge v = " << v;
        }
}

TEST(EnvironmentLight, BlackPixelNextToABrightOneIsLitAndSampled) {
    // One bright pixel (3, 1) on black: the neighbouring pixels receive radiance from it on their
    // sides facing it, so the sampling density must be positive there as well.
    Image img(8, 4);
    img.at(3, 1) = Spectrum(10);
    const Light env = make_environment(Spectrum(1), img, {});
    struct Probe { double u, v; };
    const Probe probes[] = {
        {4.25 / 8, 1.5 / 4},   // pixel (4, 1), left half: x = 3.75
        {2.75 / 8, 1.5 / 4},   // pixel (2, 1), right half
        {3.5 / 8, 2.25 / 4},   // pixel (3, 2), top half
        {4.2 / 8, 0.8 / 4},    // pixel (4, 0), diagonal neighbour
    };
    for (const Probe& p : probes) {
        const Vec3f w = equirect_direction(p.u, p.v);
        EXPECT_GT(Le_infinite(env, w).r, 0.0f) << "u " << p.u << " v " << p.v;
        EXPECT_GT(pdf_Li(env, Vec3f(0), w, {}, {}), 0.0f) << "u " << p.u << " v " << p.v;
    }
    // Two pixels away nothing arrives (and nothing needs to be sampled).
    EXPECT_EQ(Le_infinite(env, equirect_direction(5.5 / 8, 1.5 / 4)).r, 0.0f);
    // Every sample of the map lands where the density is positive and agrees with pdf_Li; a
    // direction with radiance is never one the sampler cannot produce (checked over a fine grid).
    for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 128; ++i) {
            const Vec3f w = equirect_direction((i + 0.5) / 128, (j + 0.5) / 64);
            if (Le_infinite(env, w).r > 0) {
                EXPECT_GT(pdf_Li(env, Vec3f(0), w, {}, {}), 0.0f) << i << ", " << j;
            }
        }
}

TEST(LightRobustness, DegenerateInputGivesZeroNotNaN) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    Image nan_img(4, 2, Spectrum(1));
    nan_img.at(1, 1) = Spectrum(nan, -1, infinity);
    std::vector<Case> bad = {
        {"collinear triangle", make_triangle_light({0, 0, 0}, {1, 1, 1}, {2, 2, 2}, Spectrum(1), false, 0), {0, 3, 0}},
        {"point triangle", make_triangle_light({1, 1, 1}, {1, 1, 1}, {1, 1, 1}, Spectrum(1), true, 0), {0, 0, 0}},
        {"NaN triangle", make_triangle_light({0, 0, 0}, {nan, 1, 1}, {2, 0, 2}, Spectrum(1), false, 0), {0, 3, 0}},
        {"triangle seen edge-on", make_triangle_light({-1, 0, -1}, {1, 0, -1}, {0, 0, 1}, Spectrum(1), false, 0), {-3, 0, 0}},
        {"triangle from its own vertex", make_triangle_light({-1, 0, -1}, {1, 0, -1}, {0, 0, 1}, Spectrum(1), false, 0), {-1, 0, -1}},
        {"zero-radius sphere", SphereLight{{0, 0, 0}, 0, Spectrum(1), 0}, {1, 0, 0}},
        {"sphere from its centre", SphereLight{{0, 0, 0}, 1, Spectrum(1), 0}, {0, 0, 0}},
        {"sphere from its surface", SphereLight{{0, 0, 0}, 1, Spectrum(1), 0}, {0, 1, 0}},
        {"point light at the reference", PointLight{{1, 1, 1}, Spectrum(1)}, {1, 1, 1}},
        {"zero-angle spot", make_spot({0, 0, 0}, {0, -1, 0}, 0, -1, Spectrum(1)), {0, -1, 0}},
        {"spot with zero direction", make_spot({0, 0, 0}, {0, 0, 0}, 30, -1, Spectrum(1)), {0, -1, 0}},
        {"black environment", make_environment(Spectrum(1), Image(4, 2), {}), {0, 0, 0}},
        {"environment with NaN/negative pixels", make_environment(Spectrum(1), nan_img, {}), {0, 0, 0}},
    };
    for (Case& c : bad) preprocess_light(c.light, Bounds3f{});  // empty bounds must be survivable too
    const float us[] = {0.0f, 0.5f, one_minus_epsilon, 0.25f, 0.999f};
    for (const Case& c : bad) {
        EXPECT_TRUE(light_power(c.light).is_valid()) << c.name;
        for (float a : us)
            for (float b : us) {
                const LightSample s = sample_Li(c.light, c.ref, {a, b});
                EXPECT_TRUE(std::isfinite(s.pdf_w) && s.pdf_w >= 0) << c.name << " pdf " << s.pdf_w;
                EXPECT_TRUE(s.radiance.is_valid()) << c.name;
                if (s.pdf_w > 0) {
                    EXPECT_TRUE(is_finite(s.wi) && is_finite(s.p_light) && is_finite(s.n_light)) << c.name;
                    const float p = pdf_Li(c.light, c.ref, s.wi, s.p_light, s.n_light);
                    EXPECT_TRUE(std::isfinite(p) && p >= 0) << c.name;
                }
                const EmitSample e = sample_Le(c.light, {a, b}, {b, a});
                EXPECT_TRUE(std::isfinite(e.pdf_pos_a) && std::isfinite(e.pdf_dir_w) && e.Le.is_valid()) << c.name;
                if (e.pdf_pos_a > 0 && e.pdf_dir_w > 0) {
                    EXPECT_TRUE(is_finite(e.ray.o) && is_finite(e.ray.d)) << c.name;
                }
            }
    }
    // Zero-area triangles never sample and report zero power.
    for (int i = 0; i < 3; ++i) {
        const auto& t = std::get<TriangleLight>(bad[size_t(i)].light);
        EXPECT_EQ(t.area, 0.0f) << bad[size_t(i)].name;
        EXPECT_EQ(light_power(bad[size_t(i)].light), Spectrum(0)) << bad[size_t(i)].name;
        EXPECT_EQ(sample_Li(bad[size_t(i)].light, {0, 3, 0}, {0.3f, 0.3f}).pdf_w, 0.0f);
    }
    // Edge-on: every sampled point is seen at cos = 0, so no sample has a density.
    EXPECT_EQ(sample_Li(bad[3].light, bad[3].ref, {0.3f, 0.6f}).pdf_w, 0.0f);
    // Non-finite environment pixels are dropped: the light stays finite and its power positive.
    EXPECT_GT(light_power(bad.back().light).r, 0.0f);
    EXPECT_EQ(light_power(bad[bad.size() - 2].light), Spectrum(0));
}

// The path tracer skips the 2-D number of a light that does not read it (a delta light,
// light_uses_position_sample false): sound only if no value changes the sample, checked bit for
// bit. The control: the lights said to read it see their samples move.
TEST(LightConsistency, SkippedPositionSampleIsNeverRead) {
    for (const Case& c : cases()) {
        Pcg32 rng(test_seed(34), 0);
        int moved = 0;
        for (int k = 0; k < 2000; ++k) {
            const Vec2f u{rng.next_float(), rng.next_float()};
            const Vec2f u2{rng.next_float(), rng.next_float()};
            const LightSample a = sample_Li(c.light, c.ref, u), b = sample_Li(c.light, c.ref, u2);
            const bool same = a.wi == b.wi && a.p_light == b.p_light && a.pdf_w == b.pdf_w && a.distance == b.distance &&
                              a.radiance.r == b.radiance.r && a.radiance.g == b.radiance.g && a.radiance.b == b.radiance.b;
            moved += same ? 0 : 1;
        }
        if (light_uses_position_sample(c.light)) {
            EXPECT_GT(moved, 0) << c.name << ": the control saw no effect";
        } else {
            EXPECT_EQ(moved, 0) << c.name << ": says it does not read u";
        }
    }
}
