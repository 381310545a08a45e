// A sample of the rays a render traces, written in the NRAYS1 format that neumann-bench-accel
// replays (`neumann render --dump-rays`), so the renderer's ray rate can be set against the bare
// traversal's on the very same rays (bench/renderer_rays.py).
// Which rays are kept depends on the rays' bits alone (a hash), and the file lists them sorted by
// that hash: the same render writes the same files for any thread count.
#pragma once
#include <cstdint>
#include <mutex>
#include <string>
#include <utility>
#include <vector>
#include "math/ray.h"

namespace neumann {

class RayLog {
  public:
    /// Keeps about one ray in `every` (1 = all); of more than `limit` of a kind, those of smallest hash.
    RayLog(uint32_t every, size_t limit);
    /// Called for each closest-hit query (shadow = false) and any-hit query (shadow = true).
    void offer(const Ray& ray, bool shadow);
    /// Writes the kept closest-hit rays to closest_path and the shadow rays to shadow_path (each
    /// through a temporary file); false with a message on failure.
    bool write(const std::string& closest_path, const std::string& shadow_path, std::string& error) const;
    /// The 64-bit hash of a ray's origin, direction and interval that decides whether it is kept.
    static uint64_t hash(const Ray& ray);

  private:
    static bool by_hash(const std::pair<uint64_t, Ray>& a, const std::pair<uint64_t, Ray>& b);
    static void keep_smallest(std::vector<std::pair<uint64_t, Ray>>& kept, size_t n);
    uint32_t every_;
    size_t limit_;
    mutable std::mutex mutex_;
    std::vector<std::pair<uint64_t, Ray>> closest_, shadow_;
};

/// Writes rays as NRAYS1: the 8 bytes "NRAYS1\0\0", the count (uint64), then per ray eight floats
/// (origin, direction, tmin, tmax), little-endian as this machine stores them.
bool write_rays_file(const std::string& path, const std::vector<Ray>& rays, std::string& error);
/// Reads an NRAYS1 file; false with a message naming the file when it is not one.
bool read_rays_file(const std::string& path, std::vector<Ray>& rays, std::string& error);

}  // namespace neumann
