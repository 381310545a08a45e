// neumann-bench-accel's kernel names (bvh:scalar, bvh:avx2, bvh:avx512) and its camera inside the
// model (--eye, --look): the kernels of one run must agree ray for ray, and bad values must stop
// the bench with a message and exit status 2. Skipped when the bench is not built.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include "accel/cpu_features.h"

namespace {

const std::string k_bench = std::string(NEU_BINARY_DIR) + "/neumann-bench-accel";

struct BenchRun {
    int status = -1;
    std::string out;
};

BenchRun run(const std::string& args) {
    BenchRun r;
    const std::string cmd = k_bench + " " + args + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return r;
    std::array<char, 4096> buf;
    while (size_t n = fread(buf.data(), 1, buf.size(), p)) r.out.append(buf.data(), n);
    const int s = pclose(p);
    r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
    return r;
}

bool have_bench() { return std::filesystem::exists(k_bench); }

}  // namespace

TEST(BenchKernels, EveryKernelOfThisCpuInOneRunFromInside) {
    if (!have_bench()) GTEST_SKIP() << "no " << k_bench;
    std::string accels = "bvh:scalar";
    if (neumann::detail::cpu_simd_level() >= neumann::detail::SimdLevel::Avx2) accels += ",bvh:avx2";
    if (neumann::detail::cpu_simd_level() >= neumann::detail::SimdLevel::Avx512) accels += ",bvh:avx512";
    // --generate N: a closed bumpy sphere of radius about 1 around the origin; the eye inside it.
    const BenchRun r = run("--generate 3000 --accel " + accels + " --resolution 48 --repeat 1 --threads 1 --eye 0.1,0.2,0.1 --look 1,0.3,0.2");
    ASSERT_EQ(r.status, 0) << r.out;
    // Each structure's line ends with its mismatches against the first one.
    size_t lines = 0;
    for (size_t at = r.out.find("\nbvh:"); at != std::string::npos; at = r.out.find("\nbvh:", at + 1)) {
        const std::string line = r.out.substr(at + 1, r.out.find('\n', at + 1) - at - 1);
        EXPECT_EQ(line.substr(line.find_last_not_of("0123456789") + 1), "0") << line;
        ++lines;
    }
    EXPECT_EQ(lines, size_t(std::count(accels.begin(), accels.end(), ',') + 1)) << r.out;
    // From inside a closed mesh every primary ray hits, so each one has its diffuse bounce.
    EXPECT_NE(r.out.find("primary  2304 rays"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("diffuse  2304 rays"), std::string::npos) << r.out;
}

TEST(BenchKernels, EachEmbreeBuildQualityIsAYardstickOfItsOwn) {
    if (!have_bench()) GTEST_SKIP() << "no " << k_bench;
    const BenchRun r = run("--generate 3000 --accel embree,embree:medium,bvh --resolution 32 --repeat 1 --threads 1");
    if (r.out.find("is not available in this build") != std::string::npos) GTEST_SKIP() << "built without Embree";
    ASSERT_EQ(r.status, 0) << r.out;
    // Both Embree builds find the hits the BVH finds, and the BVH is set against each of them.
    for (const char* name : {"\nembree ", "\nembree:medium "}) {
        const size_t at = r.out.find(name);
        ASSERT_NE(at, std::string::npos) << name << r.out;
        const std::string line = r.out.substr(at + 1, r.out.find('\n', at + 1) - at - 1);
        EXPECT_EQ(line.substr(line.find_last_not_of("0123456789") + 1), "0") << line;
    }
    EXPECT_NE(r.out.find("ratio to embree (throughput"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("ratio to embree:medium (throughput"), std::string::npos) << r.out;
}

TEST(BenchKernels, BadKernelsAndCamerasAreRefused) {
    if (!have_bench()) GTEST_SKIP() << "no " << k_bench;
    const std::pair<const char*, const char*> cases[] = {
        {"--generate 10 --accel bvh:avx9", "the kernels are scalar, avx2, avx512"},
        {"--generate 10 --accel kdtree:avx2", "only the BVHs and Embree name a variant"},
        {"--generate 10 --accel embree:ultra", "Embree's build qualities are high, medium"},
        {"--generate 10 --eye 1,2", "--eye expects three finite numbers X,Y,Z, got '1,2'"},
        {"--generate 10 --eye 1,2,nan", "--eye expects three finite numbers"},
        {"--generate 10 --look 1,2,3", "--look needs --eye"},
        {"--generate 10 --eye 0.5,7,0.5 --look 0.5,0,0.5", "straight above or below"},
        {"--generate 10 --eye 1,2,3 --look 1,2,3", "must not be the point looked at"},
    };
    for (const auto& [args, message] : cases) {
        const BenchRun r = run(args);
        EXPECT_EQ(r.status, 2) << args << ": " << r.out;
        EXPECT_NE(r.out.find(message), std::string::npos) << args << ": " << r.out;
    }
}
