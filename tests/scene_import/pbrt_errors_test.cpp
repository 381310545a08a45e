// Malformed pbrt-v4 files: each gives one message with file:line:col and no scene; what neumann
// cannot render the same way is a warning naming the directive's location.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "scene_file/pbrt/pbrt_scene.h"
#include "import_messages.h"
#include "scene_file/scene_file.h"

using namespace neumann;

namespace {

const char* prologue = "Camera \"perspective\"\nWorldBegin\n";

std::string errors_of(const std::string& text, const std::string& base_dir = "") {
    return test::errors_of(load_pbrt_scene_from_string, "s.pbrt", text, base_dir);
}

std::string warnings_of(const std::string& text) { return test::warnings_of(load_pbrt_scene_from_string, "s.pbrt", text); }

/// A world with a light, so that only the message under test is reported.
std::string world(const std::string& rest) {
    return std::string(prologue) + "LightSource \"point\" \"rgb I\" [1 1 1]\n" + rest;
}

}  // namespace

TEST(PbrtErrors, UnterminatedString) {
    EXPECT_EQ(errors_of(world("Shape \"sphere\n")), "s.pbrt:4:7: error: unterminated string (a string ends with '\"' on the line it starts)\n");
}

TEST(PbrtErrors, UnknownDirectiveSuggestsTheClosest) {
    EXPECT_EQ(errors_of(world("Shap \"sphere\"\n")), "s.pbrt:4:1: error: unknown directive 'Shap'; did you mean 'Shape'?\n");
}

TEST(PbrtErrors, WrongParameterType) {
    EXPECT_EQ(errors_of(world("Shape \"sphere\" \"integer radius\" [ 2 ]\n")),
              "s.pbrt:4:16: error: parameter 'radius' must be of type float, not integer\n");
}

TEST(PbrtErrors, MissingClosingBracket) {
    EXPECT_EQ(errors_of(world("Shape \"sphere\" \"float radius\" [ 2\nWorldEnd\n")),
              "s.pbrt:4:31: error: missing ']' after the values of parameter 'radius' (found 'WorldEnd' at 5:1)\n");
}

TEST(PbrtErrors, BadNumber) {
    EXPECT_EQ(errors_of(world("Translate 1 2.5.1 3\n")), "s.pbrt:4:13: error: bad number '2.5.1'\n");
}

TEST(PbrtErrors, IncludeOfAMissingFileNamesTheInclude) {
    const std::string dir = testing::TempDir() + "pbrt_include_" + std::to_string(::getpid());
    std::filesystem::create_directories(dir);
    { std::ofstream(dir + "/part.pbrt") << "Shape \"sphere\"\nInclude \"nowhere.pbrt\"\n"; }
    const std::string e = errors_of(world("Include \"part.pbrt\"\n"), dir);
    EXPECT_EQ(e, dir + "/part.pbrt:2:1: error: cannot include '" + dir + "/nowhere.pbrt': cannot open '" + dir +
                     "/nowhere.pbrt': No such file or directory\n");
    std::filesystem::remove_all(dir);
}

TEST(PbrtErrors, AttributeEndWithoutBegin) {
    EXPECT_EQ(errors_of(world("AttributeEnd\n")), "s.pbrt:4:1: error: AttributeEnd without a matching AttributeBegin\n");
}

TEST(PbrtErrors, UnknownNamedMaterialSuggestsTheClosest) {
    EXPECT_EQ(errors_of(world("MakeNamedMaterial \"white\" \"string type\" \"diffuse\"\nNamedMaterial \"whit\"\nShape \"sphere\"\n")),
              "s.pbrt:5:1: error: named material \"whit\" is not defined; did you mean \"white\"?\n");
}

TEST(PbrtErrors, UnknownParameterType) {
    EXPECT_EQ(errors_of(world("Shape \"sphere\" \"flaot radius\" 2\n")),
              "s.pbrt:4:16: error: unknown parameter type 'flaot' in \"flaot radius\"; did you mean 'float'?\n");
}

TEST(PbrtErrors, WrongCountOfPointCoordinates) {
    EXPECT_EQ(errors_of(world("Shape \"trianglemesh\" \"point3 P\" [ 0 0 0 1 0 0 0 1 ]\n")),
              "s.pbrt:4:33: error: parameter 'P' of type point3 needs a multiple of 3 numbers, got 8\n");
}

TEST(PbrtErrors, IndexOutOfRange) {
    EXPECT_EQ(errors_of(world("Shape \"trianglemesh\" \"point3 P\" [ 0 0 0 1 0 0 0 1 0 ] \"integer indices\" [ 0 1 3 ]\n")),
              "s.pbrt:4:55: error: index 3 (entry 2) is not a vertex; the mesh has 3\n");
}

TEST(PbrtErrors, TranslateWithTooFewNumbers) {
    EXPECT_EQ(errors_of(world("Translate 1 2\nShape \"sphere\"\n")),
              "s.pbrt:4:1: error: Translate needs 3 numbers, got 2 (then 'Shape')\n");
}

TEST(PbrtErrors, ShapeBeforeWorldBegin) {
    EXPECT_EQ(errors_of("Shape \"sphere\"\nWorldBegin\nLightSource \"point\"\n"),
              "s.pbrt:1:1: error: Shape is only allowed after WorldBegin\n");
}

TEST(PbrtErrors, CameraAfterWorldBegin) {
    EXPECT_EQ(errors_of(world("Camera \"perspective\"\n")), "s.pbrt:4:1: error: Camera is only allowed before WorldBegin\n");
}

TEST(PbrtErrors, UnknownObjectInstance) {
    EXPECT_EQ(errors_of(world("ObjectBegin \"tree\"\nShape \"sphere\"\nObjectEnd\nObjectInstance \"tre\"\n")),
              "s.pbrt:7:1: error: object \"tre\" is not defined; did you mean \"tree\"?\n");
}

