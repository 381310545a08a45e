// Replays the rays a render traced (`neumann render --dump-rays PREFIX`) on the scene's own
// accelerator, so the renderer's ray rate can be set against bare traversal on the same rays
// (bench/renderer_rays.py). Prints, per query kind, the rays per second of
//   traversal:  Accel::intersect / Accel::occluded (what neumann-bench-accel times), and
//   scene:      Scene::intersect / Scene::occluded (spheres, cut-outs and the hit's reconstruction).
// usage: neumann-bench-renderer-rays SCENE PREFIX [--threads N] [--repeat R] [--accel NAME]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>
#include "core/parallel.h"
#include "scene/ray_log.h"
#include "scene_file/scene_file.h"

using namespace neumann;

namespace {

constexpr int k_exit_usage = 2;

[[noreturn]] void usage(const std::string& msg) {
    std::fprintf(stderr, "neumann-bench-renderer-rays: %s\n", msg.c_str());
    std::fprintf(stderr, "usage: neumann-bench-renderer-rays SCENE PREFIX [--threads N] [--repeat R] [--accel NAME]\n"
                         "  replays PREFIX.closest.nrays and PREFIX.shadow.nrays (neumann render --dump-rays PREFIX)\n");
    std::exit(k_exit_usage);
}

/// Best wall-clock seconds of `repeat` passes over rays in chunks of 4096 on the pool; query(i)
/// returns whether ray i hit, counted so the work cannot be optimised away.
template <class Query>
double best_seconds(size_t n, int repeat, const Query& query, size_t& hits) {
    constexpr int64_t chunk = 4096;
    const int64_t chunks = (int64_t(n) + chunk - 1) / chunk;
    std::vector<size_t> chunk_hits(static_cast<size_t>(chunks));
    double best = 1e30;
    for (int r = 0; r < repeat; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        parallel_for(0, chunks, [&](int64_t c) {
            size_t h = 0;
            const size_t end = std::min(n, size_t(c + 1) * chunk);
            for (size_t i = size_t(c) * chunk; i < end; ++i) h += query(i) ? 1 : 0;
            chunk_hits[size_t(c)] = h;
        });
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    hits = 0;
    for (size_t h : chunk_hits) hits += h;
    return best;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> positional;
    int threads = 0, repeat = 3;
    std::string accel_name = "bvh";
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) usage("missing value after " + a);
            return argv[++i];
        };
        if (a == "--threads") threads = std::atoi(value().c_str());
        else if (a == "--repeat") repeat = std::max(1, std::atoi(value().c_str()));
        else if (a == "--accel") accel_name = value();
        else if (a == "--help" || a == "-h") usage("help requested");
        else if (!a.empty() && a[0] == '-') usage("unknown argument '" + a + "'");
        else positional.push_back(a);
    }
    if (positional.size() != 2) usage("give SCENE and PREFIX");
    SceneLoadOptions load;
    if (!parse_accel_kind(accel_name, load.accel)) usage("unknown structure '" + accel_name + "'");
    set_thread_count(threads);

    std::vector<Ray> closest, shadow;
    std::string err;
    if (!read_rays_file(positional[1] + ".closest.nrays", closest, err) ||
        !read_rays_file(positional[1] + ".shadow.nrays", shadow, err)) {
        std::fprintf(stderr, "neumann-bench-renderer-rays: %s\n", err.c_str());
        return k_exit_usage;
    }
    Diagnostics diag;
    LoadedScene loaded = load_scene(positional[0], diag, load);
    diag.print(stderr);
    if (!loaded || !loaded.scene->accel()) return k_exit_usage;
    const Scene& scene = *loaded.scene;
    const Accel& accel = *scene.accel();

    size_t hc = 0, hs = 0, hc2 = 0, hs2 = 0;
    const double tc = best_seconds(closest.size(), repeat, [&](size_t i) { Hit h; return accel.intersect(closest[i], h); }, hc);
    const double ts = best_seconds(shadow.size(), repeat, [&](size_t i) { return accel.occluded(shadow[i]); }, hs);
    const double sc = best_seconds(closest.size(), repeat, [&](size_t i) { SurfaceHit h; return scene.intersect(closest[i], h); }, hc2);
    const double ss = best_seconds(shadow.size(), repeat, [&](size_t i) { return scene.occluded(shadow[i]); }, hs2);
    auto mrays = [](size_t n, double s) { return s > 0 ? double(n) / s * 1e-6 : 0.0; };
    const size_t total = closest.size() + shadow.size();
    std::printf("{\"scene\":\"%s\",\"accel\":\"%s\",\"threads\":%d,\"closest_rays\":%zu,\"shadow_rays\":%zu,"
                "\"closest_hits\":%zu,\"shadow_hits\":%zu,"
                "\"traversal\":{\"closest\":%.4f,\"shadow\":%.4f,\"all\":%.4f},"
                "\"scene_queries\":{\"closest\":%.4f,\"shadow\":%.4f,\"all\":%.4f}}\n",
                positional[0].c_str(), accel.name(), thread_count(), closest.size(), shadow.size(), hc, hs,
                mrays(closest.size(), tc), mrays(shadow.size(), ts), mrays(total, tc + ts), mrays(closest.size(), sc),
                mrays(shadow.size(), ss), mrays(total, sc + ss));
    return 0;
}
