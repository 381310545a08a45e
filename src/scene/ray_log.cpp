#include "scene/ray_log.h"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstring>
#include <fstream>
#include "math/rng.h"

namespace neumann {

RayLog::RayLog(uint32_t every, size_t limit) : every_(std::max<uint32_t>(every, 1)), limit_(limit) {}

uint64_t RayLog::hash(const Ray& ray) {
    const float v[8] = {ray.o.x, ray.o.y, ray.o.z, ray.d.x, ray.d.y, ray.d.z, ray.tmin, ray.tmax};
    uint64_t h = 0x6a09e667f3bcc909ull;
    for (int i = 0; i < 8; i += 2)
        h = hash_combine(h, (uint64_t(std::bit_cast<uint32_t>(v[i])) << 32) | std::bit_cast<uint32_t>(v[i + 1]));
    return h;
}

void RayLog::offer(const Ray& ray, bool shadow) {
    const uint64_t h = hash(ray);
    if ((h >> 32) % every_ != 0) return;
    std::lock_guard lock(mutex_);
    auto& kept = shadow ? shadow_ : closest_;
    kept.emplace_back(h, ray);
    // Past the limit only the rays of smallest hash stay: the same ones whatever the order of offers.
    if (kept.size() >= 2 * limit_ + 1024) keep_smallest(kept, limit_);
}

void RayLog::keep_smallest(std::vector<std::pair<uint64_t, Ray>>& kept, size_t n) {
    if (kept.size() <= n) return;
    std::nth_element(kept.begin(), kept.begin() + std::ptrdiff_t(n), kept.end(), by_hash);
    kept.resize(n);
}

bool RayLog::by_hash(const std::pair<uint64_t, Ray>& a, const std::pair<uint64_t, Ray>& b) {
    if (a.first != b.first) return a.first < b.first;
    const Ray &r = a.second, &q = b.second;
    const float x[8] = {r.o.x, r.o.y, r.o.z, r.d.x, r.d.y, r.d.z, r.tmin, r.tmax};
    const float y[8] = {q.o.x, q.o.y, q.o.z, q.d.x, q.d.y, q.d.z, q.tmin, q.tmax};
    for (int i = 0; i < 8; ++i)
        if (std::bit_cast<uint32_t>(x[i]) != std::bit_cast<uint32_t>(y[i]))
            return std::bit_cast<uint32_t>(x[i]) < std::bit_cast<uint32_t>(y[i]);
    return false;
}

bool write_rays_file(const std::string& path, const std::vector<Ray>& rays, std::string& error) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        const uint64_t count = rays.size();
        f.write("NRAYS1\0\0", 8);
        f.write(reinterpret_cast<const char*>(&count), 8);
        for (const Ray& r : rays) {
            const float v[8] = {r.o.x, r.o.y, r.o.z, r.d.x, r.d.y, r.d.z, r.tmin, r.tmax};
            f.write(reinterpret_cast<const char*>(v), sizeof v);
        }
        f.close();
        if (!f) {
            std::remove(tmp.c_str());
            error = "cannot write rays file '" + path + "'";
            return false;
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        error = "cannot write rays file '" + path + "'";
        return false;
    }
    return true;
}

bool read_rays_file(const std::string& path, std::vector<Ray>& rays, std::string& error) {
    std::ifstream f(path, std::ios::binary);
    if (!f) { error = "cannot open rays file '" + path + "'"; return false; }
    char magic[8];
    uint64_t count = 0;
    if (!f.read(magic, 8) || std::memcmp(magic, "NRAYS1\0\0", 8) != 0) { error = "'" + path + "' is not a NRAYS1 file (bad magic)"; return false; }
    if (!f.read(reinterpret_cast<char*>(&count), 8)) { error = "'" + path + "': truncated header"; return false; }
    f.seekg(0, std::ios::end);
    const uint64_t size = uint64_t(f.tellg());
    if ((size - 16) / 32 < count) { error = "'" + path + "': header says " + std::to_string(count) + " rays, file holds fewer"; return false; }
    f.seekg(16);
    std::vector<float> buf(size_t(count) * 8);
    f.read(reinterpret_cast<char*>(buf.data()), std::streamsize(buf.size() * 4));
    if (!f) { error = "'" + path + "': truncated"; return false; }
    rays.resize(size_t(count));
    for (size_t i = 0; i < rays.size(); ++i) {
        const float* v = &buf[8 * i];
        rays[i] = {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, v[6], v[7]};
    }
    return true;
}

bool RayLog::write(const std::string& closest_path, const std::string& shadow_path, std::string& error) const {
    std::lock_guard lock(mutex_);
    // Sorted by hash (then by bits, for equal hashes): independent of the order threads offered them.
    auto sorted = [this](std::vector<std::pair<uint64_t, Ray>> v) {
        keep_smallest(v, limit_);
        std::sort(v.begin(), v.end(), by_hash);
        std::vector<Ray> rays;
        rays.reserve(v.size());
        for (const auto& [h, r] : v) rays.push_back(r);
        return rays;
    };
    return write_rays_file(closest_path, sorted(closest_), error) && write_rays_file(shadow_path, sorted(shadow_), error);
}

}  // namespace neumann
