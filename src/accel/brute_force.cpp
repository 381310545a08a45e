// Brute force over a packed copy of the usable triangles (scalar, input order). Closest hit keeps
// the first triangle on exact ties in t, so the oracle itself is deterministic.
#include "accel/brute_force.h"

#include <chrono>
#include "accel/brute_force_kernel.h"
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

    bool intersect(const Ray& ray, Hit& hit) const override { return bf_kernel::intersect(prims_, verts_, ray, hit); }
    bool occluded(const Ray& ray) const override { return bf_kernel::occluded(verts_, prims_.size(), ray); }
    bool intersect_counted(const Ray& ray, Hit& hit, TraversalCounts& c) const override {
        return brute_force_intersect_counted(prims_, verts_, ray, hit, c);
    }
    bool occluded_counted(const Ray& ray, TraversalCounts& c) const override {
        return brute_force_occluded_counted(verts_, prims_.size(), ray, c);
    }
    bool can_count() const override { return true; }

    AccelStats stats() const override { return stats_; }
    AccelStructureStats structure_stats() const override {
        AccelStructureStats s;
        s.leaves = 1;
        s.empty_leaves = prims_.empty();
        s.references = prims_.size();
        s.leaves_at_depth = {1};
        s.leaves_of_size.assign(prims_.size() + 1, 0);
        s.leaves_of_size[prims_.size()] = 1;
        s.depth_unit = "one list";
        s.build_cost_model = "none: every triangle is tested against every ray";
        return s;
    }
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
