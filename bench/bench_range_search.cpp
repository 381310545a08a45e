// Benchmark of the range-search structures on photon-like points: points on the walls of a
// Cornell-like box and its two blocks, queried at other points of the same surfaces (as camera
// hits would be), with the radius set so that a query finds about --target points. Prints build
// times on one thread and on all, memory, time per query (one thread) for radius queries on the
// hash grid and the kD-tree, k-nearest on the kD-tree, and a brute-force scan over a subset of the
// queries as the yardstick; every structure's counts on that subset are checked against it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>
#include "../tests/range_search/brute_force_points.h"
#include "core/parallel.h"
#include "math/rng.h"
#include "range_search/hash_grid.h"
#include "range_search/point_kdtree.h"

using namespace neumann;

namespace {

constexpr int k_exit_usage = 2;

struct Options {
    bool quick = false;
    double max_n = 1e7;
    long queries = 200000;
    double target = 50;  // points a radius query should find on average
};

[[noreturn]] void usage_error(const std::string& msg) {
    std::fprintf(stderr, "neumann-bench-range-search: %s\n", msg.c_str());
    std::fprintf(stderr, "usage: neumann-bench-range-search [--quick] [--max-n N] [--queries Q] [--target POINTS]\n");
    std::exit(k_exit_usage);
}

double parse_number(const std::string& flag, const char* v, double lo, double hi) {
    char* end = nullptr;
    const double x = std::strtod(v, &end);
    if (*v == 0 || *end != 0 || !(x >= lo && x <= hi))
        usage_error(flag + " expects a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return x;
}

Options parse_args(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> const char* {
            if (i + 1 >= argc) usage_error("missing value after " + a);
            return argv[++i];
        };
        if (a == "--quick") o.quick = true;
        else if (a == "--max-n") o.max_n = parse_number(a, value(), 1, 1e8);
        else if (a == "--queries") o.queries = long(parse_number(a, value(), 1, 1e8));
        else if (a == "--target") o.target = parse_number(a, value(), 1, 1e5);
        else usage_error("unknown argument '" + a + "'");
    }
    if (o.quick) {
        o.max_n = std::min(o.max_n, 1e4);
        o.queries = std::min(o.queries, 2000L);
    }
    return o;
}

// A parallelogram corner + s u + t v, s and t in [0, 1].
struct Patch {
    Vec3f corner, u, v;
    float area() const { return length(cross(u, v)); }
};

// The unit box open at z = 1 and two axis-aligned blocks standing on its floor (their four sides
// and top; the floor under them is excluded when sampling).
struct BoxScene {
    std::vector<Patch> patches;
    std::vector<Bounds3f> blocks = {{{0.13f, 0, 0.37f}, {0.43f, 0.3f, 0.67f}}, {{0.53f, 0, 0.2f}, {0.83f, 0.6f, 0.5f}}};
    std::vector<float> cdf;
    float total_area = 0;

