// Power and irradiance of every light type against independent numbers: light_power against a
// numerical integral of the emitted radiance (within 1%; environment maps within 0.01%), the
// emission estimator E[Le |cos| / (pdf_pos pdf_dir)] of sample_Le against light_power, and the
// direct-lighting estimator E[L cos / pdf] of sample_Li against closed-form irradiance (within 3
// standard errors).
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include "light_test_util.h"
#include "lights/light_sampler.h"
#include "stat/chi2.h"
#include "test_images.h"

using namespace neumann;
using namespace neumann::test;

namespace {

Bounds3f scene_bounds() {
    Bounds3f b;
    b.extend(Vec3f(-2, 0, -1));
    b.extend(Vec3f(2, 3, 1.5f));
    return b;
}

// Midpoint rule over (theta, phi) in world coordinates, not aligned with any image: returns the
// integrals of Le and of Le * max(0, dot(w, n_k)) for the given normals.
struct SphereIntegrals {
    double le = 0;
    std::vector<double> le_cos;
};
SphereIntegrals integrate_env(const Light& env, const std::vector<Vec3f>& normals, int n_theta = 768) {
    const int n_phi = 2 * n_theta;
    SphereIntegrals r;
    r.le_cos.assign(normals.size(), 0.0);
    const double dt = k_pi / n_theta, dp = 2 * k_pi / n_phi;
    for (int i = 0; i < n_theta; ++i) {
        const double theta = (i + 0.5) * dt, st = std::sin(theta), ct = std::cos(theta);
        for (int j = 0; j < n_phi; ++j) {
            const double phi = (j + 0.5) * dp;
            const Vec3f w(float(st * std::cos(phi)), float(st * std::sin(phi)), float(ct));
            const double le = Le_infinite(env, w).luminance() * st * dt * dp;
            r.le += le;
            for (size_t k = 0; k < normals.size(); ++k) r.le_cos[k] += le * std::max(0.0f, dot(w, normals[k]));
        }
    }
    return r;
}

// Irradiance at a point below the corner of a parallel rectangle a x b at height c, radiance L
// (form factor from a differential area to a parallel rectangle, normal through a corner).
double corner_irradiance(double L, double a, double b, double c) {
    const double x = a / c, y = b / c, sx = std::sqrt(1 + x * x), sy = std::sqrt(1 + y * y);
    const double form_factor = (x / sx * std::atan(y / sx) + y / sy * std::atan(x / sy)) / (2 * k_pi);
    return k_pi * L * form_factor;
}

// Direct-lighting estimate of irradiance at ref with normal n from one light: mean of
// L cos+ / pdf_w over sample_Li, with its standard error.
MeanSe irradiance_estimate(const Light& light, const Vec3f& ref, const Vec3f& n, int samples, uint64_t seed) {
    Pcg32 rng(test_seed(seed), 0);
    MeanSe m;
    for (int k = 0; k < samples; ++k) {
        const LightSample s = sample_Li(light, ref, {rng.next_float(), rng.next_float()});
        if (!(s.pdf_w > 0)) { m.add(0); continue; }
        m.add(s.radiance.luminance() * std::max(0.0f, dot(s.wi, n)) / s.pdf_w);
    }
    return m;
}

// |estimate - expected| within 3 standard errors, where the error may include the stated accuracy
// of a numerical reference; and the estimate is precise enough for the comparison to mean something.
// Estimators whose terms are constant up to float rounding (the cosine cancels) get a relative
// allowance of 1e-6 instead of a standard error of nearly zero.
void expect_within_3se(const MeanSe& m, double expected, double reference_rel_err, const std::string& what,
                       double max_rel_se = 0.01) {
    const double se = std::sqrt(sqr(m.se()) + sqr(reference_rel_err * expected) + sqr(1e-6 * expected));
    EXPECT_LE(std::abs(m.mean() - expected), 3 * se) << what << ": estimate " << m.mean() << " +- " << m.se() << ", expected " << expected;
    EXPECT_LT(m.se(), max_rel_se * expected) << what << ": too noisy to test";
    std::printf("  %-46s estimate %.6g +- %.2g, expected %.6g (%+.2f se)\n", what.c_str(), m.mean(), m.se(), expected,
                (m.mean() - expected) / std::max(1e-30, se));
}

}  // namespace

