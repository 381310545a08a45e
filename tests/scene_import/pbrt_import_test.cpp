// The pbrt-v4 importer against scenes with known answers: the Cornell box as pbrt-v4 and as our
// JSON renders the same region by region (and a 10 % brighter light does not), pbrt's
// left-handed camera keeps objects on their side of the image, transforms compose in pbrt's
// order, and instances are copies in the right places.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "integrators/render_helpers.h"
#include "scene_import/region_compare.h"
#include "scene_file/pbrt/pbrt_scene.h"
#include "scene_file/pbrt/spectra.h"

using namespace neumann;
using namespace neumann::test;

namespace {

LoadedScene pbrt_from_string(const std::string& text, const std::string& base_dir = NEU_SOURCE_DIR) {
    Diagnostics diag;
    LoadedScene s = load_pbrt_scene_from_string(text, "test.pbrt", base_dir, diag);
    EXPECT_TRUE(s) << diag.to_string();
    return s;
}

}  // namespace

TEST(PbrtImport, CornellBoxMatchesTheJsonVersionRegionByRegion) {
    Diagnostics diag;
    LoadedScene json = load_scene(std::string(NEU_SOURCE_DIR) + "/scenes/cornell-box.json", diag);
    LoadedScene pbrt = load_scene(std::string(NEU_SOURCE_DIR) + "/tests/data/pbrt/cornell-box.pbrt", diag);
    ASSERT_TRUE(json && pbrt) << diag.to_string();
    EXPECT_EQ(diag.to_string(), "");
    EXPECT_EQ(pbrt.settings.max_depth, 8);
    EXPECT_EQ(pbrt.settings.spp, 64);
    EXPECT_EQ(pbrt.settings.filter, FilterKind::Box);
    EXPECT_EQ(pbrt.settings.output, "cornell-box.exr");
    set_resolution(json, 32, 32);
    set_resolution(pbrt, 32, 32);
    const auto a = region_means(json, 128, 8, 100), b = region_means(pbrt, 128, 8, 200);
    EXPECT_EQ(differing_regions(a, b), 0);
    for (size_t i = 0; i < a.size(); ++i) EXPECT_LT(a[i].se, 0.02 * a[i].mean + 1e-4) << "region " << i << " is too noisy to tell";

    // Negative control: the same file with the light 10 % brighter must fail the same comparison.
    std::string text = read_text(std::string(NEU_SOURCE_DIR) + "/tests/data/pbrt/cornell-box.pbrt");
    const std::string light = "\"rgb L\" [ 17 12 4 ]";
    ASSERT_NE(text.find(light), std::string::npos);
    text.replace(text.find(light), light.size(), "\"rgb L\" [ 18.7 13.2 4.4 ]");
    LoadedScene brighter = pbrt_from_string(text);
    set_resolution(brighter, 32, 32);
    EXPECT_GE(differing_regions(a, region_means(brighter, 128, 8, 300)), 12);
}

namespace {

/// A small emitting sphere at world x = +1 before a camera on +z looking at the origin; the
/// prefix goes before LookAt. Returns the image's (left half, right half) mean.
std::pair<double, double> halves(const std::string& before_lookat) {
    LoadedScene s = pbrt_from_string(before_lookat + "LookAt 0 0 5  0 0 0  0 1 0\nCamera \"perspective\" \"float fov\" 40\n"
                                     "Film \"rgb\" \"integer xresolution\" 16 \"integer yresolution\" 8\nPixelFilter \"box\"\nWorldBegin\n"
                                     "AttributeBegin\nTranslate 1 0 0\nAreaLightSource \"diffuse\" \"rgb L\" [1 1 1]\n"
                                     "Shape \"sphere\" \"float radius\" 0.4\nAttributeEnd\n");
    return test::left_right_sums(test::render(s, "path", 4, 1, 0).image);
}

}  // namespace

