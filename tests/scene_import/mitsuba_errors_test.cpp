// Malformed Mitsuba 3 files: each gives its message with file:line:col and no scene; what
// neumann cannot render the same way is a warning naming the element's location.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "scene_file/mitsuba/mitsuba_scene.h"
#include "import_messages.h"
#include "scene_file/scene_file.h"

using namespace neumann;

namespace {

std::string errors_of(const std::string& text, const std::string& base_dir = "") {
    return test::errors_of(load_mitsuba_scene_from_string, "s.xml", text, base_dir);
}

std::string warnings_of(const std::string& text) { return test::warnings_of(load_mitsuba_scene_from_string, "s.xml", text); }

/// A scene with a sensor and a light, so that only the message under test is reported; `rest`
/// starts on line 4.
std::string scene(const std::string& rest) {
    return "<scene version=\"3.0.0\">\n"
           "<sensor type=\"perspective\"><transform name=\"to_world\"><translate z=\"-10\"/></transform></sensor>\n"
           "<emitter type=\"constant\"/>\n" +
           rest + "</scene>\n";
}

struct TempDir {
    std::string path = testing::TempDir() + "mitsuba_include_" + std::to_string(::getpid());
    TempDir() { std::filesystem::create_directories(path); }
    ~TempDir() { std::filesystem::remove_all(path); }
    void write(const std::string& name, const std::string& text) const { std::ofstream(path + "/" + name) << text; }
};

}  // namespace

TEST(MitsubaErrors, MalformedXml) {
    EXPECT_EQ(errors_of(scene("<shape type=\"sphere\">\n")), "s.xml:5:3: error: malformed XML: Start-end tags mismatch\n");
}

TEST(MitsubaErrors, RootMustBeAScene) {
    EXPECT_EQ(errors_of("<?xml version=\"1.0\"?>\n  <shape type=\"sphere\"/>\n"),
              "s.xml:2:3: error: the file's root element must be <scene>, not <shape>\n");
}

TEST(MitsubaErrors, MissingVersion) {
    EXPECT_EQ(errors_of("<scene>\n</scene>\n"), "s.xml:1:1: error: <scene> needs the attribute 'version'\n");
}

TEST(MitsubaErrors, UnknownPluginTypeSuggestsTheClosest) {
    EXPECT_EQ(errors_of(scene("<shape type=\"spehre\"/>\n")), "s.xml:4:14: error: unknown shape type 'spehre'; did you mean 'sphere'?\n");
    EXPECT_EQ(errors_of(scene("<shape type=\"sphere\"><bsdf type=\"difuse\"/></shape>\n")),
              "s.xml:4:34: error: unknown bsdf type 'difuse'; did you mean 'diffuse'?\n");
}

TEST(MitsubaErrors, MissingRequiredAttribute) {
    EXPECT_EQ(errors_of(scene("<shape type=\"sphere\">\n  <float value=\"2\"/>\n</shape>\n")),
              "s.xml:5:3: error: <float> needs the attribute 'name'\n");
    EXPECT_EQ(errors_of(scene("<shape/>\n")), "s.xml:4:1: error: <shape> needs the attribute 'type'\n");
}

TEST(MitsubaErrors, BadNumberPointsAtIt) {
    EXPECT_EQ(errors_of(scene("<shape type=\"sphere\">\n  <point name=\"center\" value=\"1, 2.5.1, 3\"/>\n</shape>\n")),
              "s.xml:5:34: error: bad number '2.5.1'\n");
    EXPECT_EQ(errors_of(scene("<shape type=\"sphere\"><float name=\"radius\" value=\"big\"/></shape>\n")),
              "s.xml:4:50: error: bad number 'big'\n");
}

TEST(MitsubaErrors, WrongPropertyElement) {
    EXPECT_EQ(errors_of(scene("<shape type=\"sphere\"><string name=\"radius\" value=\"2\"/></shape>\n")),
              "s.xml:4:22: error: property 'radius' must be <float> or <integer>, not <string>\n");
    EXPECT_EQ(errors_of(scene("<shape type=\"sphere\"><flaot name=\"radius\" value=\"2\"/></shape>\n")),
              "s.xml:4:22: error: unknown element <flaot> inside <shape>; did you mean <float>?\n");
}

TEST(MitsubaErrors, UnknownRefIdSuggestsTheClosest) {
    EXPECT_EQ(errors_of(scene("<bsdf type=\"twosided\" id=\"white\"><bsdf type=\"diffuse\"/></bsdf>\n"
                              "<shape type=\"sphere\"><ref id=\"whte\"/></shape>\n")),
              "s.xml:5:31: error: no element has the id 'whte'; did you mean 'white'?\n");
}