TEST(LightPower, MatchesNumericalIntegralOfEmission) {
    // Area lights: area (double precision) x integral over directions of L_emitted |cos|.
    const Vec3f pts[3] = {{-0.5f, 1, -0.3f}, {0.6f, 1.2f, -0.4f}, {0.1f, 0.9f, 0.7f}};
    for (bool two_sided : {false, true}) {
        const Light tri = make_triangle_light(pts[0], pts[1], pts[2], Spectrum(3, 2, 1), two_sided, 0);
        const Vec3f n = std::get<TriangleLight>(tri).n;
        const double area = 0.5 * length(cross(Vec3d(pts[1]) - Vec3d(pts[0]), Vec3d(pts[2]) - Vec3d(pts[0])));
        const double per_area = integrate_sphere([&](Vec3f w) { return double(L_emitted(tri, n, w).luminance()) * std::abs(dot(w, n)); });
        const double numeric = area * per_area;
        EXPECT_NEAR(light_power(tri).luminance(), numeric, 0.01 * numeric) << "two-sided " << two_sided;
    }
    for (bool two_sided : {false, true}) {
        const SphereLight s{{1, 2, 3}, 0.7f, Spectrum(2, 2, 2), 0, two_sided};
        // Surface area by the midpoint rule in (theta, phi); emission per area at a tilted point.
        double area = 0;
        const int nt = 400;
        for (int i = 0; i < nt; ++i) area += std::sin((i + 0.5) * k_pi / nt) * (k_pi / nt) * 2 * k_pi * sqr(double(s.radius));
        const Vec3f n = normalize(Vec3f(0.3f, -0.8f, 0.5f));
        const double per_area = integrate_sphere([&](Vec3f w) { return double(s.L_emitted(n, w).luminance()) * std::abs(dot(w, n)); });
        EXPECT_NEAR(light_power(s).luminance(), area * per_area, 0.01 * area * per_area) << "two-sided " << two_sided;
    }
    // Point and spot: integral of the intensity over the sphere, read off sample_Li at distance 1.
    auto intensity_integral = [](const Light& l, const Vec3f& pos) {
        return integrate_sphere([&](Vec3f w) { return double(sample_Li(l, pos + w, {0.5f, 0.5f}).radiance.luminance()); });
    };
    const Light point = PointLight{{1, 2, 3}, Spectrum(5, 4, 3)};
    EXPECT_NEAR(light_power(point).luminance(), intensity_integral(point, {1, 2, 3}), 0.01 * light_power(point).luminance());
    for (auto [angle, start] : {std::pair{30.0f, -1.0f}, {45.0f, 20.0f}, {10.0f, 9.0f}, {120.0f, 10.0f}}) {
        const Light spot = make_spot({0, 3, 0}, {0.3f, -1, 0.2f}, angle, start, Spectrum(10, 8, 6));
        const double numeric = intensity_integral(spot, {0, 3, 0});
        EXPECT_NEAR(light_power(spot).luminance(), numeric, 0.01 * numeric) << "spot " << angle << " / " << start;
    }
    // Directional: irradiance times the area of the disk covering the bounding sphere.
    Light dir = DirectionalLight{normalize(Vec3f(1, -2, 0.5f)), Spectrum(2), {}, 1};
    preprocess_light(dir, scene_bounds());
    const double r = length(scene_bounds().hi - scene_bounds().center());
    EXPECT_NEAR(light_power(dir).luminance(), 2 * k_pi * r * r, 1e-5 * 2 * k_pi * r * r);
    // Environment: pi R^2 times the integral of Le over the sphere (midpoint grid in world space).
    std::vector<Light> envs = {make_environment(Spectrum(0.7f), Image{}, {}),
                               make_environment(Spectrum(1), bright_spot_image(), Transform::rotate(30, {1, 1, 0})),
                               make_environment(Spectrum(2, 1, 0.5f), gradient_image(), {})};
    if (auto studio = studio_image()) envs.push_back(make_environment(Spectrum(1), *studio, Transform::rotate(-70, {0, 1, 0})));
    for (Light& env : envs) {
        preprocess_light(env, scene_bounds());
        const double numeric = integrate_env(env, {}, 512).le * k_pi * r * r;
        // The quadrature is good to about 5e-5 here; the integral of the interpolated map differs
        // from the sum over pixels (piecewise-constant radiance) by 2e-4 to 4e-4 on these maps, so
        // 1e-4 tells whether power() integrates what Le_infinite returns.
        EXPECT_NEAR(light_power(env).luminance(), numeric, 1e-4 * numeric);
        std::printf("  environment power %.6g, numerical %.6g (%+.3f%%)\n", light_power(env).luminance(), numeric,
                    100 * (light_power(env).luminance() / numeric - 1));
    }
}

