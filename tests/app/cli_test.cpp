// The neumann command as a user runs it: exit codes, messages, outputs that are never lost,
// statistics, time budgets and Ctrl-C.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "film/io/image_io.h"
#include "cli_helpers.h"
#include "shared_data.h"

namespace fs = std::filesystem;
using namespace neumann::cli_test;

namespace {


}  // namespace

TEST(Cli, MissingSceneFileIsBadInput) {
    CliRun r = run("render /nonexistent/scene.json -q");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("/nonexistent/scene.json"), std::string::npos) << r.err;
}

TEST(Cli, BrokenSceneNamesFileAndLineAndKeepsExistingOutput) {
    fs::path scene = scratch("broken.json"), out = scratch("keep.png");
    std::ofstream(scene) << "{\n  \"camera\": {\"position\": [0, 0, 1], \"look_at\": [0, 0, 0]},\n  \"materials\": {\"m\": {\"type\": \"glas\"}}\n}\n";
    std::ofstream(out) << "precious";
    CliRun r = run("render " + scene.string() + " -o " + out.string() + " -q");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(scene.string() + ":3:"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(out), "precious");
}

TEST(Cli, UnwritableOutputFailsBeforeRendering) {
    // With 2^24 samples per pixel (the most allowed) a render takes hours: answering within a few seconds proves
    // the command was refused before rendering. Killed after 3 s; 137 is timeout's "killed".
    const std::string huge = " --spp 16777216 -q";
    auto timed_code = [&](const std::string& args) {
        const auto t0 = std::chrono::steady_clock::now();
        const int status = std::system(("timeout -s KILL 3 " + exe + " " + args + " 2> /dev/null > /dev/null").c_str());
        return std::pair{WIFEXITED(status) ? WEXITSTATUS(status) : -1,
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
    };
    CliRun r = run("render " + scenes + "/cornell-box.json -o /nonexistent/dir/out.png" + huge);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("/nonexistent/dir"), std::string::npos) << r.err;
    for (const std::string args : {"-o /nonexistent/dir/out.png", "-o out.tiff", "--integrator nope", "--resolution 12by5", "--bogus-flag"}) {
        const auto [code, s] = timed_code("render " + scenes + "/cornell-box.json " + args + huge);
        EXPECT_EQ(code, 2) << args;
        EXPECT_LT(s, 2.5) << args << " took " << s << " s: it rendered before refusing";
    }
    // Negative control: the same command with valid arguments is still rendering when killed.
    const auto [code, s] = timed_code("render " + scenes + "/cornell-box.json -o " + scratch("never.png").string() + huge);
    EXPECT_EQ(code, 137) << "a valid render with 2^24 spp finished in " << s << " s: the bound proves nothing";
}

TEST(Cli, RendersEveryFormatAndWritesStats) {
    for (const char* ext : {".png", ".exr", ".pfm", ".hdr"}) {
        fs::path out = scratch(std::string("cbox") + ext), stats = scratch("stats.json");
        CliRun r = run("render " + scenes + "/cornell-box.json -o " + out.string() + " --spp 2 --resolution 32x24 --stats " +
                    stats.string() + " -q");
        ASSERT_EQ(r.code, 0) << r.err;
        neumann::Diagnostics diag;
        auto img = neumann::read_image(out.string(), diag);
        ASSERT_TRUE(img) << diag.to_string();
        EXPECT_EQ(img->width, 32);
        EXPECT_EQ(img->height, 24);
        std::string s = slurp(stats);
        for (const char* key : {"\"integrator\": \"path\"", "\"spp\": 2", "\"seconds\"", "\"threads\"", "\"rays\"",
                                "\"samples_per_second\"", "\"resolution\": [32, 24]", "\"invalid_samples\": 0"})
            EXPECT_NE(s.find(key), std::string::npos) << key << " missing in " << s;
    }
}

TEST(Cli, DashDOverridesAMitsubaDefaultAndBadOnesAreBadInput) {
    const std::string xml = std::string(NEU_SOURCE_DIR) + "/tests/data/mitsuba/cornell-box.xml";
    const fs::path out = scratch("cbox-d.exr"), stats = scratch("stats-d.json");
    CliRun r = run("render " + xml + " -o " + out.string() + " -D spp=2 -Dres=16 --stats " + stats.string() + " -q");
    ASSERT_EQ(r.code, 0) << r.err;
    neumann::Diagnostics diag;
    auto img = neumann::read_image(out.string(), diag);
    ASSERT_TRUE(img) << diag.to_string();
    EXPECT_EQ(img->width, 16);  // the file's <default name="res"> is 512
    EXPECT_NE(slurp(stats).find("\"spp\": 2"), std::string::npos) << slurp(stats);

    r = run("render " + xml + " -o " + out.string() + " -D spp");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("-D must look like NAME=VALUE (NAME of letters, digits and '_'), got 'spp'"), std::string::npos) << r.err;
    r = run("render " + xml + " -o " + out.string() + " -D 's p=1'");
    EXPECT_EQ(r.code, 2);
    r = run("render " + scenes + "/cornell-box.json -o " + out.string() + " -D spp=2");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("is not a Mitsuba .xml file"), std::string::npos) << r.err;
    r = run("render " + xml + " -o " + out.string() + " -D sp=2 -D res=8 --spp 1 -q");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("warning: -D sp=2: the scene has no <default name=\"sp\"> and no $sp"), std::string::npos) << r.err;
}

TEST(Cli, OrthographicCameraRendersWithPathAndIsRefusedByBdpt) {
    const fs::path scene = scratch("ortho.json"), out = scratch("ortho.exr");
    std::ofstream(scene) << R"({"camera": {"type": "orthographic", "position": [0, 0, 4], "look_at": [0, 0, 0], "extent": 2,
      "resolution": [8, 8]}, "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1}],
      "lights": [{"type": "environment", "radiance": [1, 1, 1]}]})";
    CliRun r = run("render " + scene.string() + " -o " + out.string() + " --spp 1 -q");
    EXPECT_EQ(r.code, 0) << r.err;
    r = run("render " + scene.string() + " -o " + out.string() + " --spp 1 --integrator bdpt -q");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("integrator 'bdpt' joins light paths to the camera, which an orthographic camera"), std::string::npos) << r.err;
}