// pbrt's camera space is left-handed (x = up x forward): LookAt alone shows world +x on the left,
// and "Scale -1 1 1" before it (as exporters write) puts it back on the right.
TEST(PbrtImport, HandednessKeepsObjectsOnTheirSideOfTheImage) {
    auto [left, right] = halves("");
    EXPECT_GT(left, 0);
    EXPECT_EQ(right, 0);
    auto [left2, right2] = halves("Scale -1 1 1\n");
    EXPECT_EQ(left2, 0);
    EXPECT_GT(right2, 0);
}

TEST(PbrtImport, TransformsComposeInPbrtOrder) {
    LoadedScene s = pbrt_from_string(
        "WorldBegin\nLightSource \"point\"\n"
        "AttributeBegin\n  Translate 10 0 0\n  Rotate 90 0 0 1\n  Shape \"sphere\" \"float radius\" 1 \"float zmin\" -1\n"
        "  CoordinateSystem \"here\"\nAttributeEnd\n"
        "Shape \"sphere\" \"float radius\" 2\n"
        "AttributeBegin\n  CoordSysTransform \"here\"\n  Translate 1 0 0\n  Shape \"sphere\"\nAttributeEnd\n"
        "AttributeBegin\n  Transform [1 0 0 0  0 1 0 0  0 0 1 0  5 6 7 1]\n  ConcatTransform [2 0 0 0  0 2 0 0  0 0 2 0  0 0 0 1]\n"
        "  Shape \"sphere\"\nAttributeEnd\n");
    ASSERT_TRUE(s);
    ASSERT_EQ(s.scene->spheres.size(), 4u);
    const auto& sp = s.scene->spheres;
    EXPECT_NEAR(length(sp[0].center - Vec3f(10, 0, 0)), 0, 1e-5f);
    EXPECT_NEAR(length(sp[1].center), 0, 1e-5f);  // AttributeEnd restored the identity
    EXPECT_FLOAT_EQ(sp[1].radius, 2);
    // In "here" (translate then rotate 90 about z) the local x axis is world y.
    EXPECT_NEAR(length(sp[2].center - Vec3f(10, 1, 0)), 0, 1e-5f);
    // pbrt's matrices are listed column by column: the translation is the last four numbers.
    EXPECT_NEAR(length(sp[3].center - Vec3f(5, 6, 7)), 0, 1e-5f);
    EXPECT_FLOAT_EQ(sp[3].radius, 2);
}

TEST(PbrtImport, InstancesArePlacedInTheRightPlaces) {
    LoadedScene s = pbrt_from_string(
        "WorldBegin\nLightSource \"point\"\n"
        "ObjectBegin \"quad\"\n  Translate 0 1 0\n"
        "  Shape \"trianglemesh\" \"point3 P\" [-0.5 -0.5 0  0.5 -0.5 0  0.5 0.5 0  -0.5 0.5 0] \"integer indices\" [0 1 2 0 2 3]\n"
        "ObjectEnd\n"
        "AttributeBegin\n  Translate 2 0 0\n  ObjectInstance \"quad\"\nAttributeEnd\n"
        "AttributeBegin\n  Translate -2 0 0\n  Scale 2 2 2\n  ObjectInstance \"quad\"\nAttributeEnd\n");
    ASSERT_TRUE(s);
    // The object is stored once (in instance space, with the transform at its definition) and
    // placed twice (docs/accel.md, "Instancing").
    ASSERT_EQ(s.scene->prototypes.size(), 1u);
    ASSERT_EQ(s.scene->instances.size(), 2u);
    EXPECT_EQ(s.scene->triangle_count(), 0u);
    Bounds3f placed[2];
    for (size_t i = 0; i < 2; ++i) {
        const MeshInstance& in = s.scene->instances[i];
        for (const Vec3f& p : s.scene->prototypes[in.prototype].positions) placed[i].extend(in.object_to_world.point(p));
    }
    // World = instance transform x the transform at the definition.
    EXPECT_NEAR(length(placed[0].lo - Vec3f(1.5f, 0.5f, 0)), 0, 1e-5f);
    EXPECT_NEAR(length(placed[0].hi - Vec3f(2.5f, 1.5f, 0)), 0, 1e-5f);
    EXPECT_NEAR(length(placed[1].lo - Vec3f(-3, 1, 0)), 0, 1e-5f);
    EXPECT_NEAR(length(placed[1].hi - Vec3f(-1, 3, 0)), 0, 1e-5f);
    SurfaceHit h;
    ASSERT_TRUE(s.scene->intersect(Ray{{-2, 2, 5}, {0, 0, -1}}, h));
    EXPECT_EQ(h.instance, 1u);
    EXPECT_NEAR(h.t, 5.0f, 1e-5f);
}

