// Embree 3 behind accel.h: the yardstick of the benchmarks and a selectable backend (also its
// instancing, behind instance_bvh.h, for neumann-bench-instances). One triangle
// geometry with the usable triangles, high-quality build (RTC_BUILD_QUALITY_HIGH, which lets Embree
// use spatial splits; NEU_EMBREE_QUALITY=medium asks for its binned SAH build without them, the
// like-for-like yardstick of our BVH without spatial splits), rtcIntersect1 / rtcOccluded1 for
// the queries.
#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <string>
#include "core/fp_traps.h"
#include "core/parallel.h"
#include <cstdio>
#include "accel/build_input.h"
#include "accel/instance_bvh.h"

namespace neumann::detail {
namespace {

RTCBuildQuality build_quality() {
    const char* q = std::getenv("NEU_EMBREE_QUALITY");
    return q && std::string(q) == "medium" ? RTC_BUILD_QUALITY_MEDIUM : RTC_BUILD_QUALITY_HIGH;
}

class EmbreeAccel final : public Accel {
  public:
    explicit EmbreeAccel(const TriangleInput& in) {
        const auto t0 = std::chrono::steady_clock::now();
        prims_ = usable_triangles(in, stats_.skipped_triangles);
        // Same thread budget as our builders get from the pool.
        const std::string config = "threads=" + std::to_string(thread_count());
        device_ = rtcNewDevice(config.c_str());
        rtcSetDeviceMemoryMonitorFunction(device_, &EmbreeAccel::on_memory, this);
        scene_ = rtcNewScene(device_);
        rtcSetSceneBuildQuality(scene_, build_quality());
        RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetGeometryBuildQuality(geom, build_quality());
        // Embree reads vertices with 16-byte loads, so its buffers need one float of padding.
        auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                              3 * sizeof(float), in.positions.size()));
        for (size_t i = 0; i < in.positions.size(); ++i) {
            v[3 * i] = in.positions[i].x; v[3 * i + 1] = in.positions[i].y; v[3 * i + 2] = in.positions[i].z;
        }
        auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(uint32_t), prims_.size()));
        for (size_t i = 0; i < prims_.size(); ++i)
            for (int k = 0; k < 3; ++k) idx[3 * i + k] = in.indices[3 * size_t(prims_[i]) + k];
        for (uint32_t p : prims_) bounds_.extend(tri_bounds(in, p));
        rtcCommitGeometry(geom);
        rtcAttachGeometry(scene_, geom);
        rtcReleaseGeometry(geom);
        {
            const FpTrapsOff quiet;
            rtcCommitScene(scene_);
        }
        stats_.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        // What Embree still holds after the build (its memory monitor), plus our primitive map.
        stats_.bytes = size_t(std::max<long long>(0, live_bytes_)) + prims_.size() * sizeof(uint32_t);
    }
    ~EmbreeAccel() override {
        rtcReleaseScene(scene_);
        rtcReleaseDevice(device_);
    }

    bool intersect(const Ray& ray, Hit& hit) const override {
        if (!ray_is_traceable(ray)) return false;
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh;
        rh.ray.org_x = ray.o.x; rh.ray.org_y = ray.o.y; rh.ray.org_z = ray.o.z;
        rh.ray.dir_x = ray.d.x; rh.ray.dir_y = ray.d.y; rh.ray.dir_z = ray.d.z;
        // Embree requires tnear >= 0 (it asserts); hits at t <= 0 are not hits for us either.
        const float tnear = std::max(ray.tmin, 0.0f);
        if (!(tnear <= ray.tmax)) return false;
        rh.ray.tnear = tnear; rh.ray.tfar = ray.tmax;
        rh.ray.mask = 0xFFFFFFFFu; rh.ray.flags = 0; rh.ray.time = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        {
            const FpTrapsOff quiet;  // Embree's kernels make NaNs on purpose
            rtcIntersect1(scene_, &ctx, &rh);
        }
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
        hit = {rh.ray.tfar, prims_[rh.hit.primID], rh.hit.u, rh.hit.v};
        return true;
    }

    bool occluded(const Ray& ray) const override {
        if (!ray_is_traceable(ray)) return false;
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRay r;
        r.org_x = ray.o.x; r.org_y = ray.o.y; r.org_z = ray.o.z;
        r.dir_x = ray.d.x; r.dir_y = ray.d.y; r.dir_z = ray.d.z;
        const float tnear = std::max(ray.tmin, 0.0f);
        if (!(tnear <= ray.tmax)) return false;
        r.tnear = tnear; r.tfar = ray.tmax;
        r.mask = 0xFFFFFFFFu; r.flags = 0; r.time = 0;
        {
            const FpTrapsOff quiet;
            rtcOccluded1(scene_, &ctx, &r);
        }
        return r.tfar < 0;  // Embree sets tfar to -inf on occlusion
    }

    AccelStats stats() const override { return stats_; }
    AccelStructureStats structure_stats() const override {
        AccelStructureStats s;
        s.depth_unit = "not available (Embree's nodes are opaque)";
        s.build_cost_model = "Embree's own";
        return s;
    }
    Bounds3f bounds() const override { return bounds_; }
    const char* name() const override { return "embree"; }

  private:
    static bool on_memory(void* self, ssize_t bytes, bool) {
        static_cast<EmbreeAccel*>(self)->live_bytes_ += bytes;
        return true;
    }

    std::atomic<long long> live_bytes_{0};
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    std::vector<uint32_t> prims_;
    Bounds3f bounds_;
    AccelStats stats_;
};