TEST(Cli, TimeBudgetStopsAndWritesAValidImage) {
    fs::path out = scratch("timed.pfm"), stats = scratch("timed.json");
    CliRun r = run("render " + scenes + "/cornell-box.json -o " + out.string() + " --time 1 --resolution 64x64 --stats " +
                stats.string() + " -q");
    ASSERT_EQ(r.code, 0) << r.err;
    std::string s = slurp(stats);
    double seconds = std::stod(s.substr(s.find("\"seconds\": ") + 11));
    EXPECT_LT(seconds, 1.5);
    EXPECT_EQ(s.find("\"spp\": 0"), std::string::npos) << s;
}

TEST(Cli, CtrlCWritesTheImageRenderedSoFarAndExits130) {
    fs::path out = scratch("interrupted.pfm");
    fs::remove(out);
    // timeout sends SIGINT after 2 s; the render would otherwise take minutes.
    int status = std::system(("timeout --preserve-status -s INT 2 " + exe + " render " + scenes + "/cornell-box.json -o " + out.string() +
                              " --spp 100000 --resolution 64x64 -q 2>/dev/null").c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130) << "an interrupted render is not a success";
    neumann::Diagnostics diag;
    auto img = neumann::read_image(out.string(), diag);
    ASSERT_TRUE(img) << "no valid image after Ctrl-C: " << diag.to_string();
    double sum = 0;
    for (const auto& p : img->pixels) sum += p.average();
    EXPECT_GT(sum, 0);
}

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