    BoxScene() {
        patches = {{{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},
                   {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                   {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
        for (const Bounds3f& b : blocks) {
            const Vec3f d = b.diagonal();
            patches.push_back({{b.lo.x, b.hi.y, b.lo.z}, {d.x, 0, 0}, {0, 0, d.z}});  // top
            patches.push_back({b.lo, {d.x, 0, 0}, {0, d.y, 0}});
            patches.push_back({{b.lo.x, b.lo.y, b.hi.z}, {d.x, 0, 0}, {0, d.y, 0}});
            patches.push_back({b.lo, {0, d.y, 0}, {0, 0, d.z}});
            patches.push_back({{b.hi.x, b.lo.y, b.lo.z}, {0, d.y, 0}, {0, 0, d.z}});
        }
        for (const Patch& p : patches) cdf.push_back(total_area += p.area());
    }
    bool under_a_block(const Vec3f& p) const {
        for (const Bounds3f& b : blocks)
            if (p.y == 0 && p.x > b.lo.x && p.x < b.hi.x && p.z > b.lo.z && p.z < b.hi.z) return true;
        return false;
    }
    // Uniform by area; the floor under the blocks is drawn again, so the density there is zero.
    Vec3f sample(Pcg32& rng) const {
        for (;;) {
            const float a = rng.next_float() * total_area;
            const size_t i = std::min(size_t(std::upper_bound(cdf.begin(), cdf.end(), a) - cdf.begin()), patches.size() - 1);
            const Patch& p = patches[i];
            const float su = rng.next_float(), sv = rng.next_float();  // in this order on every compiler
            const Vec3f x = p.corner + p.u * su + p.v * sv;
            if (!under_a_block(x)) return x;
        }
    }
    float sampled_area() const {
        float a = total_area;
        for (const Bounds3f& b : blocks) a -= b.diagonal().x * b.diagonal().z;
        return a;
    }
};

std::vector<Vec3f> sample_points(const BoxScene& scene, size_t n, uint64_t stream) {
    std::vector<Vec3f> points(n);
    const size_t chunk = 65536;
    parallel_for(0, int64_t((n + chunk - 1) / chunk), [&](int64_t c) {
        Pcg32 rng = Pcg32::stream(2027, stream, uint64_t(c));
        for (size_t i = size_t(c) * chunk; i < std::min(n, size_t(c + 1) * chunk); ++i) points[i] = scene.sample(rng);
    });
    return points;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Best of `repeat` timings of f, in milliseconds.
template <class F> double best_ms(int repeat, F&& f) {
    double best = 1e300;
    for (int r = 0; r < repeat; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        best = std::min(best, seconds_since(t0) * 1e3);
    }
    return best;
}

// Where the timed loops leave their results, so that the compiler cannot drop them.
volatile size_t g_sink;

// Nanoseconds per query of query(q) over the queries, on the calling thread; found sums its results.
template <class Q> double ns_per_query(const std::vector<Vec3f>& queries, size_t count, size_t& found, Q&& query) {
    found = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (size_t i = 0; i < count; ++i) found += query(queries[i]);
    const double ns = seconds_since(t0) * 1e9 / double(count);
    g_sink = found;
    return ns;
}

}  // namespace

int main(int argc, char** argv) {
    const Options o = parse_args(argc, argv);
    const BoxScene scene;
    const int all_threads = thread_count();
    std::printf("range search: points on a Cornell-like box (%zu patches, area %.3f), queries at other surface points,\n"
                "radius for ~%.0f points per query; build times are rebuilds, best of 3 (1 at N >= 1e7); queries on one thread;\n"
                "brute force = scan of every point for a subset of the queries; %d threads for 'all'\n\n",
                scene.patches.size(), double(scene.sampled_area()), o.target, all_threads);
    std::printf("| N | radius | found/query | grid build ms 1t / all | tree build ms 1t / all | grid B/pt | tree B/pt "
                "| grid ns/q | tree ns/q | knn16 ns/q | knn50 ns/q | brute ns/q | grid/brute | tree/brute | checked |\n");
    std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");

    for (double n_real = o.quick ? 1e3 : 1e4; n_real <= o.max_n * 1.0001; n_real *= 10) {
        const size_t n = size_t(n_real);
        set_thread_count(0);
        const std::vector<Vec3f> points = sample_points(scene, n, 1);
        const size_t query_count = size_t(o.queries);
        const std::vector<Vec3f> queries = sample_points(scene, query_count, 2);
        // A disc of radius r on a wall holds n pi r^2 / area points; corners and edges hold fewer.
        const float radius = std::sqrt(float(o.target) * scene.sampled_area() / (float(n) * pi));
        const int repeat = n >= 10'000'000 ? 1 : 3;

        // Timed builds are rebuilds, as in a progressive renderer: a first build allocates.
        HashGrid grid;
        PointKdTree tree;
        grid.build(points, radius);
        tree.build(points);
        set_thread_count(1);
        const double grid_1t = best_ms(repeat, [&] { grid.build(points, radius); });
        const double tree_1t = best_ms(repeat, [&] { tree.build(points); });
        set_thread_count(0);
        const double grid_all = best_ms(repeat, [&] { grid.build(points, radius); });
        const double tree_all = best_ms(repeat, [&] { tree.build(points); });

        size_t found_grid = 0, found_tree = 0, found16 = 0, found50 = 0, found_brute = 0;
        const double grid_ns = ns_per_query(queries, query_count, found_grid, [&](const Vec3f& q) {
            size_t c = 0;
            grid.for_each_in_radius(q, [&](uint32_t) { ++c; });
            return c;
        });
        const double tree_ns = ns_per_query(queries, query_count, found_tree, [&](const Vec3f& q) {
            size_t c = 0;
            tree.for_each_in_radius(q, radius, [&](uint32_t) { ++c; });
            return c;
        });
        std::vector<std::pair<uint32_t, float>> nearest;
        const size_t knn_count = std::max<size_t>(1, query_count / 2);
        const double knn16_ns = ns_per_query(queries, knn_count, found16, [&](const Vec3f& q) {
            tree.k_nearest(q, 16, infinity, nearest);
            return nearest.size();
        });
        const double knn50_ns = ns_per_query(queries, knn_count, found50, [&](const Vec3f& q) {
            tree.k_nearest(q, 50, infinity, nearest);
            return nearest.size();
        });
        // The yardstick on about 2e8 point visits (at least 20 queries), checked both ways.
        const size_t brute_count = std::min(query_count, std::max<size_t>(20, size_t(2e8 / double(n))));
        const float r2 = radius * radius;
        const double brute_ns = ns_per_query(queries, brute_count, found_brute, [&](const Vec3f& q) {
            size_t c = 0;
            for (const Vec3f& p : points) c += distance_squared(p, q) <= r2;
            return c;
        });
        size_t disagreements = 0;
        for (size_t i = 0; i < std::min<size_t>(brute_count, 200); ++i) {
            const std::vector<uint32_t> expected = test::brute_force_in_radius(points, queries[i], radius);
            size_t g = 0, t = 0;
            grid.for_each_in_radius(queries[i], [&](uint32_t) { ++g; });
            tree.for_each_in_radius(queries[i], radius, [&](uint32_t) { ++t; });
            tree.k_nearest(queries[i], 16, infinity, nearest);
            const auto expected16 = test::brute_force_k_nearest(points, queries[i], 16, infinity);
            disagreements += (g != expected.size()) + (t != expected.size()) + (nearest != expected16);
        }

        std::printf("| %.0e | %.3g | %.1f | %.1f / %.1f | %.1f / %.1f | %.1f | %.1f | %.0f | %.0f | %.0f | %.0f | %.0f | %.4f | %.4f | %s |\n",
                    n_real, double(radius), double(found_grid) / double(query_count), grid_1t, grid_all, tree_1t, tree_all,
                    double(grid.memory_bytes()) / double(n), double(tree.memory_bytes()) / double(n), grid_ns, tree_ns,
                    knn16_ns, knn50_ns, brute_ns, grid_ns / brute_ns, tree_ns / brute_ns,
                    disagreements == 0 ? "ok" : ("MISMATCH " + std::to_string(disagreements)).c_str());
        std::fflush(stdout);
        if (found_grid != found_tree) {
            std::fprintf(stderr, "grid and tree found different totals: %zu and %zu\n", found_grid, found_tree);
            return 1;
        }
        if (disagreements) return 1;
    }
    return 0;
}