// Embree's two-level instancing, the yardstick of neumann-bench-instances: one scene per prototype,
// committed once, and an RTC_GEOMETRY_TYPE_INSTANCE per placement in the top-level scene.
class EmbreeInstances final : public Accel {
  public:
    EmbreeInstances(std::span<const TriangleInput> prototypes, std::span<const InstanceInput> instances) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::string config = "threads=" + std::to_string(thread_count());
        device_ = rtcNewDevice(config.c_str());
        rtcSetDeviceMemoryMonitorFunction(device_, &EmbreeInstances::on_memory, this);
        const FpTrapsOff quiet;
        for (const TriangleInput& in : prototypes) {
            RTCScene proto = rtcNewScene(device_);
            rtcSetSceneBuildQuality(proto, RTC_BUILD_QUALITY_HIGH);
            RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
            rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
            auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                  3 * sizeof(float), in.positions.size()));
            for (size_t i = 0; i < in.positions.size(); ++i) {
                v[3 * i] = in.positions[i].x; v[3 * i + 1] = in.positions[i].y; v[3 * i + 2] = in.positions[i].z;
            }
            size_t skipped = 0;
            const std::vector<uint32_t> prims = usable_triangles(in, skipped);
            auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                       3 * sizeof(uint32_t), prims.size()));
            for (size_t i = 0; i < prims.size(); ++i)
                for (int k = 0; k < 3; ++k) idx[3 * i + k] = in.indices[3 * size_t(prims[i]) + k];
            rtcCommitGeometry(geom);
            rtcAttachGeometry(proto, geom);
            rtcReleaseGeometry(geom);
            rtcCommitScene(proto);
            prototypes_.push_back(proto);
            prims_.push_back(prims);
        }
        scene_ = rtcNewScene(device_);
        for (size_t i = 0; i < instances.size(); ++i) {
            const InstanceInput& in = instances[i];
            RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
            rtcSetGeometryInstancedScene(g, prototypes_[in.prototype]);
            float m[12];  // 3x4 row major
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 4; ++c) m[r * 4 + c] = in.object_to_world.matrix().m[r][c];
            rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, m);
            rtcCommitGeometry(g);
            rtcAttachGeometryByID(scene_, g, unsigned(i));
            rtcReleaseGeometry(g);
            proto_of_.push_back(in.prototype);
        }
        rtcCommitScene(scene_);
        RTCBounds b;
        rtcGetSceneBounds(scene_, &b);
        bounds_ = {{b.lower_x, b.lower_y, b.lower_z}, {b.upper_x, b.upper_y, b.upper_z}};
        stats_.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        stats_.bytes = size_t(std::max<long long>(0, live_bytes_));
    }
    ~EmbreeInstances() override {
        rtcReleaseScene(scene_);
        for (RTCScene p : prototypes_) rtcReleaseScene(p);
        rtcReleaseDevice(device_);
    }

    bool intersect(const Ray& ray, Hit& hit) const override {
        if (!ray_is_traceable(ray)) return false;
        const float tnear = std::max(ray.tmin, 0.0f);
        if (!(tnear <= ray.tmax)) return false;
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh;
        rh.ray.org_x = ray.o.x; rh.ray.org_y = ray.o.y; rh.ray.org_z = ray.o.z;
        rh.ray.dir_x = ray.d.x; rh.ray.dir_y = ray.d.y; rh.ray.dir_z = ray.d.z;
        rh.ray.tnear = tnear; rh.ray.tfar = ray.tmax;
        rh.ray.mask = 0xFFFFFFFFu; rh.ray.flags = 0; rh.ray.time = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        {
            const FpTrapsOff quiet;
            rtcIntersect1(scene_, &ctx, &rh);
        }
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
        const uint32_t inst = rh.hit.instID[0];
        hit = {rh.ray.tfar, prims_[proto_of_[inst]][rh.hit.primID], rh.hit.u, rh.hit.v};
        hit.instance = inst;
        return true;
    }

    bool occluded(const Ray& ray) const override {
        if (!ray_is_traceable(ray)) return false;
        const float tnear = std::max(ray.tmin, 0.0f);
        if (!(tnear <= ray.tmax)) return false;
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRay r;
        r.org_x = ray.o.x; r.org_y = ray.o.y; r.org_z = ray.o.z;
        r.dir_x = ray.d.x; r.dir_y = ray.d.y; r.dir_z = ray.d.z;
        r.tnear = tnear; r.tfar = ray.tmax;
        r.mask = 0xFFFFFFFFu; r.flags = 0; r.time = 0;
        {
            const FpTrapsOff quiet;
            rtcOccluded1(scene_, &ctx, &r);
        }
        return r.tfar < 0;
    }

    AccelStats stats() const override { return stats_; }
    AccelStructureStats structure_stats() const override {
        AccelStructureStats s;
        s.depth_unit = "not available (Embree's nodes are opaque)";
        s.build_cost_model = "Embree's own";
        return s;
    }
    Bounds3f bounds() const override { return bounds_; }
    const char* name() const override { return "embree-instances"; }

  private:
    static bool on_memory(void* self, ssize_t bytes, bool) {
        static_cast<EmbreeInstances*>(self)->live_bytes_ += bytes;
        return true;
    }

    std::atomic<long long> live_bytes_{0};
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    std::vector<RTCScene> prototypes_;
    std::vector<std::vector<uint32_t>> prims_;  // per prototype: Embree's primID -> input triangle
    std::vector<uint32_t> proto_of_;            // per instance
    Bounds3f bounds_;
    AccelStats stats_;
};

}  // namespace

std::unique_ptr<Accel> build_embree(const TriangleInput& input, const AccelOptions&) {
    return std::make_unique<EmbreeAccel>(input);
}

std::unique_ptr<Accel> build_embree_instances(std::span<const TriangleInput> prototypes, std::span<const InstanceInput> instances) {
    return std::make_unique<EmbreeInstances>(prototypes, instances);
}

}  // namespace neumann::detail
