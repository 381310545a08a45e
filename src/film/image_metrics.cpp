#include "film/image_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace neumann {

namespace {

void check_sizes(const Image& a, const Image& b, const char* what) {
    if (a.width != b.width || a.height != b.height || a.pixels.size() != b.pixels.size())
        throw std::invalid_argument(std::string(what) + ": image sizes differ (" + std::to_string(a.width) + "x" +
                                    std::to_string(a.height) + " against " + std::to_string(b.width) + "x" +
                                    std::to_string(b.height) + ")");
}

// ---- FLIP ----------------------------------------------------------------------------------
// The steps of the paper, section 3 (LDR-FLIP). The colour pipeline filters both images in an
// opponent space (YCxCz) with the contrast sensitivity functions of the eye, then measures the
// colour difference (HyAB on Hunt-adjusted L*a*b*) and compresses it to [0, 1]. The feature
// pipeline compares edges and points of the luminance. The two combine as dE_c^(1 - dE_f).

using Vec3d = std::array<double, 3>;

// Linear sRGB (D65) <-> CIE XYZ.
Vec3d rgb_to_xyz(const Vec3d& c) {
    return {0.4124564 * c[0] + 0.3575761 * c[1] + 0.1804375 * c[2], 0.2126729 * c[0] + 0.7151522 * c[1] + 0.0721750 * c[2],
            0.0193339 * c[0] + 0.1191920 * c[1] + 0.9503041 * c[2]};
}
Vec3d xyz_to_rgb(const Vec3d& c) {
    return {3.2404542 * c[0] - 1.5371385 * c[1] - 0.4985314 * c[2], -0.9692660 * c[0] + 1.8760108 * c[1] + 0.0415560 * c[2],
            0.0556434 * c[0] - 0.2040259 * c[1] + 1.0572252 * c[2]};
}
// The reference white: XYZ of RGB (1, 1, 1).
const Vec3d white = rgb_to_xyz({1, 1, 1});

// YCxCz: linear in XYZ relative to the white (Zhang and Wandell's opponent space).
Vec3d xyz_to_ycxcz(const Vec3d& c) {
    const double x = c[0] / white[0], y = c[1] / white[1], z = c[2] / white[2];
    return {116 * y - 16, 500 * (x - y), 200 * (y - z)};
}
Vec3d ycxcz_to_xyz(const Vec3d& c) {
    const double y = (c[0] + 16) / 116, x = y + c[1] / 500, z = y - c[2] / 200;
    return {x * white[0], y * white[1], z * white[2]};
}

Vec3d xyz_to_lab(const Vec3d& c) {
    auto f = [](double t) {
        constexpr double d = 6.0 / 29.0;
        return t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
    };
    const double fx = f(c[0] / white[0]), fy = f(c[1] / white[1]), fz = f(c[2] / white[2]);
    return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

// Hunt effect: chroma shrinks with lightness.
Vec3d hunt(const Vec3d& lab) { return {lab[0], 0.01 * lab[0] * lab[1], 0.01 * lab[0] * lab[2]}; }

double hyab(const Vec3d& a, const Vec3d& b) {
    const double da = a[1] - b[1], db = a[2] - b[2];
    return std::abs(a[0] - b[0]) + std::sqrt(da * da + db * db);
}

constexpr double qc = 0.7, qf = 0.5, pc = 0.4, pt = 0.95;

// One plane of doubles, row-major.
struct Plane {
    int w = 0, h = 0;
    std::vector<double> v;
    Plane(int w_, int h_) : w(w_), h(h_), v(size_t(w_) * size_t(h_), 0.0) {}
    double& at(int x, int y) { return v[size_t(y) * size_t(w) + size_t(x)]; }
    double at(int x, int y) const { return v[size_t(y) * size_t(w) + size_t(x)]; }
};

// Separable convolution with kernels kx (along x) and ky (along y), both of odd size 2r + 1;
// the edge pixels repeat beyond the border.
Plane convolve(const Plane& in, const std::vector<double>& kx, const std::vector<double>& ky) {
    const int rx = int(kx.size() / 2), ry = int(ky.size() / 2);
    Plane tmp(in.w, in.h), out(in.w, in.h);
    for (int y = 0; y < in.h; ++y)
        for (int x = 0; x < in.w; ++x) {
            double s = 0;
            for (int i = -rx; i <= rx; ++i) s += kx[size_t(i + rx)] * in.at(std::clamp(x + i, 0, in.w - 1), y);
            tmp.at(x, y) = s;
        }
    for (int y = 0; y < in.h; ++y)
        for (int x = 0; x < in.w; ++x) {
            double s = 0;
            for (int i = -ry; i <= ry; ++i) s += ky[size_t(i + ry)] * tmp.at(x, std::clamp(y + i, 0, in.h - 1));
            out.at(x, y) = s;
        }
    return out;
}

// The contrast sensitivity function of one opponent channel, in the spatial domain: a sum of
// Gaussians sum_k a_k sqrt(pi / b_k) exp(-pi^2 d^2 / b_k), d in degrees (paper, eq. 2 and 3).
struct Csf {
    double a1, b1, a2, b2;
};
constexpr Csf csf_channels[3] = {{1, 0.0047, 0, 1e-5}, {1, 0.0053, 0, 1e-5}, {34.1, 0.04, 13.5, 0.025}};

// Filters one channel with its CSF: each Gaussian term is separable, and the terms add; the
// kernel (of every channel the same radius, from the widest b) is normalised to sum 1.
Plane csf_filter(const Plane& in, const Csf& c, double ppd) {
    const int r = int(std::ceil(3 * std::sqrt(0.04 / (2 * M_PI * M_PI)) * ppd));
    const double pi2 = M_PI * M_PI;
    auto term = [&](double a, double b, double& sum) {
        std::vector<double> k(size_t(2 * r + 1));
        double s1 = 0;
        for (int i = -r; i <= r; ++i) {
            const double d = double(i) / ppd;
            k[size_t(i + r)] = std::exp(-pi2 * d * d / b);
            s1 += k[size_t(i + r)];
        }
        sum += a * std::sqrt(M_PI / b) * s1 * s1;
        return k;
    };
    double total = 0;
    const std::vector<double> k1 = term(c.a1, c.b1, total);
    const std::vector<double> k2 = term(c.a2, c.b2, total);
    Plane out = convolve(in, k1, k1);
    const double w1 = c.a1 * std::sqrt(M_PI / c.b1) / total;
    for (double& v : out.v) v *= w1;
    if (c.a2 != 0) {
        const Plane second = convolve(in, k2, k2);
        const double w2 = c.a2 * std::sqrt(M_PI / c.b2) / total;
        for (size_t i = 0; i < out.v.size(); ++i) out.v[i] += w2 * second.v[i];
    }
    return out;
}

// Scales the positive entries of k to sum 1 and the negative ones to sum -1.
void normalize_signed(std::vector<double>& k) {
    double pos = 0, neg = 0;
    for (double v : k) (v > 0 ? pos : neg) += v;
    for (double& v : k) v = v > 0 ? v / pos : (v < 0 ? v / -neg : 0);
}

// Edge (first-derivative) and point (second-derivative) magnitudes of a luminance plane; the
// Gaussian's standard deviation is half of 0.082 degrees. The kernels G(x) g(y) and g(x) G(y) are
// separable; normalising the 1-D derivative factor's signs apart and the Gaussian factor to sum 1
// gives the 2-D kernels whose positive and negative weights sum to 1 and -1.
void features(const Plane& lum, double ppd, Plane& edges, Plane& points) {
    const double sd = 0.5 * 0.082 * ppd;
    const int r = int(std::ceil(3 * sd));
    std::vector<double> g(size_t(2 * r + 1)), d1(g.size()), d2(g.size());
    double gs = 0;
    for (int i = -r; i <= r; ++i) {
        const double x = double(i), e = std::exp(-x * x / (2 * sd * sd));
        g[size_t(i + r)] = e;
        gs += e;
        d1[size_t(i + r)] = -x * e;
        d2[size_t(i + r)] = (x * x / (sd * sd) - 1) * e;
    }
    for (double& v : g) v /= gs;
    normalize_signed(d1);
    normalize_signed(d2);
    const Plane ex = convolve(lum, d1, g), ey = convolve(lum, g, d1);
    const Plane px = convolve(lum, d2, g), py = convolve(lum, g, d2);
    for (size_t i = 0; i < lum.v.size(); ++i) {
        edges.v[i] = std::hypot(ex.v[i], ey.v[i]);
        points.v[i] = std::hypot(px.v[i], py.v[i]);
    }
}

}  // namespace

double rel_mse(const Image& image, const Image& reference, double eps) {
    check_sizes(image, reference, "rel_mse");
    if (image.pixels.empty()) return 0;
    double sum = 0;
    for (size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double x = image.pixels[i][c], r = reference.pixels[i][c];
            sum += (x - r) * (x - r) / (r * r + eps);
        }
    return sum / (3.0 * double(image.pixels.size()));
}

double mape(const Image& image, const Image& reference, double eps) {
    check_sizes(image, reference, "mape");
    if (image.pixels.empty()) return 0;
    double sum = 0;
    for (size_t i = 0; i < image.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double x = image.pixels[i][c], r = reference.pixels[i][c];
            sum += std::abs(x - r) / (std::abs(r) + eps);
        }
    return sum / (3.0 * double(image.pixels.size()));
}

std::vector<float> rel_mse_map(const Image& image, const Image& reference, double eps) {
    check_sizes(image, reference, "rel_mse_map");
    std::vector<float> out(image.pixels.size());
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        double s = 0;
        for (int c = 0; c < 3; ++c) {
            const double x = image.pixels[i][c], r = reference.pixels[i][c];
            s += (x - r) * (x - r) / (r * r + eps);
        }
        out[i] = float(s / 3);
    }
    return out;
}

