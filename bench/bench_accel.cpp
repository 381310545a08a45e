// Benchmark of the acceleration structures against each other and against Embree in the same
// process: build time, memory, SAH cost and closest/any-hit throughput on primary, diffuse-bounce
// and shadow rays, with every structure's hits checked against the first one listed. A BVH kernel
// can be named (bvh:scalar, bvh:avx2, bvh:avx512) to compare the kernels in one process, and the
// camera can be put inside the model (--eye, --look: Sponza's atrium).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include "accel/accel.h"
#include "accel/cpu_features.h"
#include "core/diagnostics.h"
#include "geometry/uv_sphere.h"
#include "core/parallel.h"
#include "math/frame.h"
#include "math/rng.h"
#include "math/warps.h"
#include "scene/loaders/json.h"
#include "scene/loaders/mesh_loader.h"
#include "scene/ray_log.h"

using namespace neumann;

namespace {

constexpr int k_exit_usage = 2;

struct Options {
    std::string mesh;
    long generate = 0;
    std::vector<std::string> accels = {"bvh", "embree"};
    std::vector<std::string> ray_sets = {"primary", "diffuse", "shadow"};
    int threads = 0;
    int repeat = 3;
    int resolution = 1024;
    bool json = false;
    bool count = false;  // print the traversal counts summed over each ray set instead of timing
    std::optional<Vec3f> eye, look;  // camera of the primary rays; default: outside, framing the box
    std::string rays_file, hits_out;
};

[[noreturn]] void usage_error(const std::string& msg) {
    std::fprintf(stderr, "neumann-bench-accel: %s\n", msg.c_str());
    std::fprintf(stderr,
                 "usage: neumann-bench-accel --mesh FILE.obj|FILE.ply | --generate N\n"
                 "       [--accel bvh,bvh-sbvh,kdtree,embree,bruteforce] [--rays primary,diffuse,shadow]\n"
                 "       [--threads N] [--repeat R] [--resolution W] [--json] [--eye X,Y,Z [--look X,Y,Z]]\n"
                 "       [--rays-file RAYS.bin --hits-out HITS.bin] [--count]\n"
                 "  bvh:scalar, bvh:avx2, bvh:avx512 (also bvh-sbvh:...): that BVH kernel (NEU_ACCEL_SIMD)\n"
                 "  embree:medium: Embree's binned SAH build without spatial splits (embree, embree:high: with them);\n"
                 "  each Embree named gets its own block of ratios\n"
                 "  --eye: primary rays start there (e.g. inside Sponza's atrium), looking at --look\n"
                 "         (default: the centre of the bounding box)\n");
    std::exit(k_exit_usage);
}

std::vector<std::string> split_list(const std::string& s) {
    std::vector<std::string> out;
    size_t start = 0;
    while (start <= s.size()) {
        const size_t comma = s.find(',', start);
        const std::string item = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (!item.empty()) out.push_back(item);
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return out;
}

long parse_int(const std::string& flag, const std::string& v, long lo, long hi) {
    char* end = nullptr;
    const long x = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end != 0 || x < lo || x > hi)
        usage_error(flag + " expects an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + v + "'");
    return x;
}

Vec3f parse_vec3(const std::string& flag, const std::string& v) {
    Vec3f p;
    char* end = nullptr;
    const char* c = v.c_str();
    for (int a = 0; a < 3; ++a) {
        p[a] = std::strtof(c, &end);
        if (end == c || !std::isfinite(p[a]) || *end != (a < 2 ? ',' : '\0'))
            usage_error(flag + " expects three finite numbers X,Y,Z, got '" + v + "'");
        c = end + 1;
    }
    return p;
}

/// "bvh:avx2" -> structure "bvh", kernel "avx2"; "embree" -> "embree", "".
std::pair<std::string, std::string> split_kernel(const std::string& name) {
    const size_t colon = name.find(':');
    if (colon == std::string::npos) return {name, ""};
    return {name.substr(0, colon), name.substr(colon + 1)};
}

Options parse_args(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) usage_error("missing value after " + a);
            return argv[++i];
        };
        if (a == "--mesh") o.mesh = value();
        else if (a == "--generate") o.generate = parse_int(a, value(), 1, 100'000'000);
        else if (a == "--accel") o.accels = split_list(value());
        else if (a == "--rays") o.ray_sets = split_list(value());
        else if (a == "--threads") o.threads = int(parse_int(a, value(), 0, 4096));
        else if (a == "--repeat") o.repeat = int(parse_int(a, value(), 1, 1000));
        else if (a == "--resolution") o.resolution = int(parse_int(a, value(), 1, 16384));
        else if (a == "--json") o.json = true;
        else if (a == "--count") o.count = true;
        else if (a == "--rays-file") o.rays_file = value();
        else if (a == "--hits-out") o.hits_out = value();
        else if (a == "--eye") o.eye = parse_vec3(a, value());
        else if (a == "--look") o.look = parse_vec3(a, value());
        else if (a == "--help" || a == "-h") usage_error("help requested");
        else usage_error("unknown argument '" + a + "'");
    }
    if (o.mesh.empty() == (o.generate == 0)) usage_error("give exactly one of --mesh FILE or --generate N");
    if (o.accels.empty()) usage_error("--accel needs at least one structure");
    for (const std::string& name : o.accels) {
        AccelKind k;
        const auto [structure, kernel] = split_kernel(name);
        if (!parse_accel_kind(structure, k)) usage_error("unknown structure '" + name + "' (bvh, bvh-sbvh, kdtree, embree, bruteforce)");
        if (!kernel.empty() && k == AccelKind::Embree) {
            if (kernel != "high" && kernel != "medium") usage_error("'" + name + "': Embree's build qualities are high, medium");
        } else if (!kernel.empty()) {
            if (k != AccelKind::Bvh && k != AccelKind::BvhSpatialSplits) usage_error("'" + name + "': only the BVHs and Embree name a variant");
            detail::SimdLevel want = detail::SimdLevel::Scalar;
            if (kernel == "avx2") want = detail::SimdLevel::Avx2;
            else if (kernel == "avx512") want = detail::SimdLevel::Avx512;
            else if (kernel != "scalar") usage_error("'" + name + "': the kernels are scalar, avx2, avx512");
            if (want > detail::cpu_simd_level()) usage_error("'" + name + "': this CPU does not run the " + kernel + " kernel");
        }
    }
    for (const std::string& r : o.ray_sets)
        if (r != "primary" && r != "diffuse" && r != "shadow") usage_error("unknown ray set '" + r + "' (primary, diffuse, shadow)");
    if (!o.hits_out.empty() && o.rays_file.empty()) usage_error("--hits-out needs --rays-file");
    if (o.look && !o.eye) usage_error("--look needs --eye");
    return o;
}

