// Ray throughput of two-level acceleration (accel/instance_bvh.h) on N instances of one Utah
// teapot, against the same triangles flattened into one Bvh8 and against Embree's instancing
// (one prototype scene committed once, RTC_GEOMETRY_TYPE_INSTANCE per placement), all in this
// process on the same rays. Prints memory, build time, Mrays/s and the ratios; every structure's
// hits are checked against the flattened BVH's.
//
//   neumann-bench-instances [--instances N] [--subdivisions S] [--rays N] [--threads N] [--repeat R]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>
#include "accel/instance_bvh.h"
#include "core/parallel.h"
#include "geometry/teapot.h"
#include "math/rng.h"
#include "math/warps.h"

using namespace neumann;

namespace {

struct Options {
    int instances = 10000, subdivisions = 3, threads = 0, repeat = 3;
    long rays = 1'000'000;
};

[[noreturn]] void usage(const char* why) {
    std::fprintf(stderr, "neumann-bench-instances: %s\nusage: neumann-bench-instances [--instances N] [--subdivisions S] "
                         "[--rays N] [--threads N] [--repeat R]\n", why);
    std::exit(2);
}

long parse(const char* flag, const char* v, long lo, long hi) {
    char* end = nullptr;
    const long x = std::strtol(v, &end, 10);
    if (!end || *end || x < lo || x > hi) usage((std::string(flag) + " needs an integer in [" + std::to_string(lo) + ", " +
                                                 std::to_string(hi) + "]").c_str());
    return x;
}

Options parse_args(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; i += 2) {  // an option and its value
        const std::string a = argv[i];
        if (i + 1 >= argc && a != "--help") usage((a + " needs a value").c_str());
        if (a == "--instances") o.instances = int(parse(argv[i], argv[i + 1], 1, 10'000'000));
        else if (a == "--subdivisions") o.subdivisions = int(parse(argv[i], argv[i + 1], 1, 64));
        else if (a == "--rays") o.rays = parse(argv[i], argv[i + 1], 1, 100'000'000);
        else if (a == "--threads") o.threads = int(parse(argv[i], argv[i + 1], 0, 4096));
        else if (a == "--repeat") o.repeat = int(parse(argv[i], argv[i + 1], 1, 1000));
        else usage(("unknown option " + a).c_str());
    }
    return o;
}

struct Result {
    std::vector<float> t;
};

// Best of `repeat` runs, in seconds.
double trace(const Accel& a, const std::vector<Ray>& rays, bool any_hit, int repeat, Result& out) {
    out.t.assign(rays.size(), infinity);
    constexpr int64_t chunk = 4096;
    const int64_t chunks = (int64_t(rays.size()) + chunk - 1) / chunk;
    double best = 1e30;
    for (int r = 0; r < repeat; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        parallel_for(0, chunks, [&](int64_t c) {
            const size_t end = std::min(rays.size(), size_t(c + 1) * chunk);
            for (size_t i = size_t(c) * chunk; i < end; ++i) {
                if (any_hit) {
                    out.t[i] = a.occluded(rays[i]) ? 0.0f : infinity;
                } else {
                    Hit h;
                    if (a.intersect(rays[i], h)) out.t[i] = h.t;
                }
            }
        });
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return best;
}

size_t mismatches(const Result& ref, const Result& r) {
    size_t bad = 0;
    for (size_t i = 0; i < ref.t.size(); ++i) {
        const bool ha = ref.t[i] != infinity, hb = r.t[i] != infinity;
        bad += ha != hb || (ha && std::abs(ref.t[i] - r.t[i]) > 1e-4f * std::max(1.0f, ref.t[i]));
    }
    return bad;
}

}  // namespace