std::vector<float> flip_map(const Image& test, const Image& reference, double ppd) {
    check_sizes(test, reference, "flip");
    const int w = test.width, h = test.height;
    const size_t n = test.pixels.size();
    if (n == 0) return {};
    // Both images into YCxCz planes, and their luminance (y = Y / Yn) for the features.
    auto opponent = [&](const Image& img, std::array<Plane, 3>& ycc, Plane& lum) {
        for (size_t i = 0; i < n; ++i) {
            const Spectrum& p = img.pixels[i];
            const Vec3d rgb = {std::clamp(double(p.r), 0.0, 1.0), std::clamp(double(p.g), 0.0, 1.0), std::clamp(double(p.b), 0.0, 1.0)};
            const Vec3d o = xyz_to_ycxcz(rgb_to_xyz(rgb));
            for (int c = 0; c < 3; ++c) ycc[size_t(c)].v[i] = o[size_t(c)];
            lum.v[i] = (o[0] + 16) / 116;
        }
    };
    std::array<Plane, 3> ycc_t{Plane(w, h), Plane(w, h), Plane(w, h)}, ycc_r{Plane(w, h), Plane(w, h), Plane(w, h)};
    Plane lum_t(w, h), lum_r(w, h);
    opponent(test, ycc_t, lum_t);
    opponent(reference, ycc_r, lum_r);
    for (int c = 0; c < 3; ++c) {
        ycc_t[size_t(c)] = csf_filter(ycc_t[size_t(c)], csf_channels[c], ppd);
        ycc_r[size_t(c)] = csf_filter(ycc_r[size_t(c)], csf_channels[c], ppd);
    }
    // The filtered colours back to linear RGB, clamped to [0, 1], then to Hunt-adjusted L*a*b*.
    auto perceptual = [&](const std::array<Plane, 3>& ycc, size_t i) {
        Vec3d rgb = xyz_to_rgb(ycxcz_to_xyz({ycc[0].v[i], ycc[1].v[i], ycc[2].v[i]}));
        for (double& v : rgb) v = std::clamp(v, 0.0, 1.0);
        return hunt(xyz_to_lab(rgb_to_xyz(rgb)));
    };
    // The largest colour difference: between Hunt-adjusted green and blue.
    const double cmax = std::pow(hyab(hunt(xyz_to_lab(rgb_to_xyz({0, 1, 0}))), hunt(xyz_to_lab(rgb_to_xyz({0, 0, 1})))), qc);
    Plane et(w, h), pt_(w, h), er(w, h), pr(w, h);
    features(lum_t, ppd, et, pt_);
    features(lum_r, ppd, er, pr);
    std::vector<float> out(n);
    for (size_t i = 0; i < n; ++i) {
        const double d = std::pow(hyab(perceptual(ycc_t, i), perceptual(ycc_r, i)), qc);
        // Small differences are stretched over [0, pt), the rest compressed into [pt, 1].
        const double dc = d < pc * cmax ? pt / (pc * cmax) * d : pt + (d - pc * cmax) / (cmax - pc * cmax) * (1 - pt);
        const double df = std::min(
            1.0, std::pow(std::max(std::abs(et.v[i] - er.v[i]), std::abs(pt_.v[i] - pr.v[i])) / std::sqrt(2.0), qf));
        out[i] = dc > 0 ? float(std::clamp(std::pow(std::min(dc, 1.0), 1 - df), 0.0, 1.0)) : 0.0f;
    }
    return out;
}

double flip(const Image& test, const Image& reference, double ppd) {
    const std::vector<float> m = flip_map(test, reference, ppd);
    if (m.empty()) return 0;
    double s = 0;
    for (float v : m) s += v;
    return s / double(m.size());
}

}  // namespace neumann
