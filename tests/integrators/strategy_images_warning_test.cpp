// A strategy image that cannot be written is a warning returned in RenderResult::warnings for the
// app to print; the render itself goes on and the library prints nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "integrators/integrator.h"
#include "integrators/bdpt.h"
#include "integrators/params.h"
#include "render_helpers.h"

namespace fs = std::filesystem;
using namespace neumann;

TEST(StrategyImages, UnwritableFolderIsAReturnedWarningNotAPrintedOne) {
    auto scene = test::scene_from_json(R"({
        "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov": 40, "resolution": [8, 6]},
        "materials": {"white": {"type": "diffuse", "albedo": [0.5, 0.5, 0.5]}},
        "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "white"}],
        "lights": [{"type": "point", "position": [0, 2, 2], "intensity": [5, 5, 5]}]
    })");
    ASSERT_TRUE(scene);
    // A folder inside a regular file can be neither created nor written to.
    const fs::path blocker = fs::temp_directory_path() / ("neumann_strategies_" + std::to_string(::getpid()));
    { std::ofstream(blocker) << "not a folder"; }
    RenderOptions opt = test::options_for(scene);
    opt.spp = 1;
    opt.max_depth = 2;
    ParamSet params(BdptIntegrator::params());
    params.set("write_strategies", ParamValue{(blocker / "strategies").string()});
    auto bdpt = make_integrator("bdpt", params);
    testing::internal::CaptureStderr();
    testing::internal::CaptureStdout();
    RenderResult r = bdpt->render(*scene.scene, opt);
    const std::string printed = testing::internal::GetCapturedStdout() + testing::internal::GetCapturedStderr();
    fs::remove(blocker);
    EXPECT_EQ(printed, "");
    ASSERT_FALSE(r.warnings.empty());
    EXPECT_NE(r.warnings[0].find("strategies/s"), std::string::npos) << r.warnings[0];
    EXPECT_EQ(r.spp, 1);

    // Written normally, there is nothing to warn about.
    RenderOptions plain = test::options_for(scene);
    plain.spp = 1;
    RenderResult clean = make_integrator("bdpt")->render(*scene.scene, plain);
    EXPECT_TRUE(clean.warnings.empty());
}