/// A bumpy closed sphere of about n triangles, for the scaling curves beyond the scanned meshes.
TriangleMesh generated_mesh(long n) {
    const int rings = std::max(4, int(std::sqrt(double(n) / 4)));
    const int segments = std::max(8, int(double(n) / (2.0 * rings)));
    return make_uv_sphere(rings, segments, [](float th, float ph) {
        return 1 + 0.08f * std::sin(9 * th) * std::cos(7 * ph) + 0.03f * std::sin(31 * th + 17 * ph);
    });
}

// --- ray sets ---------------------------------------------------------------------------------

/// Pinhole camera framing the bounding box: looks at the centre from the +z, slightly raised side
/// (all shared models are Y-up), 45 degree vertical field of view, one ray per pixel centre. With
/// --eye it stands there instead, looking at --look (default: the centre).
std::vector<Ray> primary_rays(const Bounds3f& b, int res, const Options& opt) {
    const Vec3f c = opt.look ? *opt.look : b.center();
    const float radius = 0.5f * length(b.diagonal());
    const float fov = radians(45.0f), dist = radius / std::sin(fov / 2);
    const Vec3f eye = opt.eye ? *opt.eye : c + normalize(Vec3f{0.35f, 0.3f, 1.0f}) * dist;
    if (length_squared(c - eye) == 0 || length_squared(cross(c - eye, {0, 1, 0})) == 0) {
        std::fprintf(stderr, "neumann-bench-accel: --eye must not be the point looked at nor straight above or below it\n");
        std::exit(k_exit_usage);
    }
    const Vec3f fwd = normalize(c - eye), right = normalize(cross(fwd, {0, 1, 0})), up = cross(right, fwd);
    const float h = std::tan(fov / 2);
    std::vector<Ray> rays(size_t(res) * size_t(res));
    for (int y = 0; y < res; ++y)
        for (int x = 0; x < res; ++x) {
            const float sx = (2 * (float(x) + 0.5f) / float(res) - 1) * h, sy = (1 - 2 * (float(y) + 0.5f) / float(res)) * h;
            rays[size_t(y) * size_t(res) + size_t(x)] = {eye, normalize(fwd + right * sx + up * sy)};
        }
    return rays;
}

