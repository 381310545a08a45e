// `neumann render --dump-rays`: the rays written are the rays the render traced (as many as it
// counts, with one in every 1), the same files for any thread count, and bad values are refused.
#include <gtest/gtest.h>

#include <regex>
#include <string>
#include "cli_helpers.h"
#include "scene/ray_log.h"

using namespace neumann::cli_test;

namespace {

uint64_t stats_rays(const std::string& stats_json) {
    std::smatch m;
    const std::string s = stats_json;
    if (!std::regex_search(s, m, std::regex("\"rays\": ([0-9]+)"))) return 0;
    return std::stoull(m[1]);
}

TEST(RayDump, WritesEveryTracedRayAndTheSameFilesForAnyThreadCount) {
    const std::string scene = scenes + "/cornell-box.json";
    std::string prefix[2];
    for (int t = 0; t < 2; ++t) {
        prefix[t] = scratch("dump" + std::to_string(t)).string();
        const fs::path stats = scratch("dump_stats" + std::to_string(t) + ".json");
        const CliRun r = run("render " + scene + " -o " + scratch("dump.pfm").string() +
                             " --spp 2 --resolution 24x16 -q --dump-rays-every 1 --dump-rays " + prefix[t] +
                             " --threads " + std::to_string(t + 1) + " --stats " + stats.string());
        ASSERT_EQ(r.code, 0) << r.err;
        std::vector<neumann::Ray> closest, shadow;
        std::string err;
        ASSERT_TRUE(neumann::read_rays_file(prefix[t] + ".closest.nrays", closest, err)) << err;
        ASSERT_TRUE(neumann::read_rays_file(prefix[t] + ".shadow.nrays", shadow, err)) << err;
        // The path tracer counts its camera rays, continuation rays and shadow rays: all of them.
        EXPECT_EQ(closest.size() + shadow.size(), stats_rays(slurp(stats)));
        EXPECT_GE(closest.size(), 24u * 16u * 2u);  // at least the camera rays
        EXPECT_GT(shadow.size(), 0u);
    }
    EXPECT_EQ(slurp(prefix[0] + ".closest.nrays"), slurp(prefix[1] + ".closest.nrays"));
    EXPECT_EQ(slurp(prefix[0] + ".shadow.nrays"), slurp(prefix[1] + ".shadow.nrays"));

    // One in eight keeps about an eighth.
    const std::string p8 = scratch("dump8").string();
    ASSERT_EQ(run("render " + scene + " -o " + scratch("dump.pfm").string() + " --spp 2 --resolution 24x16 -q --dump-rays " + p8 +
                  " --dump-rays-every 8").code, 0);
    std::vector<neumann::Ray> all, eighth;
    std::string err;
    ASSERT_TRUE(neumann::read_rays_file(prefix[0] + ".closest.nrays", all, err)) << err;
    ASSERT_TRUE(neumann::read_rays_file(p8 + ".closest.nrays", eighth, err)) << err;
    EXPECT_NEAR(double(eighth.size()), double(all.size()) / 8, 0.25 * double(all.size()) / 8);
}

TEST(RayDump, BadValuesAreRefused) {
    const CliRun r = run("render " + scenes + "/cornell-box.json -o " + scratch("x.pfm").string() +
                         " --spp 1 -q --dump-rays " + scratch("d").string() + " --dump-rays-every 0");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("dump-rays-every"), std::string::npos) << r.err;
    const CliRun w = run("render " + scenes + "/cornell-box.json -o " + scratch("x.pfm").string() +
                         " --spp 1 --resolution 8x8 -q --dump-rays /nonexistent-folder/d");
    EXPECT_EQ(w.code, 1);
    EXPECT_NE(w.err.find("/nonexistent-folder/d.closest.nrays"), std::string::npos) << w.err;
}

}  // namespace
