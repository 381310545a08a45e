// Analytic scenes with closed-form answers (docs/TESTING.md): the white furnace, a closed
// emitting box and a closed two-sided emitting sphere (depth-truncated Neumann series), a diffuse plane under a point light and under a
// large rectangular emitter, and an emitter seen directly.
#include "render_helpers.h"
#include "stat/ggx_reference.h"

using namespace neumann;
using namespace neumann::test;

namespace {

std::string furnace_scene(const std::string& material, int res = 32) {
    return R"({
      "camera": {"position": [0, 0, 4], "look_at": [0, 0, 0], "fov": 40, "resolution": [)" + std::to_string(res) + "," +
           std::to_string(res) + R"(]},
      "sampler": {"type": "independent"},
      "materials": {"m": )" + material + R"(},
      "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"}],
      "lights": [{"type": "environment", "radiance": [1, 1, 1]}]
    })";
}

// Pixel centres well inside (or well outside) the sphere's image for the furnace camera.
bool on_sphere(int x, int y, int res) {
    float half = std::tan(radians(20.0f));
    float px = (2 * (float(x) + 0.5f) / float(res) - 1) * half, py = (1 - 2 * (float(y) + 0.5f) / float(res)) * half;
    // Angular radius of a unit sphere seen from distance 4: sin = 1/4.
    float r_img = std::tan(std::asin(0.25f));
    return std::sqrt(px * px + py * py) < 0.8f * r_img;
}
bool off_sphere(int x, int y, int res) {
    float half = std::tan(radians(20.0f));
    float px = (2 * (float(x) + 0.5f) / float(res) - 1) * half, py = (1 - 2 * (float(y) + 0.5f) / float(res)) * half;
    return std::sqrt(px * px + py * py) > 1.3f * std::tan(std::asin(0.25f));
}

}  // namespace

TEST(Furnace, DiffuseSphereShowsItsAlbedo) {
    for (float albedo : {0.5f, 0.8f}) {
        auto scene = scene_from_json(furnace_scene(R"({"type": "diffuse", "albedo": )" + std::to_string(albedo) + "}"));
        ASSERT_TRUE(scene);
        Estimate on = region_estimate(scene, "path", 8, 16, 16, [](int x, int y) { return on_sphere(x, y, 32); });
        expect_agrees(on, albedo, 0.004, "diffuse sphere");
        Estimate off = region_estimate(scene, "path", 2, 16, 4, [](int x, int y) { return off_sphere(x, y, 32); });
        EXPECT_NEAR(off.mean, 1.0, 1e-6) << "background must be exactly the environment";
    }
}

TEST(Furnace, SmoothGlassAndMirrorAreLossless) {
    // Albedo-1 objects in a uniform environment: every pixel is 1 (docs/TESTING.md). Glass takes many
    // internal bounces, so the depth is generous; Russian roulette keeps it unbiased.
    for (const char* m : {R"({"type": "dielectric", "ior": 1.5})", R"({"type": "mirror"})"}) {
        auto scene = scene_from_json(furnace_scene(m));
        ASSERT_TRUE(scene);
        Estimate on = region_estimate(scene, "path", 8, 64, 12, [](int x, int y) { return on_sphere(x, y, 32); });
        expect_agrees(on, 1.0, 0.004, m);
    }
}

TEST(Furnace, RoughConductorMatchesItsDirectionalAlbedo) {
    // F = 1 rough conductor: a convex sphere under a uniform environment shows exactly the BSDF's
    // directional albedo at each pixel (single scattering loses energy at high roughness, so the
    // expected value is not 1). The albedo comes from the textbook GGX model (Walter et al. 2007
    // D, Heitz 2014 height-correlated G2) by the double-precision quadrature of stat/ggx_reference.h,
    // which calls no project code: an error in our D, G2 or Jacobian moves only the rendered side.
    auto scene = scene_from_json(furnace_scene(R"({"type": "conductor", "roughness": 0.3, "reflectance": 1})", 33));
    ASSERT_TRUE(scene);
    // The centre pixel sees the sphere at normal incidence; average the albedo over a small disc.
    auto centre = [](int x, int y) { return std::abs(x - 16) <= 1 && std::abs(y - 16) <= 1; };
    Estimate e = region_estimate(scene, "path", 256, 16, 16, centre);
    // The 3x3 centre pixels see wo within ~1.5 degrees of the normal, where E is flat (even in theta_o:
    // E(cos 1.5 deg) is 3e-5 below E(1) at alpha 0.3, a hundredth of the largest SE the test accepts).
    const double alpha = 0.3;  // "roughness" is GGX alpha (scene_file/materials_reader.cpp)
    const double expected = neumann::stat::ggx::albedo(1.0, alpha);
    EXPECT_NEAR(neumann::stat::ggx::albedo(std::cos(1.5 * neumann::stat::ggx::pi / 180), alpha), expected, 1e-4);
    EXPECT_LT(expected, 0.9);  // 0.877: visibly below 1, so a lossless result fails
    expect_agrees(e, expected, 0.004, "rough conductor");
}

