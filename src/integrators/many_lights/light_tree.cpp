#include "integrators/many_lights/light_tree.h"

#include <algorithm>
#include <cmath>

#include "math/rng.h"

namespace neumann {

namespace {

Spectrum max(const Spectrum& a, const Spectrum& b) {
    return {std::max(a[0], b[0]), std::max(a[1], b[1]), std::max(a[2], b[2])};
}

/// The largest cosine between a direction of cone (a1, s1) and one of cone (a2, s2).
float max_cos_between(const Vec3f& a1, float s1, const Vec3f& a2, float s2) {
    if (s1 + s2 >= pi) return 1;
    const float theta = safe_acos(dot(a1, a2)) - s1 - s2;
    if (theta <= 0) return 1;
    if (theta >= 0.5f * pi) return 0;
    return std::cos(theta);
}

/// The smallest cone holding both cones (a1, s1) and (a2, s2).
void merge_cones(const Vec3f& a1, float s1, const Vec3f& a2, float s2, Vec3f& a, float& s) {
    if (s1 >= pi || s2 >= pi) { a = a1; s = pi; return; }
    const float d = safe_acos(dot(a1, a2));
    if (std::min(d + s2, pi) <= s1) { a = a1; s = s1; return; }
    if (std::min(d + s1, pi) <= s2) { a = a2; s = s2; return; }
    const float so = 0.5f * (s1 + d + s2);
    if (so >= pi) { a = a1; s = pi; return; }
    Vec3f perp = a2 - a1 * dot(a1, a2);
    const float pl = length(perp);
    if (!(pl > 1e-6f)) { a = a1; s = pi; return; }
    perp = perp / pl;
    const float rot = so - s1;
    a = normalize(a1 * std::cos(rot) + perp * std::sin(rot));
    s = std::min(pi, so + 1e-4f);  // a little wider than exact, against rounding
}

/// The largest cosine between the shading normal (frame.n) and a direction from p to a point of
/// box: the box in the frame's coordinates, bounded by the box of its eight corners.
float box_cos_bound(const Frame& frame, const Vec3f& p, const Bounds3f& box) {
    Vec3f lo(infinity), hi(-infinity);
    for (int c = 0; c < 8; ++c) {
        const Vec3f q = Vec3f(c & 1 ? box.hi.x : box.lo.x, c & 2 ? box.hi.y : box.lo.y, c & 4 ? box.hi.z : box.lo.z) - p;
        const Vec3f l = frame.to_local(q);
        lo = min(lo, l);
        hi = max(hi, l);
    }
    if (hi.z <= 0) return 0;
    const float mx = lo.x <= 0 && hi.x >= 0 ? 0 : std::min(lo.x * lo.x, hi.x * hi.x);
    const float my = lo.y <= 0 && hi.y >= 0 ? 0 : std::min(lo.y * lo.y, hi.y * hi.y);
    const float m = mx + my;
    return m > 0 ? std::min(1.0f, hi.z / std::sqrt(hi.z * hi.z + m) * (1 + 1e-5f)) : 1.0f;
}

float box_distance_squared(const Bounds3f& box, const Vec3f& p) {
    float d2 = 0;
    for (int i = 0; i < 3; ++i) {
        const float d = std::max({0.0f, box.lo[i] - p[i], p[i] - box.hi[i]});
        d2 += d * d;
    }
    return d2;
}

/// A cluster as the split search sees it: box, cone (spread < 0: empty) and scalar intensity.
struct ClusterShape {
    Bounds3f box;
    Vec3f axis{0, 0, 1};
    float spread = -1;
    float intensity = 0;
    int count = 0;

