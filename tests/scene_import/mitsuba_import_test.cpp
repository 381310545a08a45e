// The Mitsuba 3 importer against scenes with known answers: the Cornell box as a Mitsuba file
// (with an <include>, $defaults, <ref>s and a transformed rectangle for the light) and as our
// JSON renders the same region by region (and a 10 % brighter light does not); Mitsuba's camera
// keeps objects on their side of the image; transforms compose in Mitsuba's order; max_depth,
// fov_axis and bsdfs map as documented (docs/scene_import.md).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "film/io/image_io.h"
#include "integrators/render_helpers.h"
#include "scene_file/mitsuba/mitsuba_scene.h"
#include "scene_file/pbrt/spectra.h"
#include "scene_import/region_compare.h"

using namespace neumann;
using namespace neumann::test;

namespace {

const std::string data_dir = std::string(NEU_SOURCE_DIR) + "/tests/data/mitsuba";

LoadedScene mitsuba_from_string(const std::string& text, const std::string& base_dir = data_dir) {
    Diagnostics diag;
    LoadedScene s = load_mitsuba_scene_from_string(text, "test.xml", base_dir, diag);
    EXPECT_TRUE(s) << diag.to_string();
    return s;
}

/// `rest` inside a scene with a constant emitter (so that no warning about lights is issued).
std::string scene(const std::string& rest) {
    return "<scene version=\"3.0.0\">\n<emitter type=\"constant\"><rgb name=\"radiance\" value=\"0\"/></emitter>\n" + rest + "</scene>\n";
}

}  // namespace

TEST(MitsubaImport, CornellBoxMatchesTheJsonVersionRegionByRegion) {
    Diagnostics diag;
    LoadedScene json = load_scene(std::string(NEU_SOURCE_DIR) + "/scenes/cornell-box.json", diag);
    LoadedScene mts = load_scene(data_dir + "/cornell-box.xml", diag);
    ASSERT_TRUE(json && mts) << diag.to_string();
    EXPECT_EQ(diag.to_string(), "");
    EXPECT_EQ(mts.settings.max_depth, 8);  // Mitsuba's max_depth 9: nine segments
    EXPECT_EQ(mts.settings.spp, 64);       // from <default name="spp">
    EXPECT_EQ(mts.settings.filter, FilterKind::Box);
    EXPECT_EQ(mts.settings.sampler, SamplerKind::Independent);
    EXPECT_EQ(mts.scene->camera.desc().width, 512);
    EXPECT_FALSE(mts.scene->camera.desc().mirrored);
    EXPECT_NEAR(mts.scene->camera.desc().fov_deg, 39.3, 1e-3);  // fov_axis x of a square image
    set_resolution(json, 32, 32);
    set_resolution(mts, 32, 32);
    const auto a = region_means(json, 128, 8, 400), b = region_means(mts, 128, 8, 500);
    EXPECT_EQ(differing_regions(a, b), 0);
    for (size_t i = 0; i < a.size(); ++i) EXPECT_LT(a[i].se, 0.02 * a[i].mean + 1e-4) << "region " << i << " is too noisy to tell";

    // Negative control: the same file with the light 10 % brighter must fail the same comparison.
    std::string text = read_text(data_dir + "/cornell-box.xml");
    const std::string light = "value=\"17, 12, 4\"";
    ASSERT_NE(text.find(light), std::string::npos);
    text.replace(text.find(light), light.size(), "value=\"18.7, 13.2, 4.4\"");
    LoadedScene brighter = mitsuba_from_string(text);
    set_resolution(brighter, 32, 32);
    EXPECT_GE(differing_regions(a, region_means(brighter, 128, 8, 600)), 12);
}

namespace {

/// A small emitting sphere at world x = +1 before a camera on +z looking at the origin; ops go
/// before the lookat. Returns the image's (left half, right half) mean.
std::pair<double, double> halves(const std::string& before_lookat) {
    LoadedScene s = mitsuba_from_string(
        "<scene version=\"3.0.0\">\n"
        "<sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/>\n"
        "  <transform name=\"to_world\">" + before_lookat + "<lookat origin=\"0 0 5\" target=\"0 0 0\" up=\"0 1 0\"/></transform>\n"
        "  <film type=\"hdrfilm\"><integer name=\"width\" value=\"16\"/><integer name=\"height\" value=\"8\"/></film>\n"
        "</sensor>\n"
        "<shape type=\"sphere\"><point name=\"center\" x=\"1\"/><float name=\"radius\" value=\"0.4\"/>\n"
        "  <bsdf type=\"twosided\"><bsdf type=\"diffuse\"/></bsdf><emitter type=\"area\"/></shape>\n"
        "</scene>\n");
    return test::left_right_sums(test::render(s, "path", 4, 1, 0).image);
}

}  // namespace