TEST(Cli, CtrlCBeforeAnyPassFinishedStopsAtOnceAndKeepsTheExistingFile) {
    // One BDPT pass at 1024x1024 takes far longer than the test: Ctrl-C must be answered inside
    // the pass, and with no pass finished nothing may replace the file already there.
    fs::path out = scratch("precious.png");
    std::ofstream(out) << "precious";
    const auto t0 = std::chrono::steady_clock::now();
    int status = std::system(("timeout --preserve-status -s INT 1 " + exe + " render " + scenes + "/cornell-box.json -o " + out.string() +
                              " --integrator bdpt --resolution 1024x1024 --spp 64 2> " + scratch("stop.err").string())
                                 .c_str());
    const double s = seconds_since(t0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    // About a second on an idle machine; the margin is for a loaded one.
    EXPECT_LT(s, 1 + 2.5) << "Ctrl-C took " << s - 1 << " s to stop the render";
    EXPECT_EQ(slurp(out), "precious");
    const std::string err = slurp(scratch("stop.err"));
    EXPECT_NE(err.find("stopping"), std::string::npos) << err;
    EXPECT_NE(err.find("nothing written"), std::string::npos) << err;
}

TEST(Cli, CtrlCWhileLoadingKeepsTheExistingFile) {
    // The dragon is what loads slowly; dragon.json finds it through ../shared/scenes.
    NEU_REQUIRE_SHARED_FILE(std::string(NEU_SOURCE_DIR) + "/../shared/scenes/dragon/dragon_vrip.ply");
    fs::path out = scratch("dragon.png");
    std::ofstream(out) << "precious";
    // The dragon takes seconds to load and build; Ctrl-C after half a second lands in that.
    const auto t0 = std::chrono::steady_clock::now();
    int status = std::system(("timeout --preserve-status -s INT 0.5 " + exe + " render " + scenes + "/dragon.json -o " + out.string() +
                              " --spp 1 2> " + scratch("load.err").string()).c_str());
    const double s = seconds_since(t0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    EXPECT_LT(s, 2.0);
    EXPECT_EQ(slurp(out), "precious");
    EXPECT_NE(slurp(scratch("load.err")).find("nothing written"), std::string::npos);
}

TEST(Cli, TimeMustBePositive) {
    for (const char* t : {"-1", "0", "nan", "abc"}) {
        CliRun r = run("render " + scenes + "/cornell-box.json --time " + std::string(t) + " -q");
        EXPECT_EQ(r.code, 2) << t;
        EXPECT_NE(r.err.find("must be a number of seconds > 0"), std::string::npos) << r.err;
        EXPECT_EQ(r.err.find("79769"), std::string::npos) << "no 309-digit limit: " << r.err;
    }
}

TEST(Cli, ProgressLinesWhenStderrIsNotATerminal) {
    fs::path out = scratch("progress.pfm");
    CliRun r = run("render " + scenes + "/cornell-box.json -o " + out.string() + " --time 4 --resolution 64x64");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("neumann: loading "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("neumann: loaded in "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("% "), std::string::npos) << "no progress line: " << r.err;
    EXPECT_NE(r.err.find("Msamples/s  elapsed"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\r'), std::string::npos) << "a file gets lines, not a redrawn bar";
    EXPECT_NE(r.err.find(" s loading, "), std::string::npos) << "the summary says how long loading took: " << r.err;
    // --quiet silences all of it.
    r = run("render " + scenes + "/cornell-box.json -o " + out.string() + " --spp 1 --resolution 16x16 -q");
    EXPECT_EQ(r.code, 0);
    EXPECT_EQ(r.err, "");
}

TEST(Cli, InfoDescribesTheScene) {
    fs::path out = scratch("info.txt");
    int status = std::system((exe + " info " + scenes + "/cornell-box.json > " + out.string()).c_str());
    ASSERT_EQ(WEXITSTATUS(status), 0);
    std::string s = slurp(out);
    EXPECT_NE(s.find("triangles    32"), std::string::npos) << s;
    EXPECT_NE(s.find("area 1 shape of 2 triangles"), std::string::npos) << s;
}

namespace {

// The lines `neumann info` prints for a scene, one string each.
std::vector<std::string> info_lines(const std::string& scene_text, const std::string& extra = "") {
    const fs::path scene = scratch("info_scene.json"), out = scratch("info_out.txt"), err = scratch("info_err.txt");
    std::ofstream(scene) << scene_text;
    const int status = std::system((exe + " info " + scene.string() + " " + extra + " > " + out.string() + " 2> " + err.string()).c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << slurp(err);
    std::vector<std::string> lines;
    std::istringstream in(slurp(out));
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

const char* info_camera = R"("camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "resolution": [8, 6]})";

}  // namespace

TEST(Cli, InfoCountsEmittingShapesNotTheirTriangles) {
    // One emitting disk of 64 triangles is one light, beside a point light and an environment.
    const auto lines = info_lines("{" + std::string(info_camera) + R"(,
        "shapes": [{"type": "disk", "emission": 4}, {"type": "sphere", "center": [0, 0, -3]}],
        "lights": [{"type": "point", "position": [0, 2, 0], "intensity": 1}, {"type": "environment", "radiance": 0.1}]})");
    ASSERT_GE(lines.size(), 9u);
    EXPECT_EQ(lines[1], "camera       8x6, fov 40.00 deg");
    EXPECT_EQ(lines[2], "shapes       2");
    EXPECT_EQ(lines[3], "triangles    64");
    EXPECT_EQ(lines[4], "spheres      1");
    EXPECT_EQ(lines[7], "lights       3 (area 1 shape of 64 triangles, point 1, spot 0, directional 0, environment 1)");
    // Spheres and several emitting shapes, with an OBJ-like mix of counts.
    const auto mixed = info_lines("{" + std::string(info_camera) + R"(,
        "shapes": [{"type": "disk", "segments": 5, "emission": 1}, {"type": "rectangle", "emission": 2},
                   {"type": "sphere", "emission": 3}, {"type": "rectangle"}],
        "lights": [{"type": "spot", "position": [0, 2, 0], "direction": [0, -1, 0], "intensity": 1},
                   {"type": "directional", "direction": [0, -1, 0], "irradiance": 1}]})");
    ASSERT_GE(mixed.size(), 9u);
    EXPECT_EQ(mixed[7], "lights       5 (area 3 shapes of 7 triangles and 1 sphere, point 0, spot 1, directional 1, environment 0)");
}

TEST(Cli, InfoSaysWhatEmbreeDoesNotTell) {
    const std::string scene = "{" + std::string(info_camera) + R"(,
        "shapes": [{"type": "disk", "emission": 4}], "lights": [{"type": "point", "position": [0, 2, 0], "intensity": 1}]})";
    const std::regex bvh(R"(accel        bvh: built in [0-9.]+ ms, [1-9][0-9]* nodes, [0-9.]+ bytes/triangle, SAH cost [0-9]+\.[0-9][0-9], 0 triangles skipped)");
    const auto own = info_lines(scene, "--accel bvh");
    ASSERT_GE(own.size(), 10u);
    EXPECT_TRUE(std::regex_match(own[9], bvh)) << own[9];
    const auto lines = info_lines(scene, "--accel embree");
    ASSERT_GE(lines.size(), 10u);
    if (lines[9].rfind("accel        bvh", 0) == 0) GTEST_SKIP() << "built without Embree: " << lines[9];
    const std::regex embree(R"(accel        embree: built in [0-9.]+ ms, nodes n/a, [0-9.]+ bytes/triangle, SAH cost n/a, 0 triangles skipped)");
    EXPECT_TRUE(std::regex_match(lines[9], embree)) << lines[9];
}

// Floating-point traps on (docs/TESTING.md): the analytic and Cornell scenes render with every
// integrator and structure without one invalid operation, division by zero or overflow, and
// without rejected samples. A trap would end the process with SIGFPE.
TEST(Cli, FpTrapsStayQuietOnTheAnalyticScenes) {
    const fs::path stats = scratch("fp_stats.json");
    for (const char* scene : {"furnace", "cornell-box", "cornell-spheres", "caustic"}) {
        for (const char* integrator : {"path", "light", "bdpt", "ao"}) {
            CliRun r = run("render " + scenes + "/" + scene + ".json --fp-traps --spp 2 --resolution 48x48 --integrator " +
                           integrator + " --stats " + stats.string() + " -q -o " + scratch("fp.exr").string());
            EXPECT_EQ(r.code, 0) << scene << " / " << integrator << ": " << r.err;
            EXPECT_NE(slurp(stats).find("\"invalid_samples\": 0,"), std::string::npos) << scene << " / " << integrator;
        }
    }
    for (const char* accel : {"kdtree", "bvh-sbvh", "bruteforce", "embree"}) {
        CliRun r = run("render " + scenes + "/cornell-spheres.json --fp-traps --spp 2 --resolution 48x48 --accel " +
                       std::string(accel) + " -q -o " + scratch("fp.exr").string());
        EXPECT_EQ(r.code, 0) << accel << ": " << r.err;
    }
}

// The control: the environment variable turns the traps on as well, and they do fire. A scene
// whose only light has radiance 1e38 overflows as soon as the film sums two samples.
TEST(Cli, FpTrapsFire) {
    const fs::path scene = scratch("overflow.json");
    std::ofstream(scene) << R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [8, 8]},
        "shapes": [{"type": "sphere", "radius": 1}], "lights": [{"type": "environment", "radiance": 3e38}]})";
    CliRun quiet = run("render " + scene.string() + " --spp 4 -q -o " + scratch("o.exr").string());
    EXPECT_EQ(quiet.code, 0) << quiet.err;  // without traps the overflow is only an inf pixel
    CliRun trapped = run("render " + scene.string() + " --fp-traps --spp 4 -q -o " + scratch("o.exr").string());
    EXPECT_EQ(trapped.code, 128 + SIGFPE) << trapped.err;  // the shell's report of a SIGFPE death
    EXPECT_NE(trapped.err.find("floating-point trap: overflow"), std::string::npos) << trapped.err;
    const std::string env_cmd = "NEUMANN_FP_TRAPS=1 " + exe + " render " + scene.string() + " --spp 4 -q -o " +
                                scratch("o.exr").string() + " 2>/dev/null";
    const int status = std::system(env_cmd.c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 128 + SIGFPE) << status;
}