TEST(ClosedBox, NeumannSeriesTruncatedAtMaxDepth) {
    // Inside a closed box whose walls emit Le and reflect rho everywhere, radiance is
    // Le * sum_{k=0..n} rho^k for max depth n (docs/TESTING.md); catches depth off-by-one and RR bias.
    const float Le = 0.5f, rho = 0.6f;
    auto scene = scene_from_json(closed_emitting_box_json(Le, rho));
    ASSERT_TRUE(scene);
    for (int n : {0, 1, 2, 5}) {
        double expected = Le * (1 - std::pow(double(rho), n + 1)) / (1 - rho);
        Estimate e = region_estimate(scene, "path", 16, n, 16, [](int, int) { return true; });
        expect_agrees(e, expected, 0.004, "closed box depth " + std::to_string(n));
        // The neighbouring depths differ by Le rho^(n+1) >= 0.1 * expected: a test at this SE tells them apart.
        EXPECT_GT(std::abs(e.mean - Le * (1 - std::pow(double(rho), n + 2)) / (1 - rho)), 6 * e.se) << "depth " << n;
    }
}

TEST(ClosedSphere, TwoSidedWallGivesTheTruncatedNeumannSeries) {
    // The closed box's series inside a two-sided emitting sphere: the camera sees the inner side,
    // light sampling picks points on it by area, and BSDF-sampled rays find it from inside.
    const float Le = 0.5f, rho = 0.6f;
    auto scene = scene_from_json(closed_emitting_sphere_json(Le, rho));
    ASSERT_TRUE(scene);
    for (int n : {0, 1, 2, 5}) {
        double expected = Le * (1 - std::pow(double(rho), n + 1)) / (1 - rho);
        Estimate e = region_estimate(scene, "path", 16, n, 16, [](int, int) { return true; });
        expect_agrees(e, expected, 0.004, "closed sphere depth " + std::to_string(n));
        EXPECT_GT(std::abs(e.mean - Le * (1 - std::pow(double(rho), n + 2)) / (1 - rho)), 6 * e.se) << "depth " << n;
    }
}

TEST(ClosedSphere, OneSidedWallIsBlackFromInsideAndUnchangedOutside) {
    // Outward-only emission: from inside nothing reaches the camera at any depth (the wall lights
    // only the outside); from outside the sphere shows its radiance, two-sided or not.
    auto inside = scene_from_json(closed_emitting_sphere_json(0.5f, 0.6f, false));
    ASSERT_TRUE(inside);
    for (int n : {0, 2}) {
        const Image img = render(inside, "path", 4, 1, n).image;
        for (const Spectrum& v : img.pixels) EXPECT_TRUE(v.is_black()) << "depth " << n;
    }
    for (bool two_sided : {false, true}) {
        auto outside = scene_from_json(R"({"camera": {"position": [0, 0, 4], "look_at": [0, 0, 0], "fov": 5, "resolution": [8, 8]},
          "shapes": [{"type": "sphere", "radius": 1, "emission": [3, 2, 1], "two_sided": )" + std::string(two_sided ? "true" : "false") + "}]}");
        ASSERT_TRUE(outside);
        for (const Spectrum& v : render(outside, "path", 4, 1, 0).image.pixels) {
            EXPECT_FLOAT_EQ(v.r, 3); EXPECT_FLOAT_EQ(v.g, 2); EXPECT_FLOAT_EQ(v.b, 1);
        }
    }
}

TEST(DirectLighting, DiffusePlaneUnderPointLight) {
    // L = rho / pi * I cos(theta) / d^2 at the floor point the camera looks at (narrow field of view).
    const float rho = 0.5f, I = 10.0f, h = 2.0f, off = 1.5f;
    auto scene = scene_from_json(R"({
      "camera": {"position": [0, 1, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 0.5, "resolution": [8, 8]},
      "sampler": {"type": "independent"},
      "materials": {"floor": {"type": "diffuse", "albedo": 0.5}},
      "shapes": [{"type": "quad", "material": "floor", "vertices": [[-5, 0, -5], [-5, 0, 5], [5, 0, 5], [5, 0, -5]]}],
      "lights": [{"type": "point", "position": [1.5, 2, 0], "intensity": 10}]
    })");
    ASSERT_TRUE(scene);
    const double d2 = double(h) * h + double(off) * off;
    const double expected = rho / pi * I * (h / std::sqrt(d2)) / d2;
    Estimate e = region_estimate(scene, "path", 4, 1, 4, [](int, int) { return true; });
    EXPECT_NEAR(e.mean, expected, 2e-3 * expected) << "point light is deterministic up to pixel jitter";
}