// Mitsuba's camera x points to the image's left: a lookat shows world +x on the right, as our
// JSON camera does, and a mirroring scale after the lookat puts it on the left.
TEST(MitsubaImport, CameraKeepsObjectsOnTheirSideOfTheImage) {
    auto [left, right] = halves("");
    EXPECT_EQ(left, 0);
    EXPECT_GT(right, 0);
    // The scale applies first, mirroring the camera's own frame.
    auto [left2, right2] = halves("<scale x=\"-1\"/>");
    EXPECT_GT(left2, 0);
    EXPECT_EQ(right2, 0);
}

TEST(MitsubaImport, TransformsComposeInMitsubaOrder) {
    LoadedScene s = mitsuba_from_string(scene(
        "<shape type=\"sphere\"><transform name=\"to_world\"><scale value=\"2\"/><translate x=\"10\"/></transform></shape>\n"
        "<shape type=\"sphere\"><transform name=\"to_world\"><translate x=\"10\"/><scale value=\"2\"/></transform></shape>\n"
        "<shape type=\"sphere\"><point name=\"center\" x=\"1\"/><transform name=\"to_world\"><rotate z=\"1\" angle=\"90\"/></transform></shape>\n"
        "<shape type=\"sphere\"><transform name=\"to_world\"><matrix value=\"1 0 0 5  0 1 0 6  0 0 1 7  0 0 0 1\"/></transform></shape>\n"));
    ASSERT_TRUE(s);
    ASSERT_EQ(s.scene->spheres.size(), 4u);
    const auto& sp = s.scene->spheres;
    EXPECT_NEAR(length(sp[0].center - Vec3f(10, 0, 0)), 0, 1e-5f);  // scaled, then moved
    EXPECT_FLOAT_EQ(sp[0].radius, 2);
    EXPECT_NEAR(length(sp[1].center - Vec3f(20, 0, 0)), 0, 1e-5f);  // moved, then scaled
    EXPECT_NEAR(length(sp[2].center - Vec3f(0, 1, 0)), 0, 1e-5f);   // the center turns with the sphere
    EXPECT_NEAR(length(sp[3].center - Vec3f(5, 6, 7)), 0, 1e-5f);   // Mitsuba's matrices are row by row
}

// A rectangle emits along its transformed +z; flip_normals turns it round.
TEST(MitsubaImport, AreaLightsEmitOnMitsubasSide) {
    auto normal_of = [](const std::string& props) {
        LoadedScene s = mitsuba_from_string("<scene version=\"3.0.0\"><shape type=\"rectangle\">" + props +
                                            "<bsdf type=\"twosided\"><bsdf type=\"diffuse\"/></bsdf><emitter type=\"area\"/></shape></scene>\n");
        return std::get<TriangleLight>(s.scene->lights.at(0)).n;
    };
    EXPECT_FLOAT_EQ(normal_of("").z, 1);
    EXPECT_FLOAT_EQ(normal_of("<boolean name=\"flip_normals\" value=\"true\"/>").z, -1);
    EXPECT_FLOAT_EQ(normal_of("<transform name=\"to_world\"><rotate x=\"1\" angle=\"90\"/></transform>").y, -1);
    EXPECT_FLOAT_EQ(normal_of("<transform name=\"to_world\"><scale z=\"-1\"/></transform>").z, -1);
}