struct SurfacePoint {
    Vec3f p, n;   // n: geometric normal, unit, facing the incoming ray
    Vec3f error;  // per-axis bound on the rounding of p
};

SurfacePoint surface_point(const TriangleMesh& m, const Ray& r, const Hit& h) {
    const Vec3f p0 = m.positions[m.indices[3 * size_t(h.prim)]], p1 = m.positions[m.indices[3 * size_t(h.prim) + 1]],
                p2 = m.positions[m.indices[3 * size_t(h.prim) + 2]];
    const float b0 = 1 - h.u - h.v;
    SurfacePoint s;
    // Barycentric interpolation is accurate to gamma(7) of the summed magnitudes (pbrt-v3, 3.9.4).
    s.p = p0 * b0 + p1 * h.u + p2 * h.v;
    s.error = (abs(p0 * b0) + abs(p1 * h.u) + abs(p2 * h.v)) * gamma_bound(7);
    s.n = normalize(cross(p1 - p0, p2 - p0));
    if (dot(s.n, r.d) > 0) s.n = -s.n;
    return s;
}

/// Moves p off the surface along the normal by more than its rounding error, to the side of w.
Vec3f offset_origin(const SurfacePoint& s, const Vec3f& w) {
    const float d = dot(abs(s.n), s.error) * 4 + 1e-30f;
    Vec3f off = s.n * d;
    if (dot(w, s.n) < 0) off = -off;
    Vec3f o = s.p + off;
    for (int a = 0; a < 3; ++a) o[a] = off[a] > 0 ? next_float_up(o[a]) : (off[a] < 0 ? next_float_down(o[a]) : o[a]);
    return o;
}

struct RaySets {
    std::vector<Ray> primary, diffuse, shadow;
};

RaySets make_ray_sets(const TriangleMesh& m, const Accel& reference, int res, const Options& opt) {
    RaySets s;
    const Bounds3f b = reference.bounds();
    s.primary = primary_rays(b, res, opt);
    std::vector<Hit> hits(s.primary.size());
    std::vector<uint8_t> hit_flag(s.primary.size());
    parallel_for(0, int64_t(s.primary.size()), [&](int64_t i) {
        hit_flag[size_t(i)] = reference.intersect(s.primary[size_t(i)], hits[size_t(i)]);
    }, 1024);
    const Vec3f light{b.center().x, b.hi.y + 0.5f * (b.hi.y - b.lo.y) + 1e-3f * length(b.diagonal()), b.center().z};
    for (size_t i = 0; i < s.primary.size(); ++i) {
        if (!hit_flag[i]) continue;
        const SurfacePoint sp = surface_point(m, s.primary[i], hits[i]);
        Pcg32 rng = Pcg32::stream(0x5eed, i);
        const Vec3f local = square_to_cosine_hemisphere({rng.next_float(), rng.next_float()});
        const Vec3f wi = Frame(sp.n).to_world(local);
        s.diffuse.push_back({offset_origin(sp, wi), wi});
        const Vec3f o = offset_origin(sp, light - sp.p);
        s.shadow.push_back({o, light - o, 0.0f, 1.0f - 1e-4f});
    }
    return s;
}