TEST(DirectLighting, DiffusePlaneUnderLargeSquareEmitter) {
    // Irradiance below the centre of a square emitter of half-size a at height h (radiance L):
    // E = 4 L * pi * F_corner(a, a, h), with the differential-area-to-parallel-rectangle form factor
    // F = 1/(2 pi) [ x/sqrt(1+x^2) atan(y/sqrt(1+x^2)) + y/sqrt(1+y^2) atan(x/sqrt(1+y^2)) ], x = y = a/h.
    const double a = 1.0, h = 1.0, L = 2.0, rho = 0.7;
    double x = a / h, y = a / h;
    double F = 1 / (2 * M_PI) * (x / std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) +
                                 y / std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y)));
    double E = 4 * L * M_PI * F;
    double expected = rho / M_PI * E;
    auto scene = scene_from_json(R"({
      "camera": {"position": [0, 0.5, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 0.5, "resolution": [8, 8]},
      "sampler": {"type": "independent"},
      "materials": {"floor": {"type": "diffuse", "albedo": 0.7}, "black": {"type": "diffuse", "albedo": 0}},
      "shapes": [
        {"type": "quad", "material": "floor", "vertices": [[-20, 0, -20], [-20, 0, 20], [20, 0, 20], [20, 0, -20]]},
        {"type": "quad", "material": "black", "emission": 2, "vertices": [[-1, 1, -1], [1, 1, -1], [1, 1, 1], [-1, 1, 1]]}
      ]
    })");
    ASSERT_TRUE(scene);
    Estimate e = region_estimate(scene, "path", 64, 1, 16, [](int, int) { return true; });
    expect_agrees(e, expected, 0.004, "square emitter");
}

TEST(DirectLighting, EmitterSeenDirectlyShowsItsRadianceOnItsFrontOnly) {
    const std::string shapes = R"("shapes": [{"type": "quad", "emission": [3, 2, 1], "vertices": [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]}])";
    auto front = scene_from_json(R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov": 10, "resolution": [8, 8]}, )" + shapes + "}");
    auto back = scene_from_json(R"({"camera": {"position": [0, 0, -3], "look_at": [0, 0, 0], "fov": 10, "resolution": [8, 8]}, )" + shapes + "}");
    ASSERT_TRUE(front && back);
    Image f = render(front, "path", 4, 1, 0).image, b = render(back, "path", 4, 1, 0).image;
    for (const Spectrum& v : f.pixels) { EXPECT_FLOAT_EQ(v.r, 3); EXPECT_FLOAT_EQ(v.g, 2); EXPECT_FLOAT_EQ(v.b, 1); }
    for (const Spectrum& v : b.pixels) EXPECT_TRUE(v.is_black());
}

// A diffuse plane of albedo 0.5 under a uniform environment of radiance 1 reflects 0.5 in every
// direction; an orthographic camera sees it in every pixel. The integrators that join light paths
// to the camera cannot use an orthographic one and say so (integrators/registry.h).
TEST(OrthographicCamera, PathTracerSeesTheDiffusePlaneUnderUniformLightAndJoiningIntegratorsRefuse) {
    auto scene = scene_from_json(R"({
      "camera": {"type": "orthographic", "position": [0.3, 0.2, 4], "look_at": [0.3, 0.2, 0], "extent": 2, "resolution": [16, 8]},
      "sampler": {"type": "independent"},
      "materials": {"m": {"type": "diffuse", "albedo": 0.5}},
      "shapes": [{"type": "quad", "material": "m", "vertices": [[-5, -5, 0], [5, -5, 0], [5, 5, 0], [-5, 5, 0]]}],
      "lights": [{"type": "environment", "radiance": [1, 1, 1]}]
    })");
    ASSERT_TRUE(scene);
    ASSERT_TRUE(scene.scene->camera.is_orthographic());
    Estimate e = region_estimate(scene, "path", 8, 4, 12, [](int, int) { return true; });
    expect_agrees(e, 0.5, 0.004, "orthographic view of the plane");
    for (const char* name : {"light", "bdpt", "vcm", "bpm", "pssmlt", "mmlt", "erpt"})
        EXPECT_NE(camera_support_error(name, scene.scene->camera), "") << name;
    for (const char* name : {"path", "photon", "sppm", "vpl", "ao"}) EXPECT_EQ(camera_support_error(name, scene.scene->camera), "") << name;
    EXPECT_EQ(camera_support_error("bdpt", Camera(CameraDesc{})), "");
}
