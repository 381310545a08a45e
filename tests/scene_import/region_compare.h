// What the importer tests share: a file's text, a resolution override, the brightness of an
// image's two halves, and the region-by-region comparison of two renders of one scene (means of
// a 4x4 grid of regions over several seeds).
#pragma once
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "integrators/render_helpers.h"

namespace neumann::test {

inline std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

inline void set_resolution(LoadedScene& s, int w, int h) {
    CameraDesc d = s.scene->camera.desc();
    d.width = w;
    d.height = h;
    s.scene->camera = Camera(d);
}

/// Means of the 4x4 regions of the image (average of r, g, b) over `runs` seeds, with standard
/// errors from the spread between runs.
/// The sums of the pixels' channel averages over the image's left and right halves.
inline std::pair<double, double> left_right_sums(const Image& image) {
    double left = 0, right = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) (x < image.width / 2 ? left : right) += image.at(x, y).average();
    return {left, right};
}

inline std::vector<test::Estimate> region_means(const LoadedScene& s, int spp, int runs, uint64_t seed_base) {
    std::vector<std::vector<double>> per_run(16);
    for (int k = 0; k < runs; ++k) {
        RenderResult r = test::render(s, "path", spp, stat::test_seed(seed_base) + uint64_t(k), 8);
        const int w = r.image.width, h = r.image.height;
        std::vector<double> sum(16, 0.0);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) sum[size_t((y * 4 / h) * 4 + x * 4 / w)] += double(r.image.at(x, y).average());
        for (size_t i = 0; i < 16; ++i) per_run[i].push_back(sum[i] / (double(w) * h / 16));
    }
    std::vector<test::Estimate> out(16);
    for (size_t i = 0; i < 16; ++i) {
        double mean = 0, var = 0;
        for (double m : per_run[i]) mean += m;
        mean /= runs;
        for (double m : per_run[i]) var += (m - mean) * (m - mean);
        var /= runs - 1;
        out[i] = {mean, std::sqrt(var / runs), runs};
    }
    return out;
}

/// Regions whose means differ by more than 5 standard errors of the difference (plus 0.5 %,
/// for the float differences between a quad and two triangles).
inline int differing_regions(const std::vector<test::Estimate>& a, const std::vector<test::Estimate>& b) {
    int n = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        const double se = std::sqrt(a[i].se * a[i].se + b[i].se * b[i].se);
        if (std::abs(a[i].mean - b[i].mean) > 5 * se + 0.005 * std::max(a[i].mean, b[i].mean)) ++n;
    }
    return n;
}

}  // namespace neumann::test
