// Brute force over a packed copy of the usable triangles (scalar, input order). Closest hit keeps
// the first triangle on exact ties in t, so the oracle itself is deterministic.
#include "accel/brute_force.h"

#include <chrono>
#include "accel/build_input.h"

namespace neumann::detail {
namespace {

class BruteForce final : public Accel {
  public:
    BruteForce(const TriangleInput& in) {
        const auto t0 = std::chrono::steady_clock::now();
        prims_ = usable_triangles(in, stats_.skipped_triangles);
        verts_.reserve(prims_.size() * 3);
        for (uint32_t p : prims_)
            for (int k = 0; k < 3; ++k) {
                verts_.push_back(tri_vertex(in, p, k));
                bounds_.extend(verts_.back());
            }
        stats_.bytes = verts_.size() * sizeof(Vec3f) + prims_.size() * sizeof(uint32_t);
        stats_.node_count = 1;
        stats_.leaf_count = 1;
        stats_.sah_cost = double(prims_.size());
        stats_.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }

    bool intersect(const Ray& ray, Hit& hit) const override {
        if (!ray_is_traceable(ray)) return false;
        const RayShear s(ray);
        float tmax = ray.tmax;
        bool found = false;
        for (size_t i = 0; i < prims_.size(); ++i) {
            TriangleHit th;
            if (intersect_triangle(s, verts_[3 * i], verts_[3 * i + 1], verts_[3 * i + 2], ray.tmin, tmax, th) &&
                (!found || th.t < tmax)) {
                tmax = th.t;
                hit = {th.t, prims_[i], th.u, th.v};
                found = true;
            }
        }
        return found;
    }

    bool occluded(const Ray& ray) const override {
        if (!ray_is_traceable(ray)) return false;
        const RayShear s(ray);
        for (size_t i = 0; i < prims_.size(); ++i) {
            TriangleHit th;
            if (intersect_triangle(s, verts_[3 * i], verts_[3 * i + 1], verts_[3 * i + 2], ray.tmin, ray.tmax, th))
                return true;
        }
        return false;
    }

    AccelStats stats() const override { return stats_; }
    Bounds3f bounds() const override { return bounds_; }
    const char* name() const override { return "bruteforce"; }

  private:
    std::vector<uint32_t> prims_;
    std::vector<Vec3f> verts_;
    Bounds3f bounds_;
    AccelStats stats_;
};

}  // namespace

std::unique_ptr<Accel> build_brute_force(const TriangleInput& input, const AccelOptions&) {
    return std::make_unique<BruteForce>(input);
}

}  // namespace neumann::detail
