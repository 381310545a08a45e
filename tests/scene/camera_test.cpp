// Camera conventions and the importance functions light tracing relies on.
#include <gtest/gtest.h>

#include "math/frame.h"
#include "math/rng.h"
#include "scene/camera.h"
#include "stat/seed.h"

using namespace neumann;

namespace {
CameraDesc desc(float aperture = 0) {
    CameraDesc d;
    d.position = {0, 0, 0};
    d.look_at = {0, 0, -1};
    d.up = {0, 1, 0};
    d.fov_deg = 60;
    d.width = 64;
    d.height = 32;
    d.aperture_radius = aperture;
    d.focus_distance = 3;
    return d;
}
}  // namespace

TEST(Camera, RightHandedAndFovAcrossTheShorterSide) {
    Camera cam(desc());
    // Looking down -z with up +y, +x is to the right of the image.
    Ray right = cam.generate_ray({63.999f, 16}, {0.5f, 0.5f});
    EXPECT_GT(right.d.x, 0);
    Ray top = cam.generate_ray({32, 0}, {0.5f, 0.5f});
    EXPECT_GT(top.d.y, 0);
    // The shorter side (height 32) spans the full 60 degrees.
    Ray t = cam.generate_ray({32, 0}, {0.5f, 0.5f}), b = cam.generate_ray({32, 32}, {0.5f, 0.5f});
    EXPECT_NEAR(degrees(safe_acos(dot(t.d, b.d))), 60.0f, 1e-3f);
}

TEST(Camera, RasterOfInvertsGenerateRay) {
    for (float aperture : {0.0f, 0.2f}) {
        Camera cam(desc(aperture));
        Pcg32 rng(3, 4);
        for (int i = 0; i < 1000; ++i) {
            Vec2f raster{rng.next_float() * 64, rng.next_float() * 32};
            Ray r = cam.generate_ray(raster, {rng.next_float(), rng.next_float()});
            Vec2f back;
            ASSERT_TRUE(cam.raster_of(r.o, r.d, back));
            EXPECT_NEAR(back.x, raster.x, 2e-3f);
            EXPECT_NEAR(back.y, raster.y, 2e-3f);
        }
    }
}

TEST(Camera, ThinLensFocusesOnItsFocusPlane) {
    Camera cam(desc(0.3f));
    // All lens samples of one raster position meet on the plane z = -focus_distance.
    Vec3f first;
    for (int i = 0; i < 16; ++i) {
        Ray r = cam.generate_ray({20.5f, 10.5f}, {float(i % 4) / 4 + 0.1f, float(i / 4) / 4 + 0.1f});
        float t = (-3 - r.o.z) / r.d.z;
        Vec3f p = r.at(t);
        if (i == 0) first = p;
        EXPECT_NEAR(p.x, first.x, 1e-4f);
        EXPECT_NEAR(p.y, first.y, 1e-4f);
    }
}

namespace {
struct McEstimate {
    double mean = 0, se = 0;
};
/// Monte Carlo estimate of the integral of f(p_lens, dir) over lens points p_lens (uniform on the
/// disk of radius lens_radius around the camera, perpendicular to its axis; the lens centre for
/// 0) and directions dir (uniform in the cone of half-angle acos(cos_max) around the axis), with
/// the test's own densities 1 / (pi r^2) and 1 / (2 pi (1 - cos_max)). Nothing from the camera's
/// sampling code is used.
template <class F>
McEstimate integrate_lens_and_cone(const Camera& cam, float lens_radius, double cos_max, int n, uint64_t seed, const F& f) {
    const Frame axis(cam.forward());
    const double cone_pdf = 1 / (2 * pi * (1 - cos_max));
    const double lens_area = lens_radius > 0 ? pi * double(lens_radius) * lens_radius : 1;
    Pcg32 rng = Pcg32::stream(neumann::stat::test_seed(seed), 17);
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
        const double r = lens_radius * std::sqrt(double(rng.next_float())), a = 2 * pi * double(rng.next_float());
        const Vec3f p_lens = cam.position() + axis.to_world(Vec3f(float(r * std::cos(a)), float(r * std::sin(a)), 0));
        const double ct = 1 - double(rng.next_float()) * (1 - cos_max), st = std::sqrt(std::max(0.0, 1 - ct * ct));
        const double phi = 2 * pi * double(rng.next_float());
        const Vec3f dir = normalize(axis.to_world(Vec3f(float(st * std::cos(phi)), float(st * std::sin(phi)), float(ct))));
        const double v = f(p_lens, dir) * lens_area / cone_pdf;
        sum += v;
        sum2 += v * v;
    }
    McEstimate e;
    e.mean = sum / n;
    e.se = std::sqrt(std::max(0.0, sum2 / n - e.mean * e.mean) / n);
    return e;
}
}  // namespace