int main(int argc, char** argv) {
    const Options opt = parse_args(argc, argv);
    set_thread_count(opt.threads);
    const TriangleMesh teapot = make_utah_teapot(opt.subdivisions);
    // Teapots on a square of side ~ 12 sqrt(N) with random turns, sizes and mirrorings.
    Pcg32 rng = Pcg32::stream(1, 0);
    const float side = 12.0f * std::sqrt(float(opt.instances));
    std::vector<InstanceInput> instances;
    for (int i = 0; i < opt.instances; ++i) {
        const float s = 0.5f + rng.next_float();
        const Vec3f t{side * (rng.next_float() - 0.5f), 8 * rng.next_float(), side * (rng.next_float() - 0.5f)};
        const Vec3f axis = square_to_uniform_sphere({rng.next_float(), rng.next_float()});
        instances.push_back({0, Transform::translate(t) * Transform::rotate(360 * rng.next_float(), axis) *
                                    Transform::scale({i % 5 == 0 ? -s : s, s, s})});
    }
    // The flattened scene: every vertex through its instance's transform.
    std::vector<Vec3f> positions;
    std::vector<uint32_t> indices;
    positions.reserve(teapot.positions.size() * instances.size());
    indices.reserve(teapot.indices.size() * instances.size());
    for (const InstanceInput& in : instances) {
        const uint32_t base = uint32_t(positions.size());
        for (const Vec3f& p : teapot.positions) positions.push_back(in.object_to_world.point(p));
        for (uint32_t i : teapot.indices) indices.push_back(base + i);
    }
    const TriangleInput flat_input{positions, indices};
    const TriangleInput proto_input{teapot.positions, teapot.indices};

    // Rays: half from random points above the field aimed at random points of random triangles
    // (mostly hits, camera-like), half from random points in the field in random directions
    // (diffuse-bounce-like, long and often missing); shadow rays are the first half ending 1 %
    // short of their targets.
    std::vector<Ray> rays, shadow;
    for (long i = 0; i < opt.rays; ++i) {
        Ray r;
        if (i % 2 == 0) {
            const uint32_t tri = rng.next_bounded(uint32_t(indices.size() / 3));
            float u = rng.next_float(), v = rng.next_float();
            if (u + v > 1) { u = 1 - u; v = 1 - v; }
            const Vec3f target = positions[indices[3 * tri]] * (1 - u - v) + positions[indices[3 * tri + 1]] * u +
                                 positions[indices[3 * tri + 2]] * v;
            r.o = target + Vec3f{60 * (rng.next_float() - 0.5f), 20 + 40 * rng.next_float(), 60 * (rng.next_float() - 0.5f)};
            r.d = target - r.o;
            Ray s = r;
            s.tmax = 0.99f;
            shadow.push_back(s);
        } else {
            r.o = {side * (rng.next_float() - 0.5f), 10 * rng.next_float(), side * (rng.next_float() - 0.5f)};
            r.d = square_to_uniform_sphere({rng.next_float(), rng.next_float()});
        }
        rays.push_back(r);
    }

    struct Subject {
        std::string name;
        std::unique_ptr<Accel> accel;
    };
    std::vector<Subject> subjects;
    subjects.push_back({"bvh, flattened", build_accel(AccelKind::Bvh, flat_input)});
    {
        std::vector<std::unique_ptr<Accel>> protos;
        protos.push_back(build_accel(AccelKind::Bvh, proto_input));
        subjects.push_back({"bvh, instanced", build_instance_bvh(std::move(protos), instances)});
    }
    if (auto e = build_embree_instances(std::span<const TriangleInput>(&proto_input, 1), instances))
        subjects.push_back({"embree, instanced", std::move(e)});
    else
        std::printf("(Embree is not built in: no yardstick)\n");

    std::printf("%d instances of a teapot of %zu triangles (%zu flattened); %zu rays, %zu shadow rays; %d threads\n",
                opt.instances, teapot.triangle_count(), indices.size() / 3, rays.size(), shadow.size(), thread_count());
    std::printf("%-18s %12s %10s %14s %14s %10s\n", "structure", "MB", "build ms", "closest Mr/s", "shadow Mr/s", "mismatches");
    std::vector<double> closest(subjects.size()), any(subjects.size());
    Result ref, ref_shadow;
    for (size_t k = 0; k < subjects.size(); ++k) {
        const Accel& a = *subjects[k].accel;
        Result r, rs;
        const double tc = trace(a, rays, false, opt.repeat, r), ts = trace(a, shadow, true, opt.repeat, rs);
        if (k == 0) { ref = r; ref_shadow = rs; }
        closest[k] = double(rays.size()) / tc * 1e-6;
        any[k] = double(shadow.size()) / ts * 1e-6;
        std::printf("%-18s %12.1f %10.0f %14.2f %14.2f %10zu\n", subjects[k].name.c_str(), double(a.stats().bytes) / 1e6,
                    a.stats().build_ms, closest[k], any[k], mismatches(ref, r) + mismatches(ref_shadow, rs));
    }
    std::printf("ratios: instanced / flattened: closest %.2f, shadow %.2f, memory %.4f\n", closest[1] / closest[0], any[1] / any[0],
                double(subjects[1].accel->stats().bytes) / double(subjects[0].accel->stats().bytes));
    if (subjects.size() > 2)
        std::printf("ratios: instanced / embree instanced: closest %.2f, shadow %.2f\n", closest[1] / closest[2], any[1] / any[2]);
    return 0;
}
