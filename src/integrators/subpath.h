// Camera and light subpaths and the connection of two of their vertices: the parts of a
// bidirectional estimator that do not depend on how strategies are weighted. Light tracing and
// BDPT build on them (and later VCM, MLT and many-light methods). docs/bdpt.md.
#pragma once
#include "integrators/path_vertex.h"
#include "integrators/sample_streams.h"

namespace neumann {

/// Deliberate defects in the subpath code, for negative-control tests only (never reachable from
/// the command line).
struct SubpathTestHooks {
    bool drop_shading_normal_correction = false;  // light subpaths without the adjoint factor (eq. 19)
};

/// Walks from `ray` (the direction sampled with solid-angle density pdf_w at path[-1]) and appends
/// up to max_vertices vertices to path, storing forward and reverse densities; returns how many.
/// In radiance mode a ray that leaves the scene adds an infinite light vertex. Each walk is
/// instantiated in subpath.cpp for the stream types in use (Sampler, RngStream, PssSampler, MetropolisStream).
template <SampleStream Stream>
int random_walk(const Scene& scene, Ray ray, Stream& stream, Spectrum beta, float pdf_w, int max_vertices,
                Transport mode, PathVertex* path, uint64_t& rays, const SubpathTestHooks* hooks = nullptr);
/// Camera subpath: the lens vertex and up to max_vertices - 1 more.
template <SampleStream Stream>
int generate_camera_subpath(const Scene& scene, const Ray& ray, Stream& stream, int max_vertices, PathVertex* path,
                            uint64_t& rays);
/// The first ray of a light path: a light chosen by power (index, probability), the emission sample,
/// the ray stepped off an emitting surface, and the throughput Le |cos| / (pick pdf_pos pdf_dir)
/// it carries into the scene.
struct LightPathStart {
    Ray ray;
    Spectrum beta;
    EmitSample emit;
    int light = -1;
    float pick = 0;
    bool infinite = false;
};
/// Draws 5 numbers (light, position, direction); nullopt when no light can emit along the sample.
template <SampleStream Stream>
std::optional<LightPathStart> start_light_path(const Scene& scene, Stream& stream);

/// Light subpath: a light chosen by power, a point and direction from sample_Le, then a walk.
template <SampleStream Stream>
int generate_light_subpath(const Scene& scene, Stream& stream, int max_vertices, PathVertex* path, uint64_t& rays,
                           const SubpathTestHooks* hooks = nullptr);

/// Shadow ray between two vertices (either may be the camera, a light or an infinite light);
/// counts one ray.
bool unoccluded(const Scene& scene, const PathVertex& a, const PathVertex& b, uint64_t& rays);

// The connections are inline: they sit in the innermost loop of BDPT.

/// f |cos| at a light-subpath vertex toward `next` (vertex_f in importance mode, with the hooks).
Spectrum importance_f(const PathVertex& v, const PathVertex& next, const SubpathTestHooks* hooks = nullptr);

/// Joins light vertex qs and camera vertex pt, both on surfaces: beta_q f_q G f_p beta_p with the
/// geometry term 1 / d^2 (the cosines are in the BSDF values); zero when either is not
/// connectible or the two do not see each other (eq. 16 of docs/bdpt.md, unweighted).
inline Spectrum connect_vertices(const Scene& scene, const PathVertex& qs, const PathVertex& pt, uint64_t& rays,
                                 const SubpathTestHooks* hooks = nullptr) {
    if (!qs.connectible() || !pt.connectible()) return {};
    float d2 = distance_squared(qs.p, pt.p);
    if (!(d2 > 0)) return {};
    Spectrum L = qs.beta * importance_f(qs, pt, hooks) * vertex_f(pt, qs, Transport::Radiance) * pt.beta / d2;
    if (L.is_black() || !unoccluded(scene, qs, pt, rays)) return {};
    return L;
}

/// Joins light-subpath surface vertex qs to a point on the lens chosen with u (eq. 13): returns the
/// unweighted contribution to film position `raster`, and the lens vertex in `lens`.
inline Spectrum connect_to_camera(const Scene& scene, const PathVertex& qs, Vec2f u, PathVertex& lens, Vec2f& raster,
                                  uint64_t& rays, const SubpathTestHooks* hooks = nullptr) {
    if (!qs.connectible() || qs.type != VertexType::Surface) return {};
    auto cs = scene.camera.sample_Wi(qs.p, u);
    if (!cs || !(cs->pdf_w > 0)) return {};
    lens = make_camera_vertex(cs->p_lens, cs->importance / cs->pdf_w);
    Spectrum L = qs.beta * importance_f(qs, lens, hooks) * lens.beta;
    if (L.is_black() || !unoccluded(scene, qs, lens, rays)) return {};
    raster = cs->raster;
    return L;
}

}  // namespace neumann