TEST(PbrtErrors, ObjectEndWithoutBegin) {
    EXPECT_EQ(errors_of(world("ObjectEnd\n")), "s.pbrt:4:1: error: ObjectEnd without a matching ObjectBegin\n");
}

TEST(PbrtErrors, UnknownShapeType) {
    EXPECT_EQ(errors_of(world("Shape \"spere\"\n")), "s.pbrt:4:1: error: unknown shape type \"spere\"; did you mean \"sphere\"?\n");
}

TEST(PbrtErrors, UnknownMaterialType) {
    EXPECT_EQ(errors_of(world("Material \"difuse\"\n")), "s.pbrt:4:1: error: unknown material type \"difuse\"; did you mean \"diffuse\"?\n");
}

TEST(PbrtErrors, StringWhereANumberBelongs) {
    EXPECT_EQ(errors_of(world("Shape \"sphere\" \"float radius\" \"big\"\n")),
              "s.pbrt:4:31: error: parameter 'radius' of type float needs numbers\n");
}

TEST(PbrtErrors, ValueWithoutDeclaration) {
    EXPECT_EQ(errors_of(world("Shape \"sphere\" 2\n")), "s.pbrt:4:16: error: expected a directive, got a number 2\n");
}

TEST(PbrtErrors, SingularTransform) {
    EXPECT_EQ(errors_of(world("Scale 1 0 1\n")), "s.pbrt:4:1: error: Scale by zero makes the transform singular\n");
}

TEST(PbrtErrors, UnknownEscapeInString) {
    EXPECT_EQ(errors_of(world("Shape \"sph\\qere\"\n")), "s.pbrt:4:11: error: unknown escape '\\q' in a string\n");
}

TEST(PbrtErrors, ParameterGivenTwice) {
    EXPECT_EQ(errors_of(world("Shape \"sphere\" \"float radius\" 1 \"float radius\" 2\n")),
              "s.pbrt:4:33: error: parameter 'radius' is given twice (first at s.pbrt:4:16)\n");
}

TEST(PbrtErrors, MissingMeshFileNamesTheParameter) {
    const std::string dir = testing::TempDir() + "pbrt_ply_" + std::to_string(::getpid());
    std::filesystem::create_directories(dir);
    EXPECT_EQ(errors_of(world("Shape \"plymesh\" \"string filename\" \"none.ply\"\n"), dir),
              "s.pbrt:4:17: error: cannot load '" + dir + "/none.ply': cannot open '" + dir + "/none.ply': No such file or directory\n");
    std::filesystem::remove_all(dir);
}

TEST(PbrtErrors, UnclosedObjectBegin) {
    EXPECT_EQ(errors_of(world("ObjectBegin \"a\"\nShape \"sphere\"\n")), "s.pbrt:4:1: error: ObjectBegin \"a\" has no ObjectEnd\n");
}

// What neumann renders differently is never silent.
TEST(PbrtWarnings, UnsupportedFeaturesNameTheirLocation) {
    const std::string w = warnings_of(world("Shape \"sphere\" \"float radius\" 1 \"float zmax\" 0.5 \"float wobble\" 1\n"
                                            "Shape \"loopsubdiv\" \"point3 P\" [0 0 0 1 0 0 0 1 0] \"integer indices\" [0 1 2]\n"
                                            "Shape \"curve\" \"point3 P\" [0 0 0 1 0 0 0 1 0 1 1 1]\n"
                                            "Material \"coateddiffuse\"\n"
                                            "MakeNamedMedium \"fog\" \"string type\" \"homogeneous\"\n"));
    EXPECT_EQ(w, "s.pbrt:4:1: warning: partial spheres (zmin, zmax, phimax) are not supported; the whole sphere is rendered\n"
                 "s.pbrt:4:50: warning: shape \"sphere\" does not support parameter 'wobble'; it is ignored\n"
                 "s.pbrt:5:1: warning: loop subdivision surfaces are not supported; the control mesh is rendered unsubdivided\n"
                 "s.pbrt:6:1: warning: shape \"curve\" is not supported; it is skipped\n"
                 "s.pbrt:7:1: warning: material \"coateddiffuse\" is approximated by neumann's plastic (a smooth dielectric "
                 "coating over a Lambertian base)\n"
                 "s.pbrt:8:1: warning: participating media are not supported; medium \"fog\" is ignored\n");
}

TEST(PbrtWarnings, RealisticCameraIsAnErrorAndAnOrthographicLensAWarning) {
    EXPECT_EQ(errors_of("Camera \"realistic\"\nWorldBegin\nLightSource \"point\"\n"),
              "s.pbrt:1:1: error: camera \"realistic\" is not supported (neumann has perspective, thin-lens and orthographic "
              "cameras)\n");
    EXPECT_EQ(warnings_of("Camera \"orthographic\" \"float lensradius\" 0.1\nWorldBegin\nLightSource \"point\"\n"),
              "s.pbrt:1:23: warning: an orthographic camera with a lens is not supported; it is rendered in focus\n");
}

// load_scene picks the importer by the extension.
TEST(PbrtErrors, LoadSceneDispatchesOnTheExtension) {
    const std::string path = testing::TempDir() + "dispatch_" + std::to_string(::getpid()) + ".pbrt";
    { std::ofstream(path) << world("Shap \"sphere\"\n"); }
    Diagnostics diag;
    auto scene = load_scene(path, diag);
    EXPECT_FALSE(scene);
    EXPECT_EQ(diag.to_string(), path + ":4:1: error: unknown directive 'Shap'; did you mean 'Shape'?\n");
    std::filesystem::remove(path);
}