// light_power is what sample_Le delivers: E[Le |cos| / (pdf_pos pdf_dir)] over emitted rays.
TEST(LightPower, EqualsTheEmissionEstimator) {
    std::vector<std::pair<std::string, Light>> lights = {
        {"triangle", make_triangle_light({-0.5f, 1, -0.3f}, {0.6f, 1.2f, -0.4f}, {0.1f, 0.9f, 0.7f}, Spectrum(3), false, 0)},
        {"triangle two-sided", make_triangle_light({-0.5f, 1, -0.3f}, {0.6f, 1.2f, -0.4f}, {0.1f, 0.9f, 0.7f}, Spectrum(3), true, 0)},
        {"sphere", SphereLight{{1, 2, 3}, 0.7f, Spectrum(2), 0}},
        {"sphere two-sided", SphereLight{{1, 2, 3}, 0.7f, Spectrum(2), 0, true}},
        {"point", PointLight{{1, 2, 3}, Spectrum(5)}},
        {"spot 45/20", make_spot({0, 3, 0}, {0.3f, -1, 0.2f}, 45, 20, Spectrum(10))},
        {"directional", DirectionalLight{normalize(Vec3f(1, -2, 0.5f)), Spectrum(2), {}, 1}},
        {"environment constant", make_environment(Spectrum(0.7f), Image{}, {})},
        {"environment bright spot", make_environment(Spectrum(1), bright_spot_image(), Transform::rotate(30, {1, 1, 0}))},
        {"environment gradient", make_environment(Spectrum(2, 1, 0.5f), gradient_image(), {})},
    };
    for (auto& [name, light] : lights) {
        preprocess_light(light, scene_bounds());
        Pcg32 rng(test_seed(41), 0);
        MeanSe m;
        for (int k = 0; k < 50000; ++k) {
            // Drawn in statements of their own: a call's arguments are evaluated in no fixed order.
            const Vec2f u_pos{rng.next_float(), rng.next_float()};
            const Vec2f u_dir{rng.next_float(), rng.next_float()};
            const EmitSample e = sample_Le(light, u_pos, u_dir);
            if (!(e.pdf_pos_a > 0 && e.pdf_dir_w > 0)) { m.add(0); continue; }
            const float cos_w = e.delta_pos ? 1.0f : std::abs(dot(e.n_light, e.ray.d));
            m.add(e.Le.luminance() * cos_w / (e.pdf_pos_a * e.pdf_dir_w));
        }
        const double power = light_power(light).luminance();
        expect_within_3se(m, power, 0, "sample_Le power, " + name);
    }
}