TEST(MitsubaErrors, RefToTheWrongKindOfElement) {
    EXPECT_EQ(errors_of(scene("<emitter type=\"point\" id=\"lamp\"/>\n"
                              "<bsdf type=\"twosided\" id=\"w\"><bsdf type=\"diffuse\"><ref name=\"reflectance\" id=\"lamp\"/></bsdf></bsdf>\n")),
              "s.xml:5:79: error: id 'lamp' names a <emitter> (at s.xml:4:1), not <texture>\n");
}

TEST(MitsubaErrors, BsdfContainingItself) {
    EXPECT_EQ(errors_of(scene("<bsdf type=\"twosided\" id=\"loop\"><ref id=\"loop\"/></bsdf>\n")),
              "s.xml:4:1: error: bsdf 'twosided' nested more than 16 deep (does it contain itself through a <ref>?)\n");
}

TEST(MitsubaErrors, IdUsedTwice) {
    EXPECT_EQ(errors_of(scene("<bsdf type=\"dielectric\" id=\"glass\"/>\n<bsdf type=\"dielectric\" id=\"glass\"/>\n")),
              "s.xml:5:29: error: id 'glass' is used twice (first at s.xml:4:29)\n");
}

TEST(MitsubaErrors, SubstitutionWithoutADefault) {
    EXPECT_EQ(errors_of(scene("<default name=\"radius\" value=\"2\"/>\n<shape type=\"sphere\"><float name=\"radius\" value=\"$radiu\"/></shape>\n")),
              "s.xml:5:50: error: '$radiu' has no value (no <default name=\"radiu\"> before it, no -D radiu=...); did you mean '$radius'?\n");
}

TEST(MitsubaErrors, BadTransforms) {
    EXPECT_EQ(errors_of(scene("<shape type=\"sphere\"><transform name=\"to_world\">\n  <rotate angle=\"90\"/>\n</transform></shape>\n")),
              "s.xml:5:3: error: <rotate> about a zero axis (give x, y and/or z)\n");
    EXPECT_EQ(errors_of(scene("<shape type=\"sphere\"><transform name=\"to_world\">\n  <translat x=\"1\"/>\n</transform></shape>\n")),
              "s.xml:5:3: error: unknown transform operation <translat>; did you mean <translate>?\n");
    EXPECT_EQ(errors_of(scene("<shape type=\"sphere\"><transform name=\"to_world\">\n  <matrix value=\"1 0 0 0 0 1 0 0 0 0 1\"/>\n</transform></shape>\n")),
              "s.xml:5:18: error: <matrix> needs 16 (or 9) numbers, got 11\n");
    EXPECT_EQ(errors_of(scene("<shape type=\"sphere\"><transform name=\"to_world\">\n  <lookat origin=\"0 0 0\" target=\"0 0 0\"/>\n</transform></shape>\n")),
              "s.xml:5:3: error: <lookat>: 'origin' and 'target' coincide\n");
}

TEST(MitsubaErrors, MissingIncludeNamesTheInclude) {
    TempDir dir;
    dir.write("part.xml", "<scene version=\"3.0.0\">\n  <include filename=\"nowhere.xml\"/>\n</scene>\n");
    const std::string e = errors_of(scene("<include filename=\"part.xml\"/>\n"), dir.path);
    EXPECT_EQ(e, dir.path + "/part.xml:2:22: error: cannot include '" + dir.path + "/nowhere.xml': cannot open '" + dir.path +
                     "/nowhere.xml': No such file or directory\n");
}

TEST(MitsubaErrors, IncludeLoop) {
    TempDir dir;
    dir.write("a.xml", "<scene version=\"3.0.0\">\n  <include filename=\"b.xml\"/>\n</scene>\n");
    dir.write("b.xml", "<scene version=\"3.0.0\">\n<include filename=\"a.xml\"/>\n</scene>\n");
    Diagnostics diag;
    auto s = load_scene(dir.path + "/a.xml", diag);
    EXPECT_FALSE(s);
    EXPECT_EQ(diag.to_string(), dir.path + "/b.xml:2:20: error: '" + dir.path + "/a.xml' includes itself (an include loop)\n");
}

TEST(MitsubaErrors, UnsupportedShapesAndIntegrators) {
    EXPECT_EQ(errors_of(scene("<shape type=\"serialized\"><string name=\"filename\" value=\"m.serialized\"/></shape>\n")),
              "s.xml:4:14: error: shape 'serialized' is not supported (convert the mesh to .ply or .obj)\n");
    EXPECT_EQ(errors_of(scene("<integrator type=\"aov\"/>\n")),
              "s.xml:4:19: error: integrator 'aov' is not supported (supported: path, volpath, volpathmis, bdpt, ptracer, direct)\n");
}