TEST(MitsubaImport, SettingsMapAsDocumented) {
    auto settings = [](const std::string& integrator) {
        return mitsuba_from_string(scene(integrator)).settings;
    };
    EXPECT_EQ(settings("").max_depth, 1024);  // Mitsuba's default -1: no limit
    EXPECT_EQ(settings("").spp, 4);
    EXPECT_EQ(settings("").filter, FilterKind::Gaussian);
    EXPECT_EQ(settings("<integrator type=\"path\"><integer name=\"max_depth\" value=\"2\"/></integrator>").max_depth, 1);
    EXPECT_EQ(settings("<integrator type=\"path\"><integer name=\"max_depth\" value=\"1\"/></integrator>").max_depth, 0);
    EXPECT_EQ(settings("<integrator type=\"volpath\"><integer name=\"max_depth\" value=\"-1\"/></integrator>").max_depth, 1024);
    EXPECT_EQ(settings("<integrator type=\"direct\"/>").max_depth, 1);
    EXPECT_EQ(settings("<integrator type=\"ptracer\"/>").integrator, "light");
    EXPECT_EQ(settings("<integrator type=\"bdpt\"><integer name=\"max_depth\" value=\"6\"/></integrator>").integrator, "bdpt");

    LoadedScene s = mitsuba_from_string(scene(
        "<sensor type=\"thinlens\"><float name=\"fov\" value=\"60\"/><float name=\"aperture_radius\" value=\"0.1\"/>"
        "<float name=\"focus_distance\" value=\"4\"/>"
        "<sampler type=\"stratified\"><integer name=\"sample_count\" value=\"9\"/></sampler>"
        "<film type=\"hdrfilm\"><integer name=\"width\" value=\"40\"/><integer name=\"height\" value=\"20\"/>"
        "<rfilter type=\"gaussian\"/></film></sensor>\n"));
    const CameraDesc& c = s.scene->camera.desc();
    EXPECT_EQ(c.width, 40);
    EXPECT_EQ(c.height, 20);
    // 60 degrees across the width (fov_axis x) is 2 atan(tan(30) / 2) across the height.
    EXPECT_NEAR(c.fov_deg, 2 * std::atan(std::tan(radians(30.0f)) * 0.5f) * 180 / pi, 1e-4);
    EXPECT_FLOAT_EQ(c.aperture_radius, 0.1f);
    EXPECT_FLOAT_EQ(c.focus_distance, 4);
    EXPECT_EQ(s.settings.spp, 9);
    EXPECT_EQ(s.settings.sampler, SamplerKind::Stratified);
    EXPECT_EQ(s.settings.filter, FilterKind::Gaussian);
    LoadedScene y = mitsuba_from_string(scene(
        "<sensor type=\"perspective\"><float name=\"fov\" value=\"30\"/><string name=\"fov_axis\" value=\"y\"/>"
        "<film type=\"hdrfilm\"><integer name=\"width\" value=\"40\"/><integer name=\"height\" value=\"20\"/></film></sensor>\n"));
    EXPECT_NEAR(y.scene->camera.desc().fov_deg, 30, 1e-4);
    // Without a fov, Mitsuba's 50 mm lens: 2 atan(43.27 / 100) across the 36 x 24 mm diagonal.
    LoadedScene lens = mitsuba_from_string(scene(
        "<sensor type=\"perspective\"><film type=\"hdrfilm\"><integer name=\"width\" value=\"36\"/>"
        "<integer name=\"height\" value=\"24\"/></film></sensor>\n"));
    EXPECT_NEAR(lens.scene->camera.desc().fov_deg, 2 * std::atan(12.0 / 50.0) * 180 / pi, 1e-3);
}

TEST(MitsubaImport, BsdfsMapToOurs) {
    LoadedScene s = mitsuba_from_string(scene(
        "<bsdf type=\"twosided\" id=\"gold\"><bsdf type=\"roughconductor\"><string name=\"material\" value=\"Au\"/>"
        "<string name=\"distribution\" value=\"ggx\"/><float name=\"alpha\" value=\"0.2\"/></bsdf></bsdf>\n"
        "<shape type=\"sphere\"><ref id=\"gold\"/></shape>\n"
        "<shape type=\"sphere\"><bsdf type=\"dielectric\"><string name=\"int_ior\" value=\"water\"/><float name=\"ext_ior\" value=\"1\"/></bsdf></shape>\n"
        "<shape type=\"sphere\"><bsdf type=\"twosided\"><bsdf type=\"plastic\"><rgb name=\"diffuse_reflectance\" value=\"0.1 0.2 0.3\"/></bsdf></bsdf></shape>\n"
        "<shape type=\"sphere\"><bsdf type=\"twosided\"><bsdf type=\"conductor\"/></bsdf></shape>\n"
        "<shape type=\"sphere\"><ref id=\"gold\"/></shape>\n"));
    ASSERT_TRUE(s);
    const auto& m = s.scene->materials;
    const auto& sp = s.scene->spheres;
    const auto& gold = std::get<RoughConductor>(m[sp[0].material].bsdf);
    EXPECT_FLOAT_EQ(gold.alpha, 0.2f);  // Mitsuba's alpha is the GGX alpha
    EXPECT_EQ(gold.eta.r, pbrt::named_metal_spectrum("metal-Au-eta")->r);
    EXPECT_EQ(gold.k.b, pbrt::named_metal_spectrum("metal-Au-k")->b);
    EXPECT_EQ(m[sp[0].material].name, "gold");
    EXPECT_EQ(sp[4].material, sp[0].material);  // one material for both refs
    EXPECT_FLOAT_EQ(std::get<Dielectric>(m[sp[1].material].bsdf).eta, 1.333f);
    const auto& plastic = std::get<Plastic>(m[sp[2].material].bsdf);
    EXPECT_FLOAT_EQ(plastic.albedo.b, 0.3f);
    EXPECT_NEAR(plastic.eta, 1.49f / 1.000277f, 1e-6);
    const auto& mirror = std::get<Conductor>(m[sp[3].material].bsdf);  // Mitsuba's material "none"
    EXPECT_FALSE(mirror.use_fresnel);
    EXPECT_FLOAT_EQ(mirror.reflectance.g, 1);
}

