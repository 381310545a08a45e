// The ray sample of `neumann render --dump-rays`: which rays are kept depends on their bits
// alone, and the file round-trips them exactly.
#include "scene/ray_log.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>
#include <unistd.h>
#include "process_scratch.h"

namespace neumann {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return test::process_scratch_dir("neumann_raylog") / name; }

std::vector<Ray> random_rays(size_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-10, 10);
    std::vector<Ray> rays(n);
    for (Ray& r : rays) r = {{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, 0.0f, std::abs(u(rng)) + 0.5f};
    return rays;
}

bool same_bits(const Ray& a, const Ray& b) {
    const float x[8] = {a.o.x, a.o.y, a.o.z, a.d.x, a.d.y, a.d.z, a.tmin, a.tmax};
    const float y[8] = {b.o.x, b.o.y, b.o.z, b.d.x, b.d.y, b.d.z, b.tmin, b.tmax};
    for (int i = 0; i < 8; ++i)
        if (std::bit_cast<uint32_t>(x[i]) != std::bit_cast<uint32_t>(y[i])) return false;
    return true;
}

std::vector<Ray> logged(const std::vector<Ray>& closest, const std::vector<Ray>& shadow, uint32_t every, size_t limit,
                        const std::string& name, std::vector<Ray>* shadow_out = nullptr) {
    RayLog log(every, limit);
    for (const Ray& r : closest) log.offer(r, false);
    for (const Ray& r : shadow) log.offer(r, true);
    std::string err;
    const fs::path c = scratch(name + ".closest.nrays"), s = scratch(name + ".shadow.nrays");
    EXPECT_TRUE(log.write(c.string(), s.string(), err)) << err;
    std::vector<Ray> out, out_shadow;
    EXPECT_TRUE(read_rays_file(c.string(), out, err)) << err;
    EXPECT_TRUE(read_rays_file(s.string(), out_shadow, err)) << err;
    if (shadow_out) *shadow_out = out_shadow;
    return out;
}

TEST(RayLog, KeepsEveryRayWhenAskedAndRoundTripsTheirBits) {
    const auto closest = random_rays(1000, 1), shadow = random_rays(300, 2);
    std::vector<Ray> shadow_back;
    const auto back = logged(closest, shadow, 1, 1 << 20, "all", &shadow_back);
    ASSERT_EQ(back.size(), closest.size());
    ASSERT_EQ(shadow_back.size(), shadow.size());
    // Each ray read back is one of those offered, bit for bit, and each offered one is there.
    using Pair = std::pair<const std::vector<Ray>*, const std::vector<Ray>*>;
    for (const Pair& io : {Pair{&closest, &back}, Pair{&shadow, &shadow_back}}) {
        for (const Ray& r : *io.first)
            EXPECT_TRUE(std::any_of(io.second->begin(), io.second->end(), [&](const Ray& q) { return same_bits(r, q); }));
    }
}

TEST(RayLog, TheSampleDoesNotDependOnTheOrderOfOffersNorOnThreads) {
    auto rays = random_rays(20000, 3);
    const auto a = logged(rays, {}, 4, 1000, "ordered");
    std::shuffle(rays.begin(), rays.end(), std::mt19937(7));
    const auto b = logged(rays, {}, 4, 1000, "shuffled");
    // Four threads offering at once.
    RayLog log(4, 1000);
    std::vector<std::thread> workers;
    for (int t = 0; t < 4; ++t)
        workers.emplace_back([&, t] {
            for (size_t i = size_t(t); i < rays.size(); i += 4) log.offer(rays[i], false);
        });
    for (auto& w : workers) w.join();
    std::string err;
    const fs::path c = scratch("threads.closest.nrays"), s = scratch("threads.shadow.nrays");
    ASSERT_TRUE(log.write(c.string(), s.string(), err)) << err;
    std::vector<Ray> d;
    ASSERT_TRUE(read_rays_file(c.string(), d, err)) << err;
    ASSERT_EQ(a.size(), 1000u);  // about 5000 pass the 1-in-4 filter; the limit keeps 1000
    ASSERT_EQ(b.size(), a.size());
    ASSERT_EQ(d.size(), a.size());
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_TRUE(same_bits(a[i], b[i])) << i;
        EXPECT_TRUE(same_bits(a[i], d[i])) << i;
    }
}

TEST(RayLog, KeepsAboutOneRayInEvery) {
    const auto rays = random_rays(64000, 4);
    for (uint32_t every : {2u, 16u, 100u}) {
        const double kept = double(logged(rays, {}, every, 1 << 20, "every").size());
        const double p = 1.0 / every, n = double(rays.size());
        EXPECT_NEAR(kept, n * p, 5 * std::sqrt(n * p * (1 - p))) << every;
    }
}

TEST(RayLog, RejectsFilesThatAreNotRayFiles) {
    const fs::path bad = scratch("bad.nrays");
    std::ofstream(bad, std::ios::binary) << "NOTRAYS!xxxxxxxx";
    std::vector<Ray> rays;
    std::string err;
    EXPECT_FALSE(read_rays_file(bad.string(), rays, err));
    EXPECT_NE(err.find("bad.nrays"), std::string::npos) << err;
    EXPECT_NE(err.find("bad magic"), std::string::npos) << err;
    // A header that promises more rays than the file holds.
    {
        std::ofstream f(bad, std::ios::binary);
        const uint64_t count = 10;
        f.write("NRAYS1\0\0", 8);
        f.write(reinterpret_cast<const char*>(&count), 8);
        const float v[8] = {};
        f.write(reinterpret_cast<const char*>(v), sizeof v);
    }
    EXPECT_FALSE(read_rays_file(bad.string(), rays, err));
    EXPECT_NE(err.find("holds fewer"), std::string::npos) << err;
    EXPECT_FALSE(read_rays_file(scratch("missing.nrays").string(), rays, err));
    EXPECT_NE(err.find("cannot open"), std::string::npos) << err;
}

}  // namespace
}  // namespace neumann
