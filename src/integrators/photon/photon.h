// Photons: the vertices of light paths stored where they land on a surface with a non-delta lobe,
// for density estimation (photon mapping, PPM, SPPM; later VCM's vertex merging). Tracing is
// parallel and deterministic: light path i of iteration n draws its numbers from a stream keyed by
// (seed, n, i), and the photons of all paths are kept in path order, whatever the thread count.
#pragma once
#include <atomic>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>
#include "scene/scene.h"

namespace neumann {

struct SurfaceBsdf;

struct Photon {
    Vec3f p;           // where it landed
    Vec3f wi;          // unit, toward where it came from
    Vec3f n;           // geometric normal of the surface it landed on
    Spectrum beta;     // throughput of its light path up to here; its flux is beta / (paths traced)
    uint16_t bounces;  // scattering events before it landed (0: straight from the light)
    bool caustic;      // bounces > 0 and all of them were delta lobes (an L S+ path)
};

struct PhotonTracing {
    int64_t paths = 0;          // light paths to trace
    uint64_t seed = 1;
    int iteration = 0;          // keys the paths' numbers: each iteration traces new paths
    int max_bounces = 7;        // photons with more bounces are not stored (and paths end there)
    int min_bounces = 0;        // photons with fewer are not stored (SPPM: 1, direct light is NEE)
    bool caustics_only = false; // store only caustic photons (a caustic map)
    const std::atomic<bool>* cancel = nullptr;  // Ctrl-C: checked per chunk of paths; the set is then incomplete
};

struct PhotonSet {
    std::vector<Photon> photons;
    std::vector<Vec3f> positions;  // photons[i].p, for the range search
    uint64_t rays = 0;             // closest-hit rays traced
    int64_t paths = 0;             // light paths traced (the 1/N of the estimates)
};

/// Traces opt.paths light paths from lights chosen by power (subpath.h's start_light_path), with
/// Russian roulette on the throughput after each bounce, into out (its memory is reused).
void trace_photons(const Scene& scene, const PhotonTracing& opt, PhotonSet& out);

/// The direction a photon (arrival direction wi, on a surface of normal n) arrives from as seen at
/// a surface with BSDF bsdf. On a curved surface a photon found a little way off arrived on its own
/// tangent plane; when the two surfaces face the same way (normals within 60 degrees) its direction
/// is reflected about this tangent plane if needed, so that it arrives on the same side here as it
/// did there (the photons around a point inside a sphere would otherwise lose those that came in
/// grazing). Estimates and MIS weights must both use this direction.
Vec3f merge_direction(const SurfaceBsdf& bsdf, const Vec3f& wi, const Vec3f& n);

/// f(wo, wi) in a density estimate: the BSDF value without the cosine of wi (the density of the
/// photons on the surface holds it); zero at grazing shading angles. wi from merge_direction.
Spectrum merge_f(const SurfaceBsdf& bsdf, const Vec3f& wo, const Vec3f& wi);

/// merge_f of photon ph.
inline Spectrum merge_f(const SurfaceBsdf& bsdf, const Vec3f& wo, const Photon& ph) {
    return merge_f(bsdf, wo, merge_direction(bsdf, ph.wi, ph.n));
}

/// Radial kernels of 2-D density estimation, normalised over the disk of radius r (their integral
/// over it is 1): box 1/(pi r^2), cone 3/(pi r^2) (1 - d/r) (Jensen 2001, k = 1), Epanechnikov
/// 2/(pi r^2) (1 - d^2/r^2).
enum class DensityKernel : uint8_t { Box, Cone, Epanechnikov };
bool parse_density_kernel(const std::string& name, DensityKernel& out);
inline float kernel_weight(DensityKernel k, float d2, float r2) {
    constexpr float inv_pi_f = 0.318309886183790671538f;
    switch (k) {
        case DensityKernel::Box: return inv_pi_f / r2;
        case DensityKernel::Cone: return 3 * inv_pi_f / r2 * (1 - std::sqrt(d2 / r2));
        case DensityKernel::Epanechnikov: return 2 * inv_pi_f / r2 * (1 - d2 / r2);
    }
    return 0;
}

}  // namespace neumann