    void add(const LightTreeNode& n) {
        box.extend(n.box);
        if (spread < 0) axis = n.axis, spread = n.spread;
        else merge_cones(axis, spread, n.axis, n.spread, axis, spread);
        intensity += n.intensity.average();
        ++count;
    }
    void add(const ClusterShape& c) {
        if (c.count == 0) return;
        box.extend(c.box);
        if (spread < 0) axis = c.axis, spread = c.spread;
        else merge_cones(axis, spread, c.axis, c.spread, axis, spread);
        intensity += c.intensity;
        count += c.count;
    }
    /// Walter et al.'s cluster metric: intensity times (diagonal^2 + c^2 (1 - cos spread)^2), the
    /// growth of the error bounds a cluster brings.
    float cost(float c2, bool directional) const {
        const float o = 1 - std::cos(std::min(spread, pi));
        const float size = directional || box.empty() ? 0.0f : length_squared(box.diagonal());
        return intensity * (size + c2 * o * o);
    }
};

struct Builder {
    const VirtualLightSet& set;
    uint64_t key;
    float c2;  // squared weight of orientation against size in the split cost
    std::vector<LightTreeNode>& nodes;
    std::vector<uint32_t> items;
    const std::vector<LightTreeNode>& leaves;  // by light index
    bool directional;

    /// The split keys of a light: its position, and its normal (omnidirectional lights: none).
    void keys(uint32_t li, float out[6]) const {
        const VirtualLight& v = set.lights[li];
        Vec3f n(0);
        if (v.kind == VirtualLightKind::Directional) n = v.n;
        else if (v.kind != VirtualLightKind::Point && !v.two_sided) n = v.n;
        const Vec3f p = directional ? Vec3f(0) : v.p;
        out[0] = p.x, out[1] = p.y, out[2] = p.z, out[3] = n.x, out[4] = n.y, out[5] = n.z;
    }

    /// Splits [begin, end) where the summed cost of the two halves is least, among 12 bins along
    /// each of the three axes of position and of orientation; at the median of the first key that
    /// varies when no bin split separates anything.
    size_t split(size_t begin, size_t end) {
        constexpr int bins = 12;
        float lo[6], hi[6], k[6];
        for (int d = 0; d < 6; ++d) lo[d] = infinity, hi[d] = -infinity;
        for (size_t i = begin; i < end; ++i) {
            keys(items[i], k);
            for (int d = 0; d < 6; ++d) lo[d] = std::min(lo[d], k[d]), hi[d] = std::max(hi[d], k[d]);
        }
        float best = infinity;
        int best_dim = -1, best_bin = -1;
        for (int d = 0; d < 6; ++d) {
            if (!(hi[d] > lo[d])) continue;
            ClusterShape bin[bins];
            const float scale = float(bins) / (hi[d] - lo[d]);
            for (size_t i = begin; i < end; ++i) {
                keys(items[i], k);
                bin[std::min(bins - 1, int((k[d] - lo[d]) * scale))].add(leaves[items[i]]);
            }
            ClusterShape right[bins];
            for (int b = bins - 1; b > 0; --b) {
                right[b - 1] = right[b];
                right[b - 1].add(bin[b]);
            }
            ClusterShape left;
            for (int b = 0; b < bins - 1; ++b) {
                left.add(bin[b]);
                if (left.count == 0 || right[b].count == 0) continue;
                const float c = left.cost(c2, directional) + right[b].cost(c2, directional);
                if (c < best) best = c, best_dim = d, best_bin = b;
            }
        }
        if (best_dim < 0) {
            // Every key the same in every light: any split will do.
            return begin + (end - begin) / 2;
        }
        const float scale = float(bins) / (hi[best_dim] - lo[best_dim]);
        const auto mid = std::stable_partition(items.begin() + std::ptrdiff_t(begin), items.begin() + std::ptrdiff_t(end),
                                               [&](uint32_t li) {
                                                   float kk[6];
                                                   keys(li, kk);
                                                   return std::min(bins - 1, int((kk[best_dim] - lo[best_dim]) * scale)) <= best_bin;
                                               });
        return size_t(mid - items.begin());
    }