// Mitsuba's envmap puts u = 0 (the image's left edge) towards -z and the centre towards +z.
TEST(MitsubaImport, EnvironmentMapsKeepMitsubasLayout) {
    const std::string dir = testing::TempDir() + "mitsuba_env_" + std::to_string(::getpid());
    std::filesystem::create_directories(dir);
    Image img(8, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x) img.at(x, y) = x == 0 || x == 7 ? Spectrum(1, 0, 0) : x == 3 || x == 4 ? Spectrum(0, 0, 1) : Spectrum(0.0f);
    std::string error;
    ASSERT_TRUE(write_image(dir + "/sky.pfm", img, error)) << error;
    LoadedScene s = mitsuba_from_string("<scene version=\"3.0.0\"><emitter type=\"envmap\"><string name=\"filename\" value=\"sky.pfm\"/>"
                                        "</emitter></scene>\n", dir);
    const auto& env = std::get<EnvironmentLight>(s.scene->lights.at(0));
    EXPECT_GT(env.Le_infinite({0, 0, -1}).r, 0.9f);
    EXPECT_LT(env.Le_infinite({0, 0, -1}).b, 0.1f);
    EXPECT_GT(env.Le_infinite({0, 0, 1}).b, 0.9f);
    std::filesystem::remove_all(dir);
}

// A bitmap texture is the diffuse albedo's image, its to_uv scale and offset carried over with v
// turned up; a bsdf with an id is made where it is named, once, and only warned about as it is used.
TEST(MitsubaImport, TexturesAndIdsAreSharedAndMapped) {
    const std::string dir = testing::TempDir() + "mitsuba_tex_" + std::to_string(::getpid());
    std::filesystem::create_directories(dir);
    std::string error;
    ASSERT_TRUE(write_image(dir + "/wood.pfm", Image(2, 2), error)) << error;
    Diagnostics diag;
    LoadedScene s = load_mitsuba_scene_from_string(
        scene("<texture type=\"bitmap\" id=\"wood\"><string name=\"filename\" value=\"wood.pfm\"/>"
              "<transform name=\"to_uv\"><scale x=\"2\" y=\"4\"/><translate x=\"0.25\" y=\"0.5\"/></transform></texture>\n"
              "<bsdf type=\"diffuse\" id=\"inner\"><ref name=\"reflectance\" id=\"wood\"/></bsdf>\n"
              "<bsdf type=\"twosided\" id=\"floor\"><ref id=\"inner\"/></bsdf>\n"
              "<shape type=\"rectangle\"><ref id=\"floor\"/></shape>\n<shape type=\"disk\"><ref id=\"floor\"/></shape>\n"
              "<shape type=\"cube\"><bsdf type=\"twosided\"><bsdf type=\"diffuse\">"
              "<spectrum name=\"reflectance\" value=\"400:0.5, 700:0.5\"/></bsdf></bsdf></shape>\n"),
        "test.xml", dir, diag);
    ASSERT_TRUE(s) << diag.to_string();
    EXPECT_EQ(diag.to_string(), "test.xml:8:99: warning: <spectrum> 'reflectance' is converted to linear sRGB (under a 6504 K white); "
                                "neumann renders RGB\n"
                                "test.xml: warning: the scene has no <sensor>; a perspective camera at the origin looks along +z\n");
    const Scene& sc = *s.scene;
    ASSERT_EQ(sc.textures.size(), 1u);
    ASSERT_EQ(sc.triangle_count(), 2u + 256u + 12u);
    const uint32_t floor = sc.tri_material[0];
    EXPECT_EQ(sc.tri_material[2], floor);  // the disk names the same material
    EXPECT_EQ(sc.materials[floor].name, "floor");
    const TextureRef& t = sc.materials[floor].albedo_texture;
    EXPECT_EQ(t.index, 0);
    EXPECT_FLOAT_EQ(t.scale.x, 2);
    EXPECT_FLOAT_EQ(t.scale.y, 4);
    EXPECT_FLOAT_EQ(t.offset.x, 0.25f);
    EXPECT_FLOAT_EQ(t.offset.y, 1 - 4 - 0.5f);
    const auto& grey = std::get<Lambert>(sc.materials[sc.tri_material.back()].bsdf);
    EXPECT_NEAR(grey.albedo.r, 0.5f, 0.02f);
    EXPECT_NEAR(grey.albedo.b, 0.5f, 0.02f);
    std::filesystem::remove_all(dir);
}

