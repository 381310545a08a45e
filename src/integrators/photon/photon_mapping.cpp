#include "integrators/photon/photon_mapping.h"

#include <chrono>

#include "integrators/direct_light.h"
#include "integrators/photon/sppm.h"
#include "range_search/hash_grid.h"
#include "range_search/point_kdtree.h"

namespace neumann {

/// One photon map: the photons and both range searches over them (k nearest: the kD-tree; fixed
/// radius: the hash grid).
struct PhotonMap {
    PhotonSet set;
    PointKdTree tree;
    HashGrid grid;
};

struct PhotonMappingIntegrator::Maps {
    PhotonMap global, caustic;
    float radius = 0;
    double build_ms = 0;
    bool built = false;  // by the first pass of this render (a resumed render's first is not pass 0)
};

ParamSpec PhotonMappingIntegrator::params() {
    return {int_param("photons", 0, 0, 1 << 30, "light paths traced for the global map (0 = the image's pixel count)"),
            int_param("caustic_photons", 0, 0, 1 << 30, "light paths traced for the caustic map (0 = as many as photons)"),
            string_param("lookup", "knn", "density estimate: the k nearest photons, or all within a fixed radius",
                         {"knn", "radius"}),
            int_param("k", 50, 1, 100000, "photons per k-nearest estimate"),
            float_param("radius", 0, 0, infinity,
                        "fixed radius, or the largest k-nearest radius (0 = eight pixel widths at the look-at distance)"),
            int_param("gather_rays", 16, 0, 1 << 16,
                      "final-gather rays per camera sample (0 = read the global map at the first hit)"),
            string_param("kernel", "box", "weight of a photon by its distance", {"box", "cone", "epanechnikov"})};
}

PhotonMappingIntegrator::PhotonMappingIntegrator(const ParamSet& p)
    : photons_(p.get_int("photons")), caustic_photons_(p.get_int("caustic_photons")),
      knn_(p.get_string("lookup") == "knn"), k_(p.get_int("k")), radius_(p.get_float("radius")),
      gather_rays_(p.get_int("gather_rays")), kernel_(DensityKernel::Box) {
    parse_density_kernel(p.get_string("kernel"), kernel_);
}

PhotonMappingIntegrator::~PhotonMappingIntegrator() = default;

RenderResult PhotonMappingIntegrator::render(const Scene& scene, const RenderOptions& options) const {
    maps_ = std::make_unique<Maps>();
    RenderResult r = CameraPathIntegrator::render(scene, options);
    r.rays += maps_->global.set.rays + maps_->caustic.set.rays;
    r.extra_stats = {{"photon_paths", double(maps_->global.set.paths)},
                     {"photons_stored", double(maps_->global.set.photons.size())},
                     {"caustic_photon_paths", double(maps_->caustic.set.paths)},
                     {"caustic_photons_stored", double(maps_->caustic.set.photons.size())},
                     {"range_search_build_ms", maps_->build_ms},
                     {"radius", double(maps_->radius)}};
    maps_.reset();
    return r;
}

void PhotonMappingIntegrator::begin_pass(const Scene& scene, const RenderOptions& options, const PassInfo& pass) const {
    Maps& m = *maps_;
    if (m.built) return;  // the maps serve every pass
    m.built = true;
    const int64_t pixels = int64_t(scene.camera.width()) * scene.camera.height();
    m.radius = radius_ > 0 ? radius_ : 4 * auto_photon_radius(scene);
    PhotonTracing t;
    t.seed = options.seed;
    t.cancel = options.cancel;
    t.max_bounces = std::max(0, options.max_depth - 1);
    t.paths = photons_ > 0 ? photons_ : pixels;
    t.iteration = 0;
    trace_photons(scene, t, m.global.set);
    t.paths = caustic_photons_ > 0 ? caustic_photons_ : t.paths;
    t.iteration = 1;  // paths of their own
    t.caustics_only = true;
    trace_photons(scene, t, m.caustic.set);
    const auto t0 = std::chrono::steady_clock::now();
    for (PhotonMap* map : {&m.global, &m.caustic}) {
        if (knn_) map->tree.build(map->set.positions);
        else map->grid.build(map->set.positions, m.radius);
    }
    m.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

namespace {

/// Outgoing radiance toward wo at p from the photons of `map` with bounces in [lo, hi].
Spectrum estimate_radiance(const PhotonMap& map, bool knn, int k, float radius, DensityKernel kernel,
                           const SurfaceBsdf& bsdf, const Vec3f& p, const Vec3f& wo, int lo, int hi) {
    if (hi < lo || map.set.paths == 0 || map.set.photons.empty()) return {};
    const std::vector<Photon>& photons = map.set.photons;
    Spectrum sum(0.0f);
    if (knn) {
        thread_local std::vector<std::pair<uint32_t, float>> found;
        map.tree.k_nearest(p, k, radius, found);
        if (found.empty()) return {};
        const float r2 = int(found.size()) == k ? found.back().second : radius * radius;
        if (!(r2 > 0)) return {};
        for (const auto& [i, d2] : found) {
            const Photon& ph = photons[i];
            if (int(ph.bounces) < lo || int(ph.bounces) > hi) continue;
            sum += merge_f(bsdf, wo, ph) * ph.beta * kernel_weight(kernel, d2, r2);
        }
    } else {
        const float r2 = radius * radius;
        map.grid.for_each_in_radius(p, [&](uint32_t i) {
            const Photon& ph = photons[i];
            if (int(ph.bounces) < lo || int(ph.bounces) > hi) return;
            const float d2 = distance_squared(ph.p, p);
            if (d2 > r2) return;
            sum += merge_f(bsdf, wo, ph) * ph.beta * kernel_weight(kernel, d2, r2);
        });
    }
    return sum / float(map.set.paths);
}

}  // namespace

Spectrum PhotonMappingIntegrator::Li(const Scene& scene, const Ray& camera_ray, Sampler& sampler,
                                     const RenderOptions& options, PathCounters& counters) const {
    const Maps& m = *maps_;
    const int max_depth = options.max_depth;
    Spectrum L(0.0f), beta(1.0f);
    Ray ray = camera_ray;
    for (int depth = 0;; ++depth) {
        SurfaceHit hit;
        if (!scene.intersect(ray, hit)) {
            for (int li : scene.infinite_lights) L += beta * Le_infinite(scene.lights[size_t(li)], ray.d);
            return L;
        }
        if (hit.light >= 0) L += beta * L_emitted(scene.lights[size_t(hit.light)], hit.ng, -ray.d);
        if (depth >= max_depth) return L;
        const SurfaceBsdf bsdf(scene, hit);
        const Vec3f wo = -ray.d;
        if (bsdf.is_delta()) {
            const float u_lobe = sampler.get_1d();
            const Vec2f u_dir = sampler.get_2d();
            auto bs = bsdf.sample(wo, u_lobe, u_dir, Transport::Radiance);
            if (!bs) return L;
            beta *= bs->weight;
            ray = spawn_ray(hit, bs->wi);
            ++counters.rays;
            continue;
        }
        // The first non-delta hit x, after `depth` delta bounces.
        const float u_light = sampler.get_1d();
        const Vec2f u_pos = sampler.get_2d();
        L += beta * sampled_direct_light(scene, hit, bsdf, wo, u_light, u_pos, counters.rays);
        const int left = max_depth - depth - 1;  // bounces a photon may have had to end here
        if (gather_rays_ == 0) {
            L += beta * estimate_radiance(m.global, knn_, k_, m.radius, kernel_, bsdf, hit.p, wo, 1, left);
            return L;
        }
        L += beta * estimate_radiance(m.caustic, knn_, k_, m.radius, kernel_, bsdf, hit.p, wo, 1, left);
        // Final gather: the global map read where each gather ray first leaves a delta chain.
        Spectrum gathered(0.0f);
        for (int g = 0; g < gather_rays_; ++g) {
            const float u_lobe = sampler.get_1d();
            const Vec2f u_dir = sampler.get_2d();
            auto bs = bsdf.sample(wo, u_lobe, u_dir, Transport::Radiance);
            if (!bs) continue;
            Spectrum gb = bs->weight;
            Ray gr = spawn_ray(hit, bs->wi);
            for (int s = 0; depth + 1 + s < max_depth; ++s) {
                SurfaceHit y;
                ++counters.rays;
                if (!scene.intersect(gr, y)) break;  // light seen directly or through delta lobes: not indirect
                const SurfaceBsdf by(scene, y);
                if (!by.is_delta()) {
                    gathered += gb * estimate_radiance(m.global, knn_, k_, m.radius, kernel_, by, y.p, -gr.d, 0,
                                                       max_depth - depth - s - 2);
                    break;
                }
                const float ul = sampler.get_1d();
                const Vec2f ud = sampler.get_2d();
                auto ys = by.sample(-gr.d, ul, ud, Transport::Radiance);
                if (!ys) break;
                gb *= ys->weight;
                gr = spawn_ray(y, ys->wi);
            }
        }
        L += beta * gathered / float(gather_rays_);
        return L;
    }
}

}  // namespace neumann