    int32_t build(size_t begin, size_t end) {
        const int32_t index = int32_t(nodes.size());
        nodes.emplace_back();
        if (end - begin == 1) {
            nodes[size_t(index)] = leaves[items[begin]];
            return index;
        }
        const size_t mid = split(begin, end);
        const int32_t l = build(begin, mid);
        const int32_t r = build(mid, end);
        const LightTreeNode& a = nodes[size_t(l)];
        const LightTreeNode& b = nodes[size_t(r)];
        LightTreeNode nd;
        nd.left = l;
        nd.right = r;
        nd.box = Bounds3f::merge(a.box, b.box);
        merge_cones(a.axis, a.spread, b.axis, b.spread, nd.axis, nd.spread);
        nd.intensity = a.intensity + b.intensity;
        nd.clampable = a.clampable && b.clampable;
        // The representative: a child's, with probability proportional to the children's intensity.
        const float ia = a.intensity.average(), ib = b.intensity.average();
        const float u = float(hash_combine(key, uint64_t(index)) >> 40) * 0x1p-24f;
        const bool take_a = !(ia + ib > 0) || u * (ia + ib) < ia;
        nd.rep = take_a ? a.rep : b.rep;
        nd.rep_intensity = take_a ? a.rep_intensity : b.rep_intensity;
        nodes[size_t(index)] = nd;
        return index;
    }
};

}  // namespace

Spectrum peak_f(const SurfaceBsdf& b, const Vec3f& wo, Transport mode) {
    if (const auto* l = std::get_if<Lambert>(&b.bsdf)) return l->albedo * inv_pi;
    if (const auto* ph = std::get_if<Phong>(&b.bsdf))
        return ph->kd * inv_pi + ph->ks * ((std::max(0.0f, ph->exponent) + 2) * inv_two_pi);
    // Others: f without its cosine where its lobes peak or nearly, and never below albedo / pi.
    const Vec3f n = dot(wo, b.frame.n) < 0 ? -b.frame.n : b.frame.n;
    const Vec3f r = n * (2 * dot(wo, n)) - wo;
    Spectrum m = bsdf_albedo(b.bsdf) * inv_pi;
    for (const Vec3f& d : {r, n, -n, -wo, normalize(r + n)}) {
        const float c = abs_dot(b.frame.n, d);
        if (c > 1e-3f) m = max(m, b.eval(wo, d, mode) / c);
    }
    return m;
}

void light_bound_terms(const Scene& scene, const VirtualLightSet& set, const VirtualLight& v, Spectrum& intensity,
                       Vec3f& axis, float& spread, bool& clampable) {
    axis = v.n;
    spread = v.two_sided ? pi : 0.0f;
    clampable = true;
    switch (v.kind) {
        case VirtualLightKind::Surface: intensity = v.weight * peak_f(set.bsdfs[v.bsdf], v.wi, Transport::Importance); break;
        case VirtualLightKind::Emitter: intensity = v.weight * L_emitted(scene.lights[size_t(v.light)], v.n, v.n); break;
        case VirtualLightKind::Point: {
            const Light& l = scene.lights[size_t(v.light)];
            const Spectrum i = std::holds_alternative<PointLight>(l) ? std::get<PointLight>(l).intensity
                                                                      : std::get<SpotLight>(l).intensity;
            intensity = v.weight * i;
            axis = Vec3f(0, 0, 1);
            spread = pi;
            clampable = false;
            break;
        }
        case VirtualLightKind::Directional:
            intensity = v.weight;
            spread = 0;
            clampable = false;
            break;
    }
}

void build_light_tree(const Scene& scene, const VirtualLightSet& set, size_t count, uint64_t key, LightTree& out) {
    out.nodes.clear();
    out.positional_root = out.directional_root = -1;
    out.count = count;
    Bounds3f all;
    std::vector<LightTreeNode> leaves(count);
    for (size_t i = 0; i < count; ++i) {
        const VirtualLight& v = set.lights[i];
        LightTreeNode& nd = leaves[i];
        light_bound_terms(scene, set, v, nd.intensity, nd.axis, nd.spread, nd.clampable);
        nd.rep_intensity = nd.intensity;
        nd.rep = uint32_t(i);
        if (v.kind != VirtualLightKind::Directional) {
            nd.box = Bounds3f{v.p, v.p};
            all.extend(v.p);
        }
    }
    // Orientation weighs as much as the diagonal of all the lights (Walter et al. 2005's c).
    const float size = all.empty() ? 1.0f : length(all.diagonal());
    out.nodes.reserve(2 * count);
    for (int pass = 0; pass < 2; ++pass) {
        const bool directional = pass == 1;
        Builder b{set, hash_combine(key, uint64_t(pass)), directional ? 1.0f : sqr(size), out.nodes, {}, leaves, directional};
        for (size_t i = 0; i < count; ++i)
            if ((set.lights[i].kind == VirtualLightKind::Directional) == directional) b.items.push_back(uint32_t(i));
        if (b.items.empty()) continue;
        const int32_t root = b.build(0, b.items.size());
        (directional ? out.directional_root : out.positional_root) = root;
    }
}

ReceiverBound::ReceiverBound(const SurfaceHit& x, const SurfaceBsdf& bx, const Vec3f& wo) : p(x.p) {
    const Vec3f n = dot(wo, bx.frame.n) < 0 ? -bx.frame.n : bx.frame.n;
    frame = Frame(n);
    both_sides = bsdf_has_transmission(bx.bsdf);
    if (const auto* ph = std::get_if<Phong>(&bx.bsdf)) {
        flat = ph->kd * inv_pi;
        lobe = ph->ks * ((std::max(0.0f, ph->exponent) + 2) * inv_two_pi);
        exponent = std::max(0.0f, ph->exponent);
        mirror = n * (2 * dot(wo, n)) - wo;
    } else {
        flat = peak_f(bx, wo, Transport::Radiance);
    }
}

Spectrum ReceiverBound::f_bound(const Vec3f& axis, float spread) const {
    if (lobe.is_black()) return flat;
    const float c = max_cos_between(mirror, 0, axis, spread);
    return c > 0 ? flat + lobe * std::pow(c, exponent) : flat;
}

float cluster_bound(const LightTreeNode& node, bool directional, const ReceiverBound& r, float clamp) {
    if (directional) {
        // Directions toward the lights: the cone of their directions of travel, reversed.
        const Vec3f toward = -node.axis;
        const float cos_x = r.both_sides ? 1.0f : max_cos_between(r.frame.n, 0, toward, node.spread);
        if (cos_x <= 0) return 0;
        return (r.f_bound(toward, node.spread) * node.intensity).average() * cos_x;
    }
    const Vec3f c = node.box.center();
    const float radius = 0.5f * length(node.box.diagonal());
    const Vec3f to = c - r.p;
    const float dist = length(to);
    const bool inside = !(dist > radius);
    const Vec3f axis = inside ? r.frame.n : to / dist;
    const float spread = inside ? pi : std::asin(std::min(1.0f, radius / dist));
    const float cos_x = r.both_sides ? 1.0f : box_cos_bound(r.frame, r.p, node.box);
    if (cos_x <= 0) return 0;
    // The lights' cosine toward the receiver: their cone against the directions from box to p.
    const float cos_l = node.spread >= pi || inside ? 1.0f : max_cos_between(node.axis, node.spread, -axis, spread);
    if (cos_l <= 0) return 0;
    const float d2 = box_distance_squared(node.box, r.p);
    float g = d2 > 0 ? cos_x * cos_l / d2 : infinity;
    if (clamp > 0 && node.clampable) g = std::min(g, clamp);
    if (!(g < infinity)) return infinity;
    return (r.f_bound(axis, spread) * node.intensity).average() * g;
}

}  // namespace neumann
