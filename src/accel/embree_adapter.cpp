// Embree 3 behind accel.h: the yardstick of the benchmark and a selectable backend. One triangle
// geometry with the usable triangles, high-quality build (RTC_BUILD_QUALITY_HIGH, which lets Embree
// use spatial splits), rtcIntersect1 / rtcOccluded1 for the queries.
#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <string>
#include "core/fp_traps.h"
#include "core/parallel.h"
#include <cstdio>
#include "accel/build_input.h"

namespace neumann::detail {
namespace {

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
        rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
        RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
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

}  // namespace

std::unique_ptr<Accel> build_embree(const TriangleInput& input, const AccelOptions&) {
    return std::make_unique<EmbreeAccel>(input);
}

}  // namespace neumann::detail