// Garbage geometry renders: 1e5 coincident copies of one triangle build and trace, and the
// zero-area triangles are skipped and reported (stderr and --stats).
TEST(Cli, DegenerateAndCoincidentTrianglesAreReportedAndSkipped) {
    const fs::path mesh = scratch("garbage.obj"), scene = scratch("garbage.json"), stats = scratch("garbage_stats.json");
    {
        std::ofstream m(mesh);
        m << "v -1 -1 0\nv 1 -1 0\nv 0 1 0\n";
        for (int i = 0; i < 100000; ++i) m << "f 1 2 3\n";
        for (int i = 0; i < 10; ++i) m << "f 1 1 2\n";
    }
    std::ofstream(scene) << R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "resolution": [16, 16]},
        "shapes": [{"type": "mesh", "file": ")" << mesh.string() << R"("}], "lights": [{"type": "environment", "radiance": 1}]})";
    CliRun r = run("render " + scene.string() + " --spp 2 --stats " + stats.string() + " -o " + scratch("g.exr").string());
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("warning: 10 of 100010 triangles are degenerate"), std::string::npos) << r.err;
    EXPECT_NE(slurp(stats).find("\"skipped_triangles\": 10,"), std::string::npos) << slurp(stats);
}

TEST(Cli, ClampMustBePositiveAndBoundsPathTracedPixels) {
    for (const char* v : {"-1", "0", "nan", "abc", "1e-60"}) {
        CliRun r = run("render " + scenes + "/cornell-box.json --clamp " + std::string(v) + " -q");
        EXPECT_EQ(r.code, 2) << v;
        EXPECT_NE(r.err.find("--clamp must be a radiance > 0"), std::string::npos) << r.err;
    }
    // The Cornell box's ceiling light is seen directly (radiance far above 2).
    fs::path out = scratch("clamped.pfm");
    ASSERT_EQ(run("render " + scenes + "/cornell-box.json -o " + out.string() + " --spp 2 --resolution 24x24 -q").code, 0);
    neumann::Diagnostics diag;
    auto free = neumann::read_image(out.string(), diag);
    ASSERT_TRUE(free) << diag.to_string();
    float free_max = 0;
    for (const auto& p : free->pixels) free_max = std::max(free_max, p.max_component());
    EXPECT_GT(free_max, 2.0f);
    CliRun r = run("render " + scenes + "/cornell-box.json -o " + out.string() + " --spp 2 --resolution 24x24 --clamp 2 -q");
    ASSERT_EQ(r.code, 0) << r.err;
    auto clamped = neumann::read_image(out.string(), diag);
    ASSERT_TRUE(clamped) << diag.to_string();
    for (const auto& p : clamped->pixels) ASSERT_LE(p.max_component(), 2.0f);
}

TEST(Cli, CropIsThatWindowOfTheFullRenderAndBadCropsAreBadInput) {
    fs::path full = scratch("full.pfm"), crop = scratch("crop.pfm");
    const std::string common = " --spp 2 --resolution 32x24 --sampler independent -q";
    ASSERT_EQ(run("render " + scenes + "/cornell-box.json -o " + full.string() + common).code, 0);
    CliRun r = run("render " + scenes + "/cornell-box.json -o " + crop.string() + common + " --crop 3,5,20,17");
    ASSERT_EQ(r.code, 0) << r.err;
    neumann::Diagnostics diag;
    auto a = neumann::read_image(full.string(), diag), b = neumann::read_image(crop.string(), diag);
    ASSERT_TRUE(a && b) << diag.to_string();
    ASSERT_EQ(b->width, 17);
    ASSERT_EQ(b->height, 12);
    for (int y = 0; y < 12; ++y)
        for (int x = 0; x < 17; ++x)
            for (int c = 0; c < 3; ++c) ASSERT_EQ(b->at(x, y)[c], a->at(x + 3, y + 5)[c]) << x << "," << y;

    std::ofstream(crop) << "precious";
    for (const char* bad : {"abc", "1,2,3", "1,2,3,4,5", "5,5,5,9", "5,9,8,9", "8,0,4,4", "-1,0,4,4", "0,0,33,24", "0,0,32,25"}) {
        CliRun e = run("render " + scenes + "/cornell-box.json -o " + crop.string() + common + " --crop " + bad);
        EXPECT_EQ(e.code, 2) << bad;
        EXPECT_NE(e.err.find("--crop"), std::string::npos) << e.err;
    }
    EXPECT_EQ(slurp(crop), "precious");
    CliRun e = run("render " + scenes + "/cornell-box.json -o " + crop.string() + common + " --crop 0,0,40,10");
    EXPECT_NE(e.err.find("not a window of the 32x24 image"), std::string::npos) << e.err;
}

#include "io/exr_channels.h"