TEST(LightIrradiance, DirectLightingEstimatorMatchesClosedForms) {
    const Vec3f up(0, 1, 0);
    // Delta lights: one sample is the answer, I cos / d^2 (times the falloff) or E cos.
    {
        const Light point = PointLight{{0.5f, 2, -0.3f}, Spectrum(5)};
        const Vec3f ref(0.1f, 0, 0.2f), d = Vec3f(0.5f, 2, -0.3f) - ref;
        const LightSample s = sample_Li(point, ref, {0.3f, 0.7f});
        const float expected = 5 * dot(normalize(d), up) / length_squared(d);
        EXPECT_NEAR(s.radiance.r * dot(s.wi, up), expected, 1e-5f * expected);
        // A spot at 25 degrees off its axis, inside a 20..30 degree smoothstep.
        const Light spot = make_spot({0, 2, 0}, {0, -1, 0}, 30, 20, Spectrum(8));
        const float off = radians(25);
        const Vec3f sref(2 * std::tan(off), 0, 0);
        const float c = std::cos(off), t = (c - std::cos(radians(30))) / (std::cos(radians(20)) - std::cos(radians(30)));
        const float falloff = t * t * (3 - 2 * t);
        const float dist2 = length_squared(Vec3f(0, 2, 0) - sref);
        const LightSample ss = sample_Li(spot, sref, {0.5f, 0.5f});
        EXPECT_NEAR(ss.radiance.r * dot(ss.wi, up), 8 * falloff * c / dist2, 1e-5f);
        EXPECT_EQ(sample_Li(spot, {3, 0, 0}, {0.5f, 0.5f}).radiance, Spectrum(0));  // 56 degrees: outside
        Light dir = DirectionalLight{normalize(Vec3f(1, -2, 0.5f)), Spectrum(2), {}, 1};
        preprocess_light(dir, scene_bounds());
        const LightSample sd = sample_Li(dir, ref, {0.5f, 0.5f});
        EXPECT_NEAR(sd.radiance.r * dot(sd.wi, up), 2 * dot(-normalize(Vec3f(1, -2, 0.5f)), up), 1e-6f);
    }
    // A 2 x 3 rectangle of two triangles at height 0.7, facing down, chosen by the light sampler;
    // the point below it is off-centre, so the closed form sums four corner rectangles.
    {
        const float x0 = -1, x1 = 1, z0 = -1, z1 = 2, h = 0.7f, L = 1.5f;
        std::vector<Light> quad = {make_triangle_light({x0, h, z0}, {x1, h, z0}, {x1, h, z1}, Spectrum(L), false, 0),
                                   make_triangle_light({x0, h, z0}, {x1, h, z1}, {x0, h, z1}, Spectrum(L), false, 1)};
        LightSampler sampler;
        sampler.build(quad);
        const Vec3f ref(0.3f, 0, -0.2f);
        double expected = 0;
        for (float xc : {x0, x1})
            for (float zc : {z0, z1}) expected += corner_irradiance(L, std::abs(xc - ref.x), std::abs(zc - ref.z), h);
        Pcg32 rng(test_seed(42), 0);
        MeanSe m;
        for (int k = 0; k < 100000; ++k) {
            float prob = 0;
            const int i = sampler.sample(rng.next_float(), prob);
            const LightSample s = sample_Li(quad[size_t(i)], ref, {rng.next_float(), rng.next_float()});
            m.add(s.pdf_w > 0 ? s.radiance.r * std::max(0.0f, dot(s.wi, up)) / (s.pdf_w * prob) : 0.0);
        }
        expect_within_3se(m, expected, 0, "rectangle emitter, off-centre");
        // Seen from above, the one-sided emitter sends nothing.
        EXPECT_EQ(irradiance_estimate(quad[0], {0.3f, 2, -0.2f}, -up, 1000, 43).mean(), 0.0);
    }
    // Sphere light facing the surface: pi L (r / d)^2, near and far.
    for (float d : {1.5f, 10.0f}) {
        const Light s = SphereLight{{0.2f, d, -0.1f}, 1, Spectrum(2), 0};
        expect_within_3se(irradiance_estimate(s, {0.2f, 0, -0.1f}, up, 40000, 44 + uint64_t(d)), k_pi * 2 / (d * d), 0,
                          "sphere light at d = " + std::to_string(d) + " r");
    }
    // Inside a two-sided sphere the radiance is L from every direction: pi L for any normal, from
    // any point; a one-sided sphere sends nothing inward.
    for (const Vec3f& n : {up, normalize(Vec3f(0.6f, 0.3f, -0.7f))}) {
        const Light s = SphereLight{{0.2f, 1, -0.1f}, 1, Spectrum(2), 0, true};
        expect_within_3se(irradiance_estimate(s, {0.5f, 0.6f, 0.3f}, n, 40000, 47), k_pi * 2, 0, "two-sided sphere from inside");
        const Light one = SphereLight{{0.2f, 1, -0.1f}, 1, Spectrum(2), 0};
        EXPECT_EQ(irradiance_estimate(one, {0.5f, 0.6f, 0.3f}, n, 1000, 48).mean(), 0.0);
    }
    // Environment: constant L gives pi L for any normal; images against a quadrature reference.
    const std::vector<Vec3f> normals = {up, normalize(Vec3f(0.6f, 0.3f, -0.7f))};
    expect_within_3se(irradiance_estimate(make_environment(Spectrum(0.7f), Image{}, {}), Vec3f(0), normals[1], 40000, 45),
                      k_pi * 0.7, 0, "constant environment");
    std::vector<std::pair<std::string, Light>> envs = {
        {"bright spot, rotated", make_environment(Spectrum(1), bright_spot_image(), Transform::rotate(30, {1, 1, 0}))},
        {"gradient", make_environment(Spectrum(2, 1, 0.5f), gradient_image(), {})}};
    if (auto studio = studio_image()) envs.push_back({"studio", make_environment(Spectrum(1), *studio, Transform::rotate(-70, {0, 1, 0}))});
    for (auto& [name, env] : envs) {
        // The world-space midpoint grid is accurate to about 0.1% on these 64 x 32 maps.
        const SphereIntegrals ref = integrate_env(env, normals);
        for (size_t k = 0; k < normals.size(); ++k)
            // The tilted normal faces away from the bright spot: sampling by radiance alone is noisier.
            expect_within_3se(irradiance_estimate(env, Vec3f(0), normals[k], 40000, 46 + k), ref.le_cos[k], 1e-3,
                              "environment " + name + ", normal " + std::to_string(k), 0.025);
    }
}

