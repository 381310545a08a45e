// Virtual lights for many-light methods (instant radiosity, Keller 1997; lightcuts, Walter et al.
// 2005): light-path vertices on non-delta surfaces (virtual point lights, VPLs), light-path origins,
// and the scene's lights as points (area and environment lights split into points and directions).
// Each is a light the receiver connects to with one shadow ray. Tracing is parallel and
// deterministic: light path i of pass n draws its numbers from a stream keyed by (seed, n, i), and
// the lights are kept in path order within each depth class, whatever the thread count.
// docs/many_lights.md.
#pragma once
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>
#include "integrators/surface.h"

namespace neumann {

enum class VirtualLightKind : uint8_t {
    Surface,      // a light-path vertex on a non-delta surface: reflects, by its BSDF, the light that arrived there
    Emitter,      // a point on an area light: its radiance times |cos| over d^2
    Point,        // a point or spot light: its own intensity toward the receiver over d^2
    Directional,  // a direction: a directional light, or a direction of an environment light
};

/// How a light path's origin or the scene's lights enter the estimate of direct light.
enum class DirectLight : uint8_t {
    Nee,     // light sampling at the receiver (one shadow ray per receiver; not in the light set)
    Origins, // the light paths' origins as virtual lights (instant radiosity's own direct light)
    Points,  // every point, spot and directional light once; area and environment lights split into points
};
bool parse_direct_light(const std::string& name, DirectLight& out);

struct VirtualLight {
    Vec3f p;          // position (Surface, Emitter, Point)
    Vec3f n;          // Surface: shading normal on the side it reflects to; Emitter: the emitting
                      // surface's normal; Directional: the way the light travels (unit)
    Vec3f wi;         // Surface: unit, toward where its light came from
    Vec3f p_error;    // Surface, Emitter: floating-point error bound of p (the shadow ray stops short of it)
    Spectrum weight;  // Surface: light-path throughput / N; Emitter: area per point (or 1 / (choice
                      // density N)); Point: 1 / (choice N) or 1; Directional: radiance / (density N)
    int32_t light = -1;   // Emitter, Point: index of the scene light
    uint32_t bsdf = 0;    // Surface: index into VirtualLightSet::bsdfs
    uint16_t events = 0;  // scattering events on the light's side of a connection: 0 for a light,
                          // k + 1 for a Surface VPL after k bounces
    VirtualLightKind kind = VirtualLightKind::Surface;
    bool two_sided = false;  // Emitter: emits on both sides; Surface: reflects to both sides (transmission)
};

struct VirtualLightSet {
    std::vector<VirtualLight> lights;  // by events, then in the order of their light paths
    std::vector<SurfaceBsdf> bsdfs;    // of the Surface lights
    std::vector<uint32_t> events_end;  // events_end[e]: how many lights have at most e events
    int64_t paths = 0;                 // light paths traced (the N of the weights)
    uint64_t rays = 0;                 // closest-hit rays traced for them
    size_t surface_lights = 0;         // VPLs on surfaces (the rest are lights and their points)

    /// How many lights (a prefix of `lights`) have at most max_events events; 0 when max_events < 0.
    size_t usable(int max_events) const {
        if (max_events < 0 || events_end.empty()) return 0;
        return events_end[size_t(std::min<int>(max_events, int(events_end.size()) - 1))];
    }
};

struct VirtualLightTracing {
    int64_t paths = 0;       // light paths to trace
    uint64_t seed = 1;
    int iteration = 0;       // keys the paths' numbers (the pass's first sample)
    int max_events = 0;      // lights with more events are not stored (max_depth - 1)
    DirectLight direct = DirectLight::Nee;
    int light_points = 256;  // Points: points and directions that area and environment lights share, by power
    float weight_scale = 1;  // a deliberate defect for negative-control tests (1 = none)
    const std::atomic<bool>* cancel = nullptr;  // Ctrl-C: checked per chunk of paths; the set is then incomplete
};

/// Traces opt.paths light paths (subpath.h's start_light_path, Russian roulette on the change of
/// throughput) and stores a Surface VPL at every non-delta hit, the origins when opt.direct is
/// Origins, and the scene's lights as points when it is Points, into out (its memory is reused).
void trace_virtual_lights(const Scene& scene, const VirtualLightTracing& opt, VirtualLightSet& out);

/// The geometry term |cos_x| |cos_y| / d^2 of a connection and the fraction of it a clamp keeps:
/// min(1, bound / G); 1 when bound is 0 (off) or G is not above it.
inline float clamp_scale(float g, float bound) { return bound > 0 && g > bound ? bound / g : 1.0f; }
/// The part a clamp removes, (1 - bound / G)+: what bias compensation adds back.
inline float clamp_residual(float g, float bound) { return bound > 0 && g > bound ? 1 - bound / g : 0.0f; }

/// A virtual light's contribution at receiver x (outgoing direction wo) before visibility: the
/// receiver's f |cos| times what the light sends it, times the clamp's scale for Surface and Emitter
/// lights (point, spot and directional lights are never clamped: no path can find them to
/// compensate); not yet times the camera path's throughput. `shadow` is the ray that decides
/// visibility. Black when nothing can arrive (then no ray is needed).
Spectrum connect_unshadowed(const Scene& scene, const VirtualLightSet& set, const VirtualLight& v, const SurfaceHit& x,
                            const SurfaceBsdf& bx, const Vec3f& wo, float clamp, Ray& shadow);

}  // namespace neumann