// --- traversal counts ---------------------------------------------------------------------------

/// The counts of every ray of the set summed (closest hit, or any hit for shadow rays), in chunks
/// whose sums are added in order, so the total does not depend on the threads.
TraversalCounts count_traversals(const Accel& a, const std::vector<Ray>& rays, bool any_hit) {
    constexpr int64_t chunk = 4096;
    const int64_t chunks = (int64_t(rays.size()) + chunk - 1) / chunk;
    std::vector<TraversalCounts> sums(static_cast<size_t>(chunks));
    parallel_for(0, chunks, [&](int64_t c) {
        const size_t end = std::min(rays.size(), size_t(c + 1) * chunk);
        for (size_t i = size_t(c) * chunk; i < end; ++i) {
            Hit h;
            if (any_hit) a.occluded_counted(rays[i], sums[size_t(c)]);
            else a.intersect_counted(rays[i], h, sums[size_t(c)]);
        }
    });
    TraversalCounts total;
    for (const TraversalCounts& s : sums) total += s;
    return total;
}

// --- timing -----------------------------------------------------------------------------------

struct Result {
    std::vector<float> t;        // closest hit t, +inf for a miss; for any-hit 0 (hit) or +inf
    std::vector<uint32_t> prim;  // invalid_prim for a miss or any-hit queries
};

double trace(const Accel& a, const std::vector<Ray>& rays, bool any_hit, int repeat, Result& out) {
    out.t.assign(rays.size(), infinity);
    out.prim.assign(rays.size(), invalid_prim);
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
                    if (a.intersect(rays[i], h)) { out.t[i] = h.t; out.prim[i] = h.prim; }
                }
            }
        });
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return best;
}

/// Counts the rays whose hit differs from the reference's; the first few are printed to stderr
/// (with the ray in hexadecimal floats, so it can be replayed exactly).
size_t count_mismatches(const Result& ref, const Result& r, const std::vector<Ray>& rays, const std::string& what) {
    constexpr size_t k_printed = 3;
    size_t bad = 0;
    for (size_t i = 0; i < ref.t.size(); ++i) {
        const bool ha = ref.t[i] != infinity, hb = r.t[i] != infinity;
        const bool differs = ha != hb || (ha && ref.prim[i] != r.prim[i] &&
                                          std::abs(ref.t[i] - r.t[i]) > 1e-4f * std::abs(ref.t[i]));
        if (!differs) continue;
        if (bad++ < k_printed) {
            const Ray& ray = rays[i];
            std::fprintf(stderr,
                         "mismatch %s ray %zu o=(%a,%a,%a) d=(%a,%a,%a) tmin=%a tmax=%a: "
                         "reference t=%g prim=%u, this t=%g prim=%u\n",
                         what.c_str(), i, ray.o.x, ray.o.y, ray.o.z, ray.d.x, ray.d.y, ray.d.z, ray.tmin, ray.tmax,
                         double(ref.t[i]), ref.prim[i], double(r.t[i]), r.prim[i]);
        }
    }
    return bad;
}

struct AccelReport {
    std::string name;
    AccelStats stats;
    std::vector<std::pair<std::string, double>> mrays;
    size_t mismatches = 0;
};


}  // namespace