TEST(Cli, AovLayersOfAPlaneFacingTheCamera) {
    // A diffuse plane at distance 3 perpendicular to the view, covering the left of a narrow view
    // (fov 2 degrees: the rays of one pixel are parallel to 1e-6); the right columns see the sky.
    fs::path scene = scratch("plane.json"), out = scratch("layers.exr");
    std::ofstream(scene) << R"({
      "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov": 2, "resolution": [15, 15]},
      "sampler": {"type": "independent", "spp": 4},
      "materials": {"m": {"type": "diffuse", "albedo": [0.2, 0.4, 0.6]}},
      "shapes": [{"type": "quad", "vertices": [[-1, -1, 0], [0.02, -1, 0], [0.02, 1, 0], [-1, 1, 0]], "material": "m"}],
      "lights": [{"type": "environment", "radiance": 1}]
    })";
    CliRun r = run("render " + scene.string() + " -o " + out.string() + " --aov depth,normal,albedo,variance,alpha -q");
    ASSERT_EQ(r.code, 0) << r.err;
    const neumann::test::ExrChannels e = neumann::test::read_exr_channels(out.string());
    std::vector<std::string> names;
    for (const auto& [name, values] : e.channels) names.push_back(name);
    EXPECT_EQ(names, (std::vector<std::string>{"A", "B", "G", "R", "Z", "albedo.B", "albedo.G", "albedo.R", "normal.X",
                                               "normal.Y", "normal.Z", "variance.B", "variance.G", "variance.R"}));
    EXPECT_NEAR(e.at("Z", 7, 7), 3.0f, 3.0f * 2e-6f);
    EXPECT_EQ(e.at("A", 7, 7), 1.0f);
    EXPECT_EQ(e.at("A", 0, 3), 1.0f);
    EXPECT_EQ(e.at("A", 12, 7), 0.0f);  // the sky
    EXPECT_EQ(e.at("Z", 12, 7), 0.0f);
    EXPECT_EQ(e.at("variance.R", 12, 7), 0.0f);
    EXPECT_GT(e.at("variance.R", 3, 7), 0.0f);
    EXPECT_NEAR(e.at("normal.X", 7, 7), 0.0f, 1e-6f);
    EXPECT_NEAR(e.at("normal.Y", 7, 7), 0.0f, 1e-6f);
    EXPECT_NEAR(e.at("normal.Z", 7, 7), 1.0f, 1e-6f);
    EXPECT_NEAR(e.at("albedo.R", 7, 7), 0.2f, 1e-6f);
    EXPECT_NEAR(e.at("albedo.G", 7, 7), 0.4f, 1e-6f);
    EXPECT_NEAR(e.at("albedo.B", 7, 7), 0.6f, 1e-6f);

    // A crop keeps its place in the full image.
    r = run("render " + scene.string() + " -o " + out.string() + " --aov alpha --crop 2,3,9,7 -q");
    ASSERT_EQ(r.code, 0) << r.err;
    const neumann::test::ExrChannels c = neumann::test::read_exr_channels(out.string());
    EXPECT_EQ(c.display.max.x, 14);
    EXPECT_EQ(c.data.min.x, 2);
    EXPECT_EQ(c.data.min.y, 3);
    EXPECT_EQ(c.width, 7);
    EXPECT_EQ(c.height, 4);
    EXPECT_EQ(c.channels.size(), 4u);

    // Bad requests exit 2 before rendering.
    CliRun bad = run("render " + scene.string() + " -o " + out.string() + " --aov depth,colour -q");
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.err.find("unknown --aov 'colour' (valid: alpha, albedo, normal, depth, variance)"), std::string::npos) << bad.err;
    bad = run("render " + scene.string() + " -o " + scratch("layers.png").string() + " --aov depth -q");
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.err.find("--aov needs an .exr output"), std::string::npos) << bad.err;
    // Without --aov an EXR has only R, G, B.
    ASSERT_EQ(run("render " + scene.string() + " -o " + out.string() + " -q").code, 0);
    EXPECT_EQ(neumann::test::read_exr_channels(out.string()).channels.size(), 3u);
}

// The cost view writes one EXR layer per counter beside its heat map (with --aov layers too), and
// a PNG heat map as it is, without the tone curve; Embree, which cannot count, is refused.
TEST(Cli, CostViewWritesCountLayersAndAHeatMap) {
    const fs::path exr = scratch("cost.exr"), png = scratch("cost.png");
    CliRun r = run("render " + scenes + "/cornell-box.json -o " + exr.string() +
                   " --integrator cost --spp 2 --resolution 80x60 --aov alpha -q --accel kdtree");
    ASSERT_EQ(r.code, 0) << r.err;
    const neumann::test::ExrChannels e = neumann::test::read_exr_channels(exr.string());
    std::vector<std::string> names;
    for (const auto& [name, values] : e.channels) names.push_back(name);
    EXPECT_EQ(names, (std::vector<std::string>{"A", "B", "G", "R", "cost.boxes", "cost.cells", "cost.nodes", "cost.triangles"}));
    EXPECT_GT(e.at("cost.cells", 40, 30), 0.0f);
    EXPECT_GT(e.at("cost.triangles", 40, 30), 0.0f);
    r = run("render " + scenes + "/cornell-box.json -o " + png.string() +
            " --integrator cost --spp 1 --resolution 80x60 -q --param counter=nodes --param path=true --max-depth 2");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(png));
#if defined(NEU_HAVE_EMBREE)
    r = run("render " + scenes + "/cornell-box.json -o " + png.string() + " --integrator cost --spp 1 --resolution 8x6 -q --accel embree");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("embree does not"), std::string::npos) << r.err;
#endif
    fs::remove(exr);
    fs::remove(png);
}

// info --accel-stats: the shape of each structure asked for.
TEST(Cli, InfoAccelStatsDescribesEachStructure) {
    const fs::path out = scratch("accel_stats.txt");
    const int status = std::system((exe + " info " + scenes + "/cornell-box.json --accel-stats --accel bvh,bvh-sbvh,kdtree,bruteforce > " +
                                    out.string()).c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    const std::string text = slurp(out);
    for (const char* name : {"bvh", "bvh-sbvh", "kdtree", "bruteforce"})
        EXPECT_NE(text.find(std::string("accel-stats  ") + name + "\n"), std::string::npos) << name << "\n" << text;
    for (const char* line : {"  build time ", "  memory ", "bytes/triangle", "  nodes ", "  references ", "  max depth ",
                             "  SAH cost ", "  build cost model ", "  leaves at depth ", "  leaf sizes "})
        EXPECT_NE(text.find(line), std::string::npos) << line << "\n" << text;
    const CliRun r = run("info " + scenes + "/cornell-box.json --accel-stats --accel bvh,octree");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("unknown --accel 'octree'"), std::string::npos) << r.err;
    fs::remove(out);
}

