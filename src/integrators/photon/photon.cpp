#include "integrators/photon/photon.h"

#include <cmath>

#include "core/parallel.h"
#include "integrators/sample_streams.h"
#include "integrators/subpath.h"
#include "integrators/surface.h"

namespace neumann {

namespace {

constexpr int64_t photon_paths_per_chunk = 4096;

/// One light path; appends its photons to out.
void trace_path(const Scene& scene, const PhotonTracing& opt, int64_t path, std::vector<Photon>& out, uint64_t& rays) {
    RngStream rng{Pcg32::stream(hash_combine(opt.seed, 0x70686f746f6eull), uint64_t(uint32_t(opt.iteration)), uint64_t(path))};
    const std::optional<LightPathStart> start = start_light_path(scene, rng);
    if (!start) return;
    Ray ray = start->ray;
    Spectrum beta = start->beta;
    bool all_delta = true;  // every bounce so far scattered by a Dirac lobe
    for (int bounces = 0; bounces <= opt.max_bounces; ++bounces) {
        SurfaceHit hit;
        ++rays;
        if (!scene.intersect(ray, hit)) return;
        const SurfaceBsdf bsdf(scene, hit);
        const Vec3f wo = -ray.d;
        if (!bsdf.is_delta() && bounces >= opt.min_bounces) {
            const bool caustic = bounces > 0 && all_delta;
            if (!opt.caustics_only || caustic) out.push_back(Photon{hit.p, wo, hit.ng, beta, uint16_t(bounces), caustic});
        }
        if (bounces == opt.max_bounces) return;
        const float u_lobe = rng.get_1d();
        const Vec2f u = rng.get_2d();
        auto bs = bsdf.sample(wo, u_lobe, u, Transport::Importance);
        if (!bs) return;
        const Spectrum next = beta * bs->weight;
        // Russian roulette by the change of throughput: paths that lose flux end early, the
        // survivors carry it on (unbiased), so each photon's flux stays about the light's share.
        const float before = beta.max_component(), after = next.max_component();
        const float q = before > 0 ? std::min(1.0f, after / before) : 0.0f;
        if (!(q > 0) || rng.get_1d() >= q) return;
        beta = next / q;
        if (!beta.is_valid()) return;
        all_delta = all_delta && bs->is_delta;
        if (opt.caustics_only && !all_delta) return;  // no caustic can follow a non-delta bounce
        ray = spawn_ray(hit, bs->wi);
    }
}

}  // namespace

void trace_photons(const Scene& scene, const PhotonTracing& opt, PhotonSet& out) {
    const int64_t chunks = (opt.paths + photon_paths_per_chunk - 1) / photon_paths_per_chunk;
    std::vector<std::vector<Photon>> per_chunk(static_cast<size_t>(std::max<int64_t>(chunks, 0)));
    std::vector<uint64_t> chunk_rays(per_chunk.size(), 0);
    parallel_for(0, chunks, [&](int64_t c) {
        // The driver drops a pass interrupted here, as it drops one interrupted in its pixels.
        if (opt.cancel && opt.cancel->load(std::memory_order_relaxed)) return;
        std::vector<Photon>& v = per_chunk[size_t(c)];
        v.reserve(size_t(photon_paths_per_chunk) * 2);
        const int64_t end = std::min(opt.paths, (c + 1) * photon_paths_per_chunk);
        for (int64_t i = c * photon_paths_per_chunk; i < end; ++i) trace_path(scene, opt, i, v, chunk_rays[size_t(c)]);
    });
    size_t total = 0;
    for (const auto& v : per_chunk) total += v.size();
    out.photons.clear();
    out.photons.reserve(total);
    out.rays = 0;
    for (size_t c = 0; c < per_chunk.size(); ++c) {
        out.photons.insert(out.photons.end(), per_chunk[c].begin(), per_chunk[c].end());
        out.rays += chunk_rays[c];
    }
    out.positions.resize(out.photons.size());
    for (size_t i = 0; i < out.photons.size(); ++i) out.positions[i] = out.photons[i].p;
    out.paths = std::max<int64_t>(opt.paths, 0);
}

Vec3f merge_direction(const SurfaceBsdf& bsdf, const Vec3f& wi, const Vec3f& n) {
    const float facing = dot(n, bsdf.ng);
    if (!(std::abs(facing) > 0.5f)) return wi;
    const float cos_here = dot(wi, bsdf.ng);
    const bool want_positive = (dot(wi, n) > 0) == (facing > 0);
    return (cos_here > 0) == want_positive ? wi : wi - bsdf.ng * (2 * cos_here);
}

Spectrum merge_f(const SurfaceBsdf& bsdf, const Vec3f& wo, const Vec3f& wi) {
    const float cos_s = std::abs(dot(bsdf.frame.n, wi));
    if (!(cos_s > 1e-6f)) return {};
    return bsdf.eval(wo, wi, Transport::Radiance) / cos_s;
}

bool parse_density_kernel(const std::string& name, DensityKernel& out) {
    if (name == "box") out = DensityKernel::Box;
    else if (name == "cone") out = DensityKernel::Cone;
    else if (name == "epanechnikov") out = DensityKernel::Epanechnikov;
    else return false;
    return true;
}

}  // namespace neumann