int main(int argc, char** argv) {
    const Options opt = parse_args(argc, argv);
    set_thread_count(opt.threads);

    TriangleMesh mesh;
    std::string mesh_name;
    if (opt.generate > 0) {
        mesh = generated_mesh(opt.generate);
        mesh_name = "generated-" + std::to_string(mesh.triangle_count());
    } else {
        Diagnostics diag;
        auto loaded = load_mesh(opt.mesh, diag);
        if (!loaded || diag.has_errors()) {
            diag.print(stderr);
            std::fprintf(stderr, "neumann-bench-accel: cannot load mesh '%s'\n", opt.mesh.c_str());
            return k_exit_usage;
        }
        mesh = std::move(*loaded);
        mesh_name = opt.mesh;
    }
    std::vector<Ray> file_rays;
    if (!opt.rays_file.empty()) {
        std::string err;
        if (!read_rays_file(opt.rays_file, file_rays, err)) {
            std::fprintf(stderr, "neumann-bench-accel: %s\n", err.c_str());
            return k_exit_usage;
        }
    }
    const TriangleInput input{mesh.positions, mesh.indices};

    std::vector<AccelReport> reports;
    std::vector<std::unique_ptr<Accel>> accels;
    for (const std::string& name : opt.accels) {
        AccelKind kind;
        const auto [structure, kernel] = split_kernel(name);
        parse_accel_kind(structure, kind);
        // The structures read NEU_ACCEL_SIMD (the BVHs' kernel) or NEU_EMBREE_QUALITY when built.
        const char* variable = kind == AccelKind::Embree ? "NEU_EMBREE_QUALITY" : "NEU_ACCEL_SIMD";
        const char* outer = std::getenv(variable);
        const std::string saved = outer ? outer : "";
        if (!kernel.empty()) setenv(variable, kernel.c_str(), 1);
        auto a = build_accel(kind, input);
        if (outer) setenv(variable, saved.c_str(), 1); else unsetenv(variable);
        if (!a) {
            std::fprintf(stderr, "neumann-bench-accel: '%s' is not available in this build\n", name.c_str());
            return k_exit_usage;
        }
        reports.push_back({name, a->stats(), {}, 0});
        accels.push_back(std::move(a));
    }

    // Ray sets come from the first structure, so every structure traces the same rays.
    std::vector<std::pair<std::string, std::vector<Ray>>> sets;
    if (!file_rays.empty() || !opt.rays_file.empty()) {
        sets.push_back({"file", std::move(file_rays)});
    } else {
        RaySets rs = make_ray_sets(mesh, *accels[0], opt.resolution, opt);
        for (const std::string& r : opt.ray_sets) {
            if (r == "primary") sets.push_back({r, rs.primary});
            if (r == "diffuse") sets.push_back({r, rs.diffuse});
            if (r == "shadow") sets.push_back({r, rs.shadow});
        }
    }

    if (opt.count) {
        // One line per structure and ray set: totals over the set's rays.
        for (const auto& [set_name, rays] : sets)
            for (size_t k = 0; k < accels.size(); ++k) {
                if (!accels[k]->can_count()) {
                    std::printf("counts %s %s: not available (%s does not count its traversal)\n", reports[k].name.c_str(),
                                set_name.c_str(), reports[k].name.c_str());
                    continue;
                }
                const TraversalCounts c = count_traversals(*accels[k], rays, set_name == "shadow");
                std::printf("counts %s %s rays %zu nodes %llu boxes %llu triangles %llu cells %llu\n", reports[k].name.c_str(),
                            set_name.c_str(), rays.size(), static_cast<unsigned long long>(c.nodes),
                            static_cast<unsigned long long>(c.boxes), static_cast<unsigned long long>(c.triangles),
                            static_cast<unsigned long long>(c.cells));
            }
        return 0;
    }

    for (const auto& [set_name, rays] : sets) {
        const bool any_hit = set_name == "shadow";
        Result ref;
        for (size_t k = 0; k < accels.size(); ++k) {
            Result res;
            const double sec = trace(*accels[k], rays, any_hit, opt.repeat, res);
            reports[k].mrays.push_back({set_name, sec > 0 ? double(rays.size()) / sec * 1e-6 : 0.0});
            if (k == 0) {
                ref = std::move(res);
                if (set_name == "file" && !opt.hits_out.empty()) {
                    std::ofstream f(opt.hits_out + ".tmp", std::ios::binary);
                    for (size_t i = 0; i < rays.size(); ++i) {
                        f.write(reinterpret_cast<const char*>(&ref.t[i]), 4);
                        f.write(reinterpret_cast<const char*>(&ref.prim[i]), 4);
                    }
                    f.close();
                    if (!f || std::rename((opt.hits_out + ".tmp").c_str(), opt.hits_out.c_str()) != 0) {
                        std::fprintf(stderr, "neumann-bench-accel: cannot write '%s'\n", opt.hits_out.c_str());
                        return k_exit_usage;
                    }
                }
            } else {
                reports[k].mismatches += count_mismatches(ref, res, rays, set_name + " " + reports[k].name);
            }
        }
    }

    const size_t tris = mesh.triangle_count();
    std::vector<size_t> embree_reports;  // every Embree build named, each a yardstick of its own
    for (size_t k = 0; k < reports.size(); ++k)
        if (split_kernel(reports[k].name).first == "embree") embree_reports.push_back(k);
    if (opt.json) {
        std::printf("{\"mesh\":\"%s\",\"triangles\":%zu,\"threads\":%d,\"accels\":[", json::escape(mesh_name).c_str(), tris, thread_count());
        for (size_t k = 0; k < reports.size(); ++k) {
            const AccelReport& r = reports[k];
            std::printf("%s{\"name\":\"%s\",\"build_ms\":%.3f,\"bytes\":%zu,\"bytes_per_triangle\":%.2f,\"nodes\":%zu,"
                        "\"sah_cost\":%.4f,\"skipped\":%zu,\"mrays\":{",
                        k ? "," : "", r.name.c_str(), r.stats.build_ms, r.stats.bytes,
                        tris ? double(r.stats.bytes) / double(tris) : 0.0, r.stats.node_count, r.stats.sah_cost,
                        r.stats.skipped_triangles);
            for (size_t s = 0; s < r.mrays.size(); ++s)
                std::printf("%s\"%s\":%.4f", s ? "," : "", r.mrays[s].first.c_str(), r.mrays[s].second);
            std::printf("},\"mismatches\":%zu}", r.mismatches);
        }
        std::printf("]}\n");
        return 0;
    }

    std::printf("mesh %s: %zu triangles, %d threads, best of %d\n", mesh_name.c_str(), tris, thread_count(), opt.repeat);
    for (const auto& [set_name, rays] : sets) std::printf("  %-8s %zu rays\n", set_name.c_str(), rays.size());
    std::printf("%-14s %10s %12s %8s %10s %9s", "structure", "build ms", "bytes", "B/tri", "nodes", "SAH");
    for (const auto& s : sets) std::printf(" %9s", (s.first + " Mr/s").c_str() + 0);
    std::printf(" %10s\n", "mismatch");
    for (const AccelReport& r : reports) {
        std::printf("%-14s %10.1f %12zu %8.1f %10zu %9.2f", r.name.c_str(), r.stats.build_ms, r.stats.bytes,
                    tris ? double(r.stats.bytes) / double(tris) : 0.0, r.stats.node_count, r.stats.sah_cost);
        for (const auto& m : r.mrays) std::printf(" %9.2f", m.second);
        std::printf(" %10zu\n", r.mismatches);
    }
    for (size_t ei : embree_reports) {
        const AccelReport& e = reports[ei];
        std::printf("ratio to %s (throughput; build time as embree/ours):\n", e.name.c_str());
        for (const AccelReport& r : reports) {
            if (split_kernel(r.name).first == "embree") continue;
            std::printf("  %-10s build %.2fx", r.name.c_str(), r.stats.build_ms > 0 ? e.stats.build_ms / r.stats.build_ms : 0.0);
            for (size_t s = 0; s < r.mrays.size(); ++s)
                std::printf("  %s %.2fx", r.mrays[s].first.c_str(), e.mrays[s].second > 0 ? r.mrays[s].second / e.mrays[s].second : 0.0);
            std::printf("\n");
        }
    }
    return 0;
}