// A one-sided area light emits along pbrt's surface normal: ReverseOrientation and a mirroring
// transform each flip it, and vertex normals decide when a mesh has them.
TEST(PbrtImport, AreaLightsEmitOnPbrtsSide) {
    auto normal_of = [](const std::string& attributes) {
        LoadedScene s = pbrt_from_string("WorldBegin\nAttributeBegin\n" + attributes +
                                         "AreaLightSource \"diffuse\"\n"
                                         "Shape \"trianglemesh\" \"point3 P\" [0 0 0  1 0 0  0 1 0]" +
                                         (attributes.find("N") != std::string::npos ? " \"normal N\" [0 0 -1 0 0 -1 0 0 -1]" : "") +
                                         "\nAttributeEnd\n");
        return std::get<TriangleLight>(s.scene->lights.at(0)).n.z;
    };
    EXPECT_FLOAT_EQ(normal_of(""), 1);
    EXPECT_FLOAT_EQ(normal_of("ReverseOrientation\n"), -1);
    EXPECT_FLOAT_EQ(normal_of("Scale 1 1 -1\n"), -1);  // the transformed object-space normal
    EXPECT_FLOAT_EQ(normal_of("Scale 1 1 -1\nReverseOrientation\n"), 1);
    EXPECT_FLOAT_EQ(normal_of("# N\n"), -1);
}

TEST(PbrtImport, OptionsMapToRenderSettings) {
    LoadedScene s = pbrt_from_string(
        "LookAt 0 0 0  0 0 1  0 1 0\nCamera \"perspective\" \"float fov\" 30 \"float lensradius\" 0.1 \"float focaldistance\" 4\n"
        "Film \"rgb\" \"integer xresolution\" 40 \"integer yresolution\" 20 \"float cropwindow\" [0.25 0.75 0 0.5]\n"
        "Sampler \"independent\" \"integer pixelsamples\" 7\nPixelFilter \"gaussian\"\n"
        "Integrator \"sppm\" \"integer maxdepth\" 3 \"integer iterations\" 9 \"float radius\" 0.5\n"
        "WorldBegin\nLightSource \"distant\" \"blackbody L\" 6504 \"float scale\" 2\n");
    ASSERT_TRUE(s);
    const RenderSettings& r = s.settings;
    EXPECT_EQ(r.integrator, "sppm");
    EXPECT_EQ(r.max_depth, 3);
    EXPECT_EQ(r.spp, 9);
    ASSERT_EQ(r.integrator_params.size(), 1u);
    EXPECT_EQ(r.integrator_params[0].name, "radius");
    EXPECT_EQ(r.sampler, SamplerKind::Independent);
    EXPECT_EQ(r.filter, FilterKind::Gaussian);
    EXPECT_FLOAT_EQ(r.crop.x0, 0.25f);
    EXPECT_FLOAT_EQ(r.crop.y1, 0.5f);
    const CameraDesc& c = s.scene->camera.desc();
    EXPECT_EQ(c.width, 40);
    EXPECT_EQ(c.height, 20);
    EXPECT_NEAR(c.fov_deg, 30, 1e-4);
    EXPECT_FLOAT_EQ(c.aperture_radius, 0.1f);
    EXPECT_FLOAT_EQ(c.focus_distance, 4);
    EXPECT_TRUE(c.mirrored);
    // A blackbody emitter has luminance 'scale', as pbrt-v4 normalises it.
    const auto& d = std::get<DirectionalLight>(s.scene->lights.at(0));
    EXPECT_NEAR(d.irradiance.luminance(), 2, 0.02);
    EXPECT_NEAR(d.irradiance.r / d.irradiance.b, 1, 0.1);  // 6504 K is close to the sRGB white
    EXPECT_NEAR(d.direction.z, 1, 1e-6);
}