TEST(Camera, ImportanceIntegratesToOneOverTheFilm) {
    // pbrt-v3 eq. 16.1 normalisation: int_lens int_S2 We(p, w) |cos theta| dw dA(p) = 1, with
    // A_lens = 1 by convention for a pinhole. The directions come from the test's own density,
    // uniform in a 60-degree cone about the view axis that contains the whole film (its corners are
    // at 52.2 degrees, 53.6 seen from the rim of the 0.2 lens), not from pdf_We: the terms are
    // We cos / p_cone, which average to 1 only if We carries the right 1 / (A_film A_lens).
    const double cos_max = 0.5, z = 4;
    const int n = 400000;
    // Film area on the plane at distance 1: fov 60 across the height, aspect 2.
    const double half_h = std::tan(pi / 6), film_area = (2 * half_h) * (2 * 2 * half_h);
    for (float aperture : {0.0f, 0.2f}) {
        Camera cam(desc(aperture));
        const std::string what = aperture > 0 ? "thin lens" : "pinhole";
        auto We_cos = [&](double scale) {
            return [&cam, scale](const Vec3f& p, const Vec3f& d) {
                return scale * double(cam.We(p, d).r) * double(dot(d, cam.forward()));
            };
        };
        const McEstimate e = integrate_lens_and_cone(cam, aperture, cos_max, n, 41, We_cos(1.0));
        EXPECT_LT(e.se, 0.003) << what;
        EXPECT_NEAR(e.mean, 1.0, z * e.se) << what << ": int We cos = " << e.mean << " +- " << e.se;
        // Negative controls: We normalised by a wrong film area is rejected by the same test, for an
        // area 2% too large and for the square of the shorter side (the fov's side).
        for (double wrong_area : {1.02 * film_area, (2 * half_h) * (2 * half_h)}) {
            const McEstimate w = integrate_lens_and_cone(cam, aperture, cos_max, n, 41, We_cos(film_area / wrong_area));
            EXPECT_GT(std::abs(w.mean - 1.0), z * w.se) << what << ": film area " << wrong_area << " not rejected, " << w.mean;
        }
        if (aperture == 0) {
            // pdf_We's direction density is normalised over the sphere, and for a pinhole (A_lens = 1) it
            // is We cos pointwise (pbrt-v3 16.1.1).
            int mismatches = 0;
            const McEstimate p = integrate_lens_and_cone(cam, 0, cos_max, n, 43, [&](const Vec3f&, const Vec3f& d) {
                float pdf_pos, pdf_dir;
                cam.pdf_We(d, pdf_pos, pdf_dir);
                const double we_cos = double(cam.We(cam.position(), d).r) * double(dot(d, cam.forward()));
                if (std::abs(pdf_dir - we_cos) > 1e-5 * we_cos) ++mismatches;
                return double(pdf_dir);
            });
            EXPECT_NEAR(p.mean, 1.0, z * p.se) << "int pdf_dir dw = " << p.mean << " +- " << p.se;
            EXPECT_EQ(mismatches, 0) << "pdf_We's direction density differs from We cos";
        }
    }
}

