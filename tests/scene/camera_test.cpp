// Camera conventions and the importance functions light tracing relies on.
#include <gtest/gtest.h>

#include "math/rng.h"
#include "scene/camera.h"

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

TEST(Camera, ImportanceIntegratesToOneOverTheFilm) {
    // Integral of We * cos over the directions of the image = 1 / lens area for a pinhole
    // (pbrt-v3 eq. 16.1 normalisation); Monte Carlo with directions from pdf_We.
    Camera cam(desc());
    Pcg32 rng(5, 6);
    double sum = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        Ray r = cam.generate_ray({rng.next_float() * 64, rng.next_float() * 32}, {0.5f, 0.5f});
        float pdf_pos, pdf_dir;
        cam.pdf_We(r.d, pdf_pos, pdf_dir);
        ASSERT_GT(pdf_dir, 0);
        float cos_theta = dot(r.d, cam.forward());
        sum += double(cam.We(r.o, r.d).r) * cos_theta / pdf_dir;
    }
    EXPECT_NEAR(sum / n, 1.0, 1e-3);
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