TEST(Cli, StrategyImagesThatCannotBeWrittenAreWarnedAbout) {
    // Every strategy image's name taken by a folder: each write fails, the render does not.
    const fs::path dir = scratch("strategies_blocked");
    for (int s = 0; s <= 4; ++s)
        for (int t = 0; t <= 4; ++t)
            for (const char* kind : {"weighted", "unweighted"})
                fs::create_directories(dir / ("s" + std::to_string(s) + "_t" + std::to_string(t) + "_" + kind + ".exr"));
    const fs::path out = scratch("strategies_blocked.exr");
    CliRun r = run("render " + scenes + "/cornell-box.json -o " + out.string() +
                   " --integrator bdpt --spp 1 --max-depth 3 --resolution 16x12 -q --write-strategies " + dir.string());
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("neumann: warning: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("strategies_blocked/s"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(out));
    fs::remove_all(dir);
    fs::remove(out);
}

TEST(Cli, InfoListsEveryIntegratorWithItsParameters) {
    const fs::path out = scratch("integrators.txt");
    const int status = std::system((exe + " info --integrators > " + out.string()).c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    const std::string depth =
        "           max_depth         int    default 8      in [0, 65536]    most scattering events (--max-depth; every "
        "transport integrator, and cost with path=true)\n";
    EXPECT_EQ(slurp(out),
              "path     path tracing with next-event estimation and MIS (the reference)\n" + depth +
              "           russian_roulette  bool   default true   true or false    end paths of low throughput at random (unbiased)\n"
              "           rr_depth          int    default 3      in [0, 65536]    first scattering event that Russian roulette may end\n"
              "light    light tracing: light paths joined to the camera\n" + depth +
              "bdpt     bidirectional path tracing with MIS over all (s, t) strategies\n" + depth +
              "           weights           enum   default \"recursive\" one of recursive, full_path MIS weights: recursive (Georgiev's partial sums, constant cost per vertex) or full_path (from every vertex's densities; needed by write_strategies)\n"
              "           write_strategies  string default \"\"                      folder to write each (s, t) strategy's "
              "weighted and unweighted EXR into (\"\" = none)\n"
              "photon   photon mapping: global and caustic maps, final gathering (biased; --spp: camera samples)\n" + depth +
              "           photons           int    default 0      in [0, 1073741824] light paths traced for the global map (0 = the image's pixel count)\n"
              "           caustic_photons   int    default 0      in [0, 1073741824] light paths traced for the caustic map (0 = as many as photons)\n"
              "           lookup            enum   default \"knn\"  one of knn, radius density estimate: the k nearest photons, or all within a fixed radius\n"
              "           k                 int    default 50     in [1, 100000]   photons per k-nearest estimate\n"
              "           radius            float  default 0      >= 0             fixed radius, or the largest k-nearest radius (0 = eight pixel widths at the look-at distance)\n"
              "           gather_rays       int    default 16     in [0, 65536]    final-gather rays per camera sample (0 = read the global map at the first hit)\n"
              "           kernel            enum   default \"box\"  one of box, cone, epanechnikov weight of a photon by its distance\n"
              "ppm      progressive photon mapping: one hit point per pixel, shrinking radii (--spp: iterations)\n" + depth +
              "           photons           int    default 0      in [0, 1073741824] light paths traced per iteration (0 = the image's pixel count)\n"
              "           radius            float  default 0      >= 0             initial gather radius in scene units (0 = two pixel widths at the camera's look-at distance)\n"
              "           alpha             float  default 0.6666667 in [0.001, 1]    fraction of new photons kept per iteration; radii shrink faster below 1\n"
              "sppm     stochastic progressive photon mapping (--spp: iterations)\n" + depth +
              "           photons           int    default 0      in [0, 1073741824] light paths traced per iteration (0 = the image's pixel count)\n"
              "           radius            float  default 0      >= 0             initial gather radius in scene units (0 = two pixel widths at the camera's look-at distance)\n"
              "           alpha             float  default 0.6666667 in [0.001, 1]    fraction of new photons kept per iteration; radii shrink faster below 1\n"
              "vcm      vertex connection and merging: BDPT's connections and photon merging under one MIS (--spp: iterations)\n" + depth +
              "           radius            float  default 0      >= 0             initial merging radius in scene units (0 = two pixel widths at the camera's look-at distance)\n"
              "           alpha             float  default 0.75   in [0.001, 1]    radius reduction: r_i = r_0 i^((alpha - 1) / 2); 1 keeps it fixed\n"
              "           write_techniques  string default \"\"                      folder to write connections.exr and merging.exr into, the image's two parts (\"\" = none)\n"
              "           connections       bool   default true   true or false    vertex connections (BDPT's techniques, light tracing, next-event estimation)\n"
              "           merging           bool   default true   true or false    vertex merging (density estimation at every camera vertex)\n"
              "bpm      bidirectional photon mapping: merging at every camera vertex, with MIS (--spp: iterations)\n" + depth +
              "           radius            float  default 0      >= 0             initial merging radius in scene units (0 = two pixel widths at the camera's look-at distance)\n"
              "           alpha             float  default 0.75   in [0.001, 1]    radius reduction: r_i = r_0 i^((alpha - 1) / 2); 1 keeps it fixed\n"
              "           write_techniques  string default \"\"                      folder to write connections.exr and merging.exr into, the image's two parts (\"\" = none)\n"
              "vpl      instant radiosity: virtual point lights on light paths, summed at each camera vertex (--spp: VPL sets)\n" + depth +
              "           light_paths       int    default 1024   in [1, 67108864] light paths traced per pass; each leaves a VPL at every non-delta hit\n"
              "           clamp             float  default 0      >= 0             bound on the geometry term cos cos / d^2 of a connection (0 = none; biased without compensate)\n"
              "           compensate        bool   default false  true or false    add back what the clamp removes by path-traced bias compensation\n"
              "           direct            enum   default \"nee\"  one of nee, vpl, points direct light: light sampling, the light paths' origins as VPLs, or the lights as points\n"
              "           light_points      int    default 256    in [1, 1048576]  points per pass that area and environment lights are split into (direct = points)\n"
              "lightcuts lightcuts: a light tree over VPLs and light points, refined per receiver (--spp: VPL sets)\n" + depth +
              "           light_paths       int    default 4096   in [1, 67108864] light paths traced per pass; each leaves a VPL at every non-delta hit\n"
              "           clamp             float  default 0      >= 0             bound on the geometry term cos cos / d^2 of a connection (0 = none; biased without compensate)\n"
              "           compensate        bool   default false  true or false    add back what the clamp removes by path-traced bias compensation\n"
              "           direct            enum   default \"points\" one of nee, vpl, points direct light: light sampling, the light paths' origins as VPLs, or the lights as points\n"
              "           light_points      int    default 256    in [1, 1048576]  points per pass that area and environment lights are split into (direct = points)\n"
              "           threshold         float  default 0.02   in [0, 1]        largest error bound of a cluster in a cut, relative to the cut's estimate\n"
              "           max_cut           int    default 4000   in [1, 1048576]  most clusters in a cut\n"
              "pssmlt   primary sample space MLT over BDPT: Markov chains of whole BDPT samples (--spp: mutations per pixel)\n" + depth +
              "           bootstrap         int    default 100000 in [1, 67108864] independent samples per target function that estimate its normalisation b and seed the chains\n"
              "           chains            int    default 1024   in [1, 1048576]  Markov chains in all (the image does not depend on the threads)\n"
              "           p_large           float  default 0.3    in [0, 1]        probability that a mutation is a large step (a fresh, independent sample)\n"
              "           small_step        enum   default \"exponential\" one of exponential, gaussian the small step: Kelemen's exponential perturbation or a Gaussian\n"
              "           sigma             float  default 0.015625 in [1e-05, 0.5]  small step size: the largest exponential step (the smallest is 1/64 of it) or the Gaussian's sigma\n"
              "           weights           enum   default \"recursive\" one of recursive, full_path MIS weights of each BDPT sample: recursive (Georgiev's partial sums, constant cost per vertex, Russian roulette) or full_path (from every vertex's densities, subpaths to the maximum depth)\n"
              "mmlt     multiplexed MLT: chains per path length that also choose the BDPT strategy (--spp: mutations per pixel)\n" + depth +
              "           bootstrap         int    default 100000 in [1, 67108864] independent samples per target function that estimate its normalisation b and seed the chains\n"
              "           chains            int    default 1024   in [1, 1048576]  Markov chains in all (the image does not depend on the threads)\n"
              "           p_large           float  default 0.3    in [0, 1]        probability that a mutation is a large step (a fresh, independent sample)\n"
              "           small_step        enum   default \"exponential\" one of exponential, gaussian the small step: Kelemen's exponential perturbation or a Gaussian\n"
              "           sigma             float  default 0.015625 in [1e-05, 0.5]  small step size: the largest exponential step (the smallest is 1/64 of it) or the Gaussian's sigma\n"
              "erpt     energy redistribution path tracing: BDPT samples' energy spread by short chains (--spp: mutations per pixel)\n" + depth +
              "           chain_length      int    default 64     in [1, 1048576]  mutations of each energy-redistribution chain\n"
              "           bootstrap         int    default 100000 in [1, 67108864] independent samples that estimate the mean energy, which sets the deposit\n"
              "           small_step        enum   default \"exponential\" one of exponential, gaussian the mutation: Kelemen's exponential perturbation or a Gaussian\n"
              "           sigma             float  default 0.015625 in [1e-05, 0.5]  step size: the largest exponential step (the smallest is 1/64 of it) or the Gaussian's sigma\n"
              "           weights           enum   default \"recursive\" one of recursive, full_path MIS weights of each BDPT sample: recursive (Georgiev's partial sums, constant cost per vertex, Russian roulette) or full_path (from every vertex's densities, subpaths to the maximum depth)\n"
              "ao       ambient occlusion at the first hit\n"
              "           ao_distance       float  default 0      >= 0             occluders farther than this do not count "
              "(0 = a tenth of the scene diagonal)\n"
              "normals  shading normal at the first hit, mapped to [0, 1]\n"
              "           (no parameters)\n"
              "albedo   BSDF albedo at the first hit (emission on emitters)\n"
              "           (no parameters)\n"
              "cost     traversal cost: nodes, boxes, triangles, cells per camera ray or path, as a heat map and EXR layers\n" + depth +
              "           counter           enum   default \"triangles\" one of nodes, boxes, triangles, cells the counter the heat map shows (every counter is an EXR layer)\n"
              "           path              bool   default false  true or false    count whole path-tracer walks (closest hits and shadow rays, up to max_depth) instead of the camera ray\n"
              "           scale_max         float  default 0      >= 0             the count at the top of the colour scale (0 = the image's largest pixel mean)\n"
              "           color_bar         bool   default true   true or false    draw the colour bar with its scale under the heat map\n");
    EXPECT_EQ(run("info").code, 2);  // neither a scene nor --integrators
}

namespace {

// A one-quad scene lit by a point light whose integrator block is `block`; written to a file.
std::string param_scene(const std::string& block) {
    const fs::path scene = scratch("param_scene.json");
    std::ofstream(scene) << "{\n"
                            "  \"camera\": {\"position\": [0, 0, 5], \"look_at\": [0, 0, 0], \"resolution\": [8, 6]},\n"
                            "  \"integrator\": " << block << ",\n"
                            "  \"shapes\": [{\"type\": \"quad\", \"vertices\": [[-2, -2, 0], [2, -2, 0], [2, 2, 0], [-2, 2, 0]]}],\n"
                            "  \"lights\": [{\"type\": \"point\", \"position\": [0, 0, 3], \"intensity\": 5}]\n"
                            "}\n";
    return scene.string();
}

}  // namespace

TEST(Cli, SceneIntegratorParametersAreCheckedAgainstTheDeclaration) {
    const std::string out = " -o " + scratch("params.pfm").string() + " -q";
    struct Case { std::string block, err; };
    const std::vector<Case> cases = {
        {R"({"type": "path", "russian_rulette": false})",
         ":3:34: error: unknown key 'russian_rulette' for the path integrator; did you mean 'russian_roulette'? "
         "(at integrator.russian_rulette)\n"},
        {R"({"type": "path", "rr_depth": "3"})", ":3:46: error: 'rr_depth' must be a number, not string (at integrator.rr_depth)\n"},
        {R"({"type": "path", "rr_depth": 2.5})", ":3:46: error: 'rr_depth' must be an integer, got 2.5 (at integrator.rr_depth)\n"},
        {R"({"type": "path", "rr_depth": -1})", ":3:46: error: 'rr_depth' must be in [0, 65536], got -1 (at integrator.rr_depth)\n"},
        {R"({"type": "ao", "ao_distance": -1})", ":3:47: error: 'ao_distance' must be >= 0, got -1 (at integrator.ao_distance)\n"},
        {R"({"type": "path", "russian_roulette": 1})",
         ":3:54: error: 'russian_roulette' must be true or false, not number (at integrator.russian_roulette)\n"},
        // rr is path's: for bdpt it is unknown, and far from every bdpt key.
        {R"({"type": "bdpt", "rr_depth": 2})",
         ":3:34: error: unknown key 'rr_depth' for the bdpt integrator (expected one of: weights, write_strategies) (at integrator.rr_depth)\n"},
    };
    for (const Case& c : cases) {
        const std::string scene = param_scene(c.block);
        CliRun r = run("render " + scene + out);
        EXPECT_EQ(r.code, 2) << c.block;
        EXPECT_EQ(r.err, scene + c.err) << c.block;
        CliRun info = run("info " + scene);  // info checks the block too
        EXPECT_EQ(info.code, 2) << c.block;
        EXPECT_EQ(info.err, scene + c.err) << c.block;
    }
    // The file's block is checked against its own type even when --integrator picks another, and
    // then ignored with a warning.
    const std::string scene = param_scene(R"({"type": "path", "rr_depth": 1})");
    CliRun r = run("render " + scene + " --integrator ao" + out);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, scene + ":3:17: warning: the parameters of the 'path' integrator are ignored: --integrator chose 'ao' "
                             "(at integrator)\n");
    EXPECT_EQ(run("render " + param_scene(R"({"type": "path", "rr_depht": 1})") + " --integrator ao" + out).code, 2);
}

TEST(Cli, ParamOptionIsCheckedAgainstTheChosenIntegrator) {
    const std::string scene = param_scene(R"({"type": "path"})");
    const std::string out = " -o " + scratch("params.pfm").string() + " -q";
    struct Case { std::string args, err; };
    const std::vector<Case> cases = {
        {"--param russian_rulette=false",
         "--param russian_rulette=false: unknown parameter 'russian_rulette' for the path integrator; did you mean "
         "'russian_roulette'?"},
        {"--param russian_roulette=maybe", "--param russian_roulette=maybe: 'russian_roulette' must be true or false, got 'maybe'"},
        {"--param rr_depth=x", "--param rr_depth=x: 'rr_depth' must be a number, got 'x'"},
        {"--param rr_depth=70000", "--param rr_depth=70000: 'rr_depth' must be in [0, 65536], got 70000"},
        {"--param rr_depth", "--param must look like NAME=VALUE, got 'rr_depth'"},
        {"--integrator ao --param rr_depth=2",
         "--param rr_depth=2: unknown parameter 'rr_depth' for the ao integrator (expected one of: ao_distance)"},
        {"--integrator ao --param ao_distance=-0.5", "--param ao_distance=-0.5: 'ao_distance' must be >= 0, got -0.5"},
    };
    for (const Case& c : cases) {
        CliRun r = run("render " + scene + " " + c.args + out);
        EXPECT_EQ(r.code, 2) << c.args;
        EXPECT_EQ(r.err, "neumann: error: " + c.err + "\n") << c.args;
    }
    EXPECT_EQ(run("render " + scene + " --param russian_roulette=false --param rr_depth=1" + out).code, 0);
}

TEST(Cli, ParamValuesReachTheIntegrator) {
    // Same seed, different parameter: a different image. rr_depth 0 lets Russian roulette end
    // paths at the first bounce; off, it never does.
    const std::string scene = scenes + "/cornell-box.json";
    auto render_to = [&](const std::string& name, const std::string& args) {
        const fs::path out = scratch(name);
        CliRun r = run("render " + scene + " --spp 2 --resolution 16x16 --seed 3 -q -o " + out.string() + " " + args);
        EXPECT_EQ(r.code, 0) << r.err;
        return slurp(out);
    };
    const std::string on = render_to("rr_on.pfm", "--param rr_depth=0");
    EXPECT_NE(on, render_to("rr_off.pfm", "--param rr_depth=0 --param russian_roulette=false"));
    EXPECT_EQ(on, render_to("rr_on_again.pfm", "--param rr_depth=0"));
    EXPECT_NE(render_to("ao_near.pfm", "--integrator ao --param ao_distance=0.01"),
              render_to("ao_default.pfm", "--integrator ao"));
}

TEST(Cli, WriteStrategiesIsShortForTheBdptParameter) {
    const std::string scene = param_scene(R"({"type": "bdpt", "max_depth": 2})");
    for (const std::string& how : {std::string("--write-strategies "), std::string("--param write_strategies=")}) {
        const fs::path dir = scratch("strategies_" + std::to_string(how.size()));
        fs::remove_all(dir);
        fs::create_directories(dir);
        CliRun r = run("render " + scene + " --spp 1 -q -o " + scratch("bdpt.pfm").string() + " " + how + dir.string());
        EXPECT_EQ(r.code, 0) << how << r.err;
        EXPECT_TRUE(fs::exists(dir / "s1_t2_weighted.exr")) << how;
        EXPECT_TRUE(fs::exists(dir / "s0_t2_unweighted.exr")) << how;
    }
    EXPECT_EQ(run("render " + scene + " --integrator path --write-strategies " + scratch("x").string() + " -q").code, 2);
}

TEST(Cli, WriteTechniquesWritesTheConnectionAndMergingImages) {
    const fs::path dir = scratch("techniques");
    fs::remove_all(dir);
    CliRun r = run("render " + scenes + "/cornell-box.json --integrator path --write-techniques " + dir.string() + " -q");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--write-techniques needs --integrator vcm or bpm"), std::string::npos) << r.err;
    r = run("render " + scenes + "/cornell-box.json --integrator vcm --spp 2 --resolution 32x32 -o " + scratch("t.exr").string() +
            " --write-techniques " + dir.string() + " -q");
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f : {"connections.exr", "merging.exr"}) {
        neumann::Diagnostics diag;
        auto img = neumann::read_image((dir / f).string(), diag);
        ASSERT_TRUE(img) << f << ": " << diag.to_string();
        EXPECT_EQ(img->width, 32) << f;
    }
}