TEST(MitsubaImport, DashDValuesReplaceDefaultsAndAnUnusedOneIsAWarning) {
    const std::string text = "<scene version=\"3.0.0\">\n"
                             "<default name=\"spp\" value=\"16\"/>\n<default name=\"res\" value=\"32\"/>\n"
                             "<emitter type=\"constant\"><rgb name=\"radiance\" value=\"0\"/></emitter>\n"
                             "<sensor type=\"perspective\"><sampler type=\"independent\"><integer name=\"sample_count\" value=\"$spp\"/></sampler>\n"
                             "<film type=\"hdrfilm\"><integer name=\"width\" value=\"$res\"/><integer name=\"height\" value=\"$res\"/></film>"
                             "</sensor>\n</scene>\n";
    SceneLoadOptions opt;
    opt.build_accel = false;
    {
        Diagnostics diag;
        LoadedScene s = load_mitsuba_scene_from_string(text, "d.xml", "", diag, opt);
        ASSERT_TRUE(s) << diag.to_string();
        EXPECT_EQ(s.settings.spp, 16);
        EXPECT_EQ(s.scene->camera.width(), 32);
    }
    {
        Diagnostics diag;
        opt.defines = {{"spp", "64"}, {"res", "8"}, {"res", "12"}};  // the last -D of a name wins
        LoadedScene s = load_mitsuba_scene_from_string(text, "d.xml", "", diag, opt);
        ASSERT_TRUE(s) << diag.to_string();
        EXPECT_EQ(diag.to_string(), "");
        EXPECT_EQ(s.settings.spp, 64);
        EXPECT_EQ(s.scene->camera.width(), 12);
        EXPECT_EQ(s.scene->camera.height(), 12);
    }
    {
        // A $name with no <default> at all takes its value from -D, as in Mitsuba.
        Diagnostics diag;
        opt.defines = {{"w", "5"}};
        std::string no_default = text;
        no_default.replace(no_default.find("value=\"$res\"/><integer name=\"height\""), 13, "value=\"$w\"/>");
        LoadedScene s = load_mitsuba_scene_from_string(no_default, "d.xml", "", diag, opt);
        ASSERT_TRUE(s) << diag.to_string();
        EXPECT_EQ(s.scene->camera.width(), 5);
    }
    {
        Diagnostics diag;
        opt.defines = {{"sp", "64"}};
        LoadedScene s = load_mitsuba_scene_from_string(text, "d.xml", "", diag, opt);
        ASSERT_TRUE(s);
        EXPECT_EQ(s.settings.spp, 16);
        EXPECT_EQ(diag.to_string(), "d.xml: warning: -D sp=64: the scene has no <default name=\"sp\"> and no $sp; the value is not "
                                    "used; did you mean 'spp'?\n");
    }
}

TEST(MitsubaImport, OrthographicSensorSpansTwoUnitsAcrossTheWidthScaledByToWorld) {
    LoadedScene s = mitsuba_from_string(scene(
        "<sensor type=\"orthographic\"><transform name=\"to_world\"><scale value=\"3\"/>"
        "<lookat origin=\"0 0 5\" target=\"0 0 0\" up=\"0 1 0\"/></transform>\n"
        "<film type=\"hdrfilm\"><integer name=\"width\" value=\"200\"/><integer name=\"height\" value=\"100\"/></film></sensor>\n"));
    ASSERT_TRUE(s);
    ASSERT_TRUE(s.scene->camera.is_orthographic());
    // [-1, 1] across the width times 3 is 6 wide, so 3 across the height (the shorter side).
    EXPECT_NEAR(s.scene->camera.desc().ortho_extent, 3, 1e-5f);
    const Ray a = s.scene->camera.generate_ray({0, 50}, {0.5f, 0.5f}), b = s.scene->camera.generate_ray({200, 50}, {0.5f, 0.5f});
    EXPECT_NEAR(length(a.o - b.o), 6, 1e-4f);
    EXPECT_NEAR(a.d.z, -1, 1e-6f);
}
