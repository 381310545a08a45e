// The vertex of a camera or light subpath that bidirectional methods (BDPT, VCM, MLT) share, and
// the densities between vertices that their MIS weights are made of: every pdf is stored in the
// area measure (solid angle for directions toward infinite lights) so that a strategy's density is
// a product of per-vertex factors (Veach 1997, 10.2; pbrt-v3 16.3.1). docs/bdpt.md.
#pragma once
#include <optional>
#include "integrators/surface.h"

namespace neumann {

enum class VertexType : uint8_t { Camera, Light, Surface };

struct PathVertex {
    VertexType type = VertexType::Surface;
    Vec3f p;               // position; infinite lights: a point beyond the scene along -ng
    Vec3f ng;              // geometric normal; zero without a surface (camera, point and spot lights);
                           // infinite lights: the direction the light travels (into the scene)
    Vec3f wo;              // surface vertices: unit, toward the previous vertex of the same subpath
    Spectrum beta;         // subpath throughput up to this vertex (divided by the densities so far)
    float pdf_fwd = 0;     // density of this vertex when its own subpath generates it
    float pdf_rev = 0;     // density of this vertex had the path been generated from the other end
    bool delta = false;    // scattered by a Dirac lobe: no connection can use this vertex
    bool infinite = false; // a direction, not a point: environment or directional light, escaped ray
    int light = -1;        // light index: light vertices and emissive surfaces; -1 for an escaped
                           // camera ray, which stands for all infinite lights together
    SurfaceHit hit;                   // surface vertices: where to spawn rays from
    std::optional<SurfaceBsdf> bsdf;  // surface vertices

    bool on_surface() const { return type == VertexType::Surface || (type == VertexType::Light && !infinite && !(ng == Vec3f(0))); }
    /// A connection may end here: a camera, a light, or a surface with a non-delta lobe.
    bool connectible() const { return type != VertexType::Surface || (!delta && bsdf && !bsdf->is_delta()); }
    bool is_light() const { return type == VertexType::Light || (type == VertexType::Surface && light >= 0); }
};

/// Vertex on the lens for a ray the camera generated.
PathVertex make_camera_vertex(const Vec3f& p_lens, const Spectrum& beta);
/// Surface vertex for a hit reached along direction d (unit).
PathVertex make_surface_vertex(const Scene& scene, const SurfaceHit& hit, const Vec3f& d, const Spectrum& beta);

/// The light vertex is a delta light (point, spot, directional): no strategy can hit it by chance.
bool is_delta_light_vertex(const Scene& scene, const PathVertex& v);
/// Converts a solid-angle density at `from` of the direction toward `to` into an area density at
/// `to` (|cos| at `to` / d^2); unchanged toward infinite vertices.
float convert_density(const PathVertex& from, float pdf_w, const PathVertex& to);
/// Area density with which a walk at v, arrived from prev (nullptr at a subpath's start), would
/// generate `next`; `mode` is the quantity that walk carries. Light vertices emit (pdf_light).
float vertex_pdf(const Scene& scene, const PathVertex& v, const PathVertex* prev, const PathVertex& next, Transport mode);
/// Area density at `next` of the emission direction from light vertex v (planar density for
/// infinite lights: rays start on a disk of the scene's radius).
float pdf_light(const Scene& scene, const PathVertex& v, const PathVertex& next);
/// Density of choosing light vertex v as a light path's start (light choice times position;
/// for infinite lights the direction's solid-angle density, summed over all infinite lights).
float pdf_light_origin(const Scene& scene, const PathVertex& v, const PathVertex& next);
/// Sum over infinite lights of pick probability times pdf_Li, for a direction toward the sky.
float infinite_light_density(const Scene& scene, const Vec3f& dir_to_sky);
/// f |cos| at surface vertex v toward `next` (adjoint-corrected in importance mode).
Spectrum vertex_f(const PathVertex& v, const PathVertex& next, Transport mode);
/// Radiance a light vertex (or emissive surface) sends toward `toward`.
Spectrum vertex_Le(const Scene& scene, const PathVertex& v, const PathVertex& toward);

}  // namespace neumann
