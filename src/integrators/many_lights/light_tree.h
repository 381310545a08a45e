// The light tree of lightcuts (Walter et al. 2005): a binary tree over a set of virtual lights,
// each cluster with a bounding box of its lights' positions, a cone bounding the directions they
// emit about, the sum of their intensities and one representative light; and the upper bound on
// a cluster's contribution at a receiver that decides where a cut is refined. docs/many_lights.md.
#pragma once
#include <cstdint>
#include <vector>
#include "integrators/many_lights/virtual_lights.h"

namespace neumann {

struct LightTreeNode {
    Bounds3f box;              // positions of the lights (positional trees)
    Vec3f axis{0, 0, 1};       // cone of emission: oriented lights' normals, or directional lights'
                               // directions of travel
    float spread = 0;          // half-angle of that cone (radians); >= pi: lights that emit every way
    Spectrum intensity;        // sum of the lights' intensities I (a light's contribution is at most
                               // f_x I |cos_x| |cos_light| / d^2, its clamp aside)
    Spectrum rep_intensity;    // the representative's own I
    uint32_t rep = 0;          // representative light, an index into the set
    int32_t left = -1, right = -1;  // children; -1: a leaf, which is light `rep` alone
    bool clampable = true;     // the clamp bounds the geometry term of every light in it
};

/// Two trees over the first `count` lights of a set: those with a position (VPLs, points on area
/// lights, point and spot lights) and those with a direction only (directional lights and the
/// directions of environment lights); a root is -1 when its tree is empty.
struct LightTree {
    std::vector<LightTreeNode> nodes;
    int32_t positional_root = -1, directional_root = -1;
    size_t count = 0;
};

/// Builds the tree top-down: each cluster splits where the two halves' summed cost, intensity
/// times (diagonal^2 + c^2 (1 - cos spread)^2) with c the diagonal of all the lights (Walter et
/// al.'s cluster metric), is least among 12 bins along each axis of position and of orientation;
/// its representative is one of its children's, chosen with probability proportional to their
/// intensities by numbers keyed by `key` (so the image stays deterministic).
void build_light_tree(const Scene& scene, const VirtualLightSet& set, size_t count, uint64_t key, LightTree& out);

/// A light's intensity I, its cone and whether its geometry term is clamped (as the tree stores them).
void light_bound_terms(const Scene& scene, const VirtualLightSet& set, const VirtualLight& v, Spectrum& intensity,
                       Vec3f& axis, float& spread, bool& clampable);

/// What a receiver contributes to a cluster's bound: an upper bound on its BSDF value (without the
/// cosine) over a cone of directions, and its shading frame on the side of wo for the cosine.
struct ReceiverBound {
    ReceiverBound(const SurfaceHit& x, const SurfaceBsdf& bx, const Vec3f& wo);
    /// Upper bound on f(wo, wi) over wi in the cone (axis, spread): exact for Lambert and Phong,
    /// an estimate from a few directions for the other BSDFs (docs/many_lights.md).
    Spectrum f_bound(const Vec3f& axis, float spread) const;

    Vec3f p;
    Frame frame;             // shading frame, z toward the side of wo
    bool both_sides = false; // transmits: light may arrive from either side
    Spectrum flat;           // the direction-independent part of the bound
    Spectrum lobe;           // Phong: ks (n + 2) / (2 pi)
    float exponent = 0;
    Vec3f mirror;            // Phong: wo mirrored about the shading normal
};

/// Upper bound, averaged over the channels, on the contribution of the cluster's lights at the
/// receiver with visibility taken as 1; infinity when the receiver lies in the cluster's box and
/// no clamp bounds it.
float cluster_bound(const LightTreeNode& node, bool directional, const ReceiverBound& r, float clamp);

/// The largest value of f without its cosine that a BSDF reaches for wo (Lambert: albedo / pi;
/// Phong: kd / pi + ks (n + 2) / (2 pi); the others: an estimate from a few directions).
Spectrum peak_f(const SurfaceBsdf& b, const Vec3f& wo, Transport mode);

}  // namespace neumann