TEST(PbrtImport, MaterialsMapToOurBsdfs) {
    LoadedScene s = pbrt_from_string(
        "WorldBegin\nLightSource \"point\"\n"
        "Material \"conductor\" \"spectrum eta\" \"metal-Au-eta\" \"spectrum k\" \"metal-Au-k\" \"float roughness\" 0.04\n"
        "Shape \"sphere\"\n"
        "Material \"dielectric\" \"spectrum eta\" \"glass-BK7\"\nShape \"sphere\"\n"
        "Material \"conductor\" \"float roughness\" 0.01 \"bool remaproughness\" false\nShape \"sphere\"\n");
    ASSERT_TRUE(s);
    const auto& m = s.scene->materials;
    const auto& gold = std::get<RoughConductor>(m[s.scene->spheres[0].material].bsdf);
    EXPECT_FLOAT_EQ(gold.alpha, 0.2f);  // sqrt(roughness)
    EXPECT_EQ(gold.eta.r, pbrt::named_metal_spectrum("metal-Au-eta")->r);
    EXPECT_EQ(gold.k.b, pbrt::named_metal_spectrum("metal-Au-k")->b);
    EXPECT_FLOAT_EQ(std::get<Dielectric>(m[s.scene->spheres[1].material].bsdf).eta, 1.5168f);
    const auto& copper = std::get<RoughConductor>(m[s.scene->spheres[2].material].bsdf);
    EXPECT_FLOAT_EQ(copper.alpha, 0.01f);
    EXPECT_EQ(copper.eta.g, pbrt::named_metal_spectrum("metal-Cu-eta")->g);  // pbrt's default conductor
}

TEST(PbrtImport, OrthographicCameraSeesScreenSpaceAcrossTheShorterSide) {
    // Screen space spans [-1, 1] on the shorter (y) axis: an extent of 2, times a zoom of 2 by the
    // screen window; the rays are parallel to the camera's +z.
    for (const auto& [window, extent] : std::vector<std::pair<std::string, float>>{{"", 2.0f}, {" \"float screenwindow\" [-4 4 -2 2]", 4.0f}}) {
        LoadedScene s = pbrt_from_string("Film \"rgb\" \"integer xresolution\" 200 \"integer yresolution\" 100\n"
                                         "LookAt 0 0 5  0 0 0  0 1 0\nCamera \"orthographic\"" + window + "\n"
                                         "WorldBegin\nLightSource \"point\"\nShape \"sphere\"\n");
        ASSERT_TRUE(s);
        ASSERT_TRUE(s.scene->camera.is_orthographic());
        EXPECT_NEAR(s.scene->camera.desc().ortho_extent, extent, 1e-5f);
        const Ray a = s.scene->camera.generate_ray({0, 0}, {0.5f, 0.5f}), b = s.scene->camera.generate_ray({200, 100}, {0.5f, 0.5f});
        EXPECT_NEAR(std::abs(a.o.y - b.o.y), extent, 1e-4f);
        EXPECT_NEAR(std::abs(a.o.x - b.o.x), 2 * extent, 1e-4f);
        EXPECT_NEAR(a.d.z, -1, 1e-6f);
    }
}