// The real-image cases must not vanish quietly: a file that is there but broken fails, and under
// NEU_REQUIRE_SCENES=1 (CI, which has the shared data) so does a missing one.
TEST(SharedData, BrokenEnvironmentMapIsAFailureNotASkip) {
    static const std::string path = std::filesystem::temp_directory_path().string() + "/neu_broken_" + std::to_string(::getpid()) + ".hdr";
    std::ofstream(path, std::ios::binary) << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 32 +X 64\n\x02\x02";  // cut off
    EXPECT_NONFATAL_FAILURE(EXPECT_FALSE(env_map_64x32(path)), "does not read as an RGBE map");
    std::filesystem::remove(path);
}

TEST(SharedData, MissingFileFailsOnlyWhenRequired) {
    const char* before = std::getenv("NEU_REQUIRE_SCENES");
    const std::string saved = before ? before : "";
    ::unsetenv("NEU_REQUIRE_SCENES");
    EXPECT_FALSE(shared_file_present("/nonexistent/neu/studio.hdr"));  // no failure: a skip
    ::setenv("NEU_REQUIRE_SCENES", "1", 1);
    EXPECT_NONFATAL_FAILURE(EXPECT_FALSE(shared_file_present("/nonexistent/neu/studio.hdr")), "shared test data missing");
    EXPECT_NONFATAL_FAILURE(EXPECT_FALSE(env_map_64x32("/nonexistent/neu/studio.hdr")), "shared test data missing");
    if (before) ::setenv("NEU_REQUIRE_SCENES", saved.c_str(), 1); else ::unsetenv("NEU_REQUIRE_SCENES");
}