TEST(MitsubaErrors, ThinLensNeedsItsAperture) {
    EXPECT_EQ(errors_of("<scene version=\"3\">\n<sensor type=\"thinlens\">\n  <float name=\"focus_distance\" value=\"4\"/>\n</sensor>\n"
                        "<emitter type=\"constant\"/>\n</scene>\n"),
              "s.xml:2:1: error: sensor 'thinlens' needs <float name=\"aperture_radius\">\n");
}

TEST(MitsubaErrors, BadValues) {
    EXPECT_EQ(errors_of(scene("<shape type=\"rectangle\"><boolean name=\"flip_normals\" value=\"yes\"/></shape>\n")),
              "s.xml:4:61: error: boolean 'flip_normals' must be \"true\" or \"false\", got \"yes\"\n");
    EXPECT_EQ(errors_of(scene("<integrator type=\"path\"><integer name=\"max_depth\" value=\"-2\"/></integrator>\n")),
              "s.xml:4:58: error: 'max_depth' must be -1 (no limit) or at least 0, got -2\n");
    EXPECT_EQ(errors_of(scene("<shape type=\"sphere\"><float name=\"radius\" value=\"1\"/><float name=\"radius\" value=\"2\"/></shape>\n")),
              "s.xml:4:54: error: property 'radius' is given twice (first at s.xml:4:22)\n");
}

TEST(MitsubaWarnings, WhatIsRenderedDifferentlyIsNamed) {
    EXPECT_EQ(warnings_of(scene("<shape type=\"sphere\"><bsdf type=\"diffuse\"/></shape>\n")),
              "s.xml:4:22: warning: bsdf 'diffuse' is not inside a 'twosided': Mitsuba renders the back side black, neumann scatters on both sides\n");
    EXPECT_EQ(warnings_of(scene("<shape type=\"sphere\"><float name=\"radiuss\" value=\"2\"/></shape>\n")),
              "s.xml:4:22: warning: shape 'sphere' does not support property 'radiuss'; it is ignored\n");
    EXPECT_EQ(warnings_of(scene("<bsdf type=\"roughconductor\" id=\"m\"><string name=\"material\" value=\"Au\"/></bsdf>\n"
                                "<shape type=\"cylinder\"/>\n")),
              "s.xml:5:14: warning: shape 'cylinder' is not supported; it is skipped\n"
              "s.xml:4:1: warning: bsdf 'roughconductor': the Beckmann distribution (Mitsuba's default) is rendered as GGX of the same alpha\n"
              "s.xml:4:1: warning: bsdf 'roughconductor' is not inside a 'twosided': Mitsuba renders the back side black, neumann scatters on both sides\n");
    EXPECT_EQ(warnings_of(scene("<bsdf type=\"diffuse\" id=\"a\"/>\n<bsdf type=\"plastic\" id=\"b\"/>\n<shape type=\"sphere\"><ref id=\"b\"/></shape>\n")),
              "s.xml:5:1: warning: bsdf 'plastic' is not inside a 'twosided' (nor are the bsdfs at 4:1): Mitsuba renders the back side black, "
              "neumann scatters on both sides\n");
    EXPECT_EQ(warnings_of("<scene version=\"3.0.0\"><sensor type=\"perspective\">\n  <float name=\"far_clip\" value=\"5\"/>\n"
                          "  <transform name=\"to_world\"><translate z=\"-10\"/></transform></sensor>\n"
                          "<shape type=\"sphere\"><bsdf type=\"dielectric\"/><emitter type=\"area\"/></shape></scene>\n"),
              "s.xml:2:33: warning: the scene reaches 11.0905 from the camera, beyond 'far_clip' 5: Mitsuba clips what lies farther, "
              "neumann does not clip\n");
    EXPECT_EQ(warnings_of(scene("<emitter type=\"area\" id=\"lamp\"/>\n")),
              "s.xml:4:1: warning: this area emitter is named by no shape's <ref>; it emits nothing\n");
    EXPECT_EQ(warnings_of(scene("<integrator type=\"path\"><integer name=\"max_depth\" value=\"0\"/></integrator>\n")),
              "s.xml:4:58: warning: 'max_depth' 0 renders black in Mitsuba; neumann's smallest depth shows the emitters the camera sees "
              "(Mitsuba's max_depth 1)\n");
}