TEST(Camera, SampleWiMatchesWeAndLandsOnTheRightPixel) {
    Camera cam(desc());
    Vec3f p{0.4f, -0.2f, -2.5f};
    auto s = cam.sample_Wi(p, {0.5f, 0.5f});
    ASSERT_TRUE(s);
    Ray r = cam.generate_ray(s->raster, {0.5f, 0.5f});
    // The ray through the returned raster position passes through p.
    Vec3f to_p = normalize(p - r.o);
    EXPECT_NEAR(dot(to_p, r.d), 1.0f, 1e-5f);
    EXPECT_FLOAT_EQ(s->importance.r, cam.We(s->p_lens, -s->wi).r);
    // Points behind the camera cannot be connected.
    EXPECT_FALSE(cam.sample_Wi({0, 0, 1}, {0.5f, 0.5f}));
}

namespace {
CameraDesc ortho_desc() {
    CameraDesc d = desc();
    d.projection = Projection::Orthographic;
    d.ortho_extent = 3;  // across the shorter side, the height of 32 pixels
    return d;
}
}  // namespace

TEST(OrthographicCamera, RaysAreParallelAndTheViewHasTheGivenExtent) {
    Camera cam(ortho_desc());
    const Ray a = cam.generate_ray({0, 0}, {0.5f, 0.5f}), b = cam.generate_ray({64, 32}, {0.1f, 0.9f});
    const Ray c = cam.generate_ray({17.3f, 5.1f}, {0.7f, 0.2f});
    for (const Ray& r : {a, b, c}) {
        EXPECT_NEAR(r.d.x, 0, 1e-6f);
        EXPECT_NEAR(r.d.y, 0, 1e-6f);
        EXPECT_NEAR(r.d.z, -1, 1e-6f);
        EXPECT_NEAR(r.o.z, 0, 1e-6f);  // on the camera's plane
    }
    // Height 3 across 32 pixels, so width 6 across 64; +x to the right, +y up.
    EXPECT_NEAR(b.o.x - a.o.x, 6, 1e-5f);
    EXPECT_NEAR(a.o.y - b.o.y, 3, 1e-5f);
    EXPECT_NEAR(a.o.x, -3, 1e-5f);
    EXPECT_NEAR(a.o.y, 1.5f, 1e-5f);
    EXPECT_TRUE(cam.is_orthographic());
    EXPECT_FALSE(cam.is_pinhole());
}

TEST(OrthographicCamera, RasterOfInvertsGenerateRayAndImportanceIsADeltaInDirection) {
    Camera cam(ortho_desc());
    Pcg32 rng = Pcg32::stream(neumann::stat::test_seed(7), 17);
    for (int i = 0; i < 100; ++i) {
        const Vec2f raster{rng.next_float() * 64, rng.next_float() * 32};
        const Ray r = cam.generate_ray(raster, {0.5f, 0.5f});
        Vec2f back;
        ASSERT_TRUE(cam.raster_of(r.o, r.d, back));
        EXPECT_NEAR(back.x, raster.x, 1e-3f);
        EXPECT_NEAR(back.y, raster.y, 1e-3f);
        // W = 1 / A_film (world area 6 x 3) along forward, zero off it.
        EXPECT_NEAR(cam.We(r.o, r.d).r, 1.0f / 18, 1e-6f);
        EXPECT_TRUE(cam.We(r.o, normalize(r.d + Vec3f(0.01f, 0, 0))).is_black());
        float pos = 0, dir = 0;
        cam.pdf_We(r.d, pos, dir);
        EXPECT_NEAR(pos, 1.0f / 18, 1e-6f);
        EXPECT_EQ(dir, 1.0f);
    }
    // No sampled connection reaches a delta direction.
    EXPECT_FALSE(cam.sample_Wi({0.1f, 0.2f, -4}, {0.5f, 0.5f}).has_value());
}
