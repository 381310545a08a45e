// Pearson chi-square goodness-of-fit tests of a sampling routine against the density it claims.
// Samples are histogrammed on a grid, expected counts come from adaptive Gauss-Legendre quadrature of
// the pdf over each cell, and cells with small expectations are pooled (the scheme of Mitsuba's
// chi2 test, Jakob et al.; Pearson 1900). Header-only: every test folder may include it.
//
// Usage (directions, any frame as long as sample and pdf agree):
//   Chi2Result r = chi2_sphere([&](Vec2f u, float u_lobe) -> std::optional<Vec3f> { ... },
//                              [&](Vec3f w) { return pdf(w); },
//                              {.samples = 200'000, .theta_bins = 20, .phi_bins = 40, .tests = 4});
//   EXPECT_TRUE(r.passed) << r.summary;
// For a family of tests, collect r.p_value and use holm_bonferroni(), and require r.checks_passed.
// sample and pdf are called from several threads at once unless .parallel = false.
#pragma once
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/parallel.h"
#include "math/rng.h"
#include "math/vec.h"
#include "stat/incomplete_gamma.h"
#include "stat/multiple_testing.h"
#include "stat/seed.h"

namespace neumann::stat {

/// Options of chi2_sphere (first six fields in the order of the common designated initialisers).
struct Chi2Options {
    int samples = 1'000'000;
    int theta_bins = 50;        // bins in cos(theta) over [-1, 1]; an even count puts the horizon on an edge
    int phi_bins = 100;         // bins in phi over [0, 2 pi), phi = atan2(y, x)
    double alpha = 0.01;        // significance level of the family
    int tests = 1;              // Bonferroni divisor: passed = p > alpha / tests
    uint64_t seed = 1;
    double min_expected = 5;    // cells expecting fewer samples are pooled
    int quad_depth = 7;         // maximum adaptive subdivision depth of the per-cell quadrature
    double max_pdf_integral = 1 + 1e-3;
    double zero_pdf_tolerance = 1e-5;  // allowed fraction of samples in zero-pdf cells / with pdf(w) == 0
    bool parallel = true;
    int worst_cells = 8;        // cells listed in the summary
    // Quadrature stops refining a cell when the error estimate is below either tolerance: relative
    // to the cell's mass, or absolute in expected counts.
    double quad_rel_tol = 1e-4;
    double quad_abs_tol_counts = 0.01;
};

/// Options of the chi-square tests on [0, 1] and [0, 1]^2 and over discrete outcomes.
struct Chi2GridOptions {
    int samples = 1'000'000;
    int x_bins = 50;
    int y_bins = 50;            // ignored in 1-D
    double alpha = 0.01;
    int tests = 1;
    uint64_t seed = 1;
    double min_expected = 5;
    int quad_depth = 7;
    double max_pdf_integral = 1 + 1e-3;
    double zero_pdf_tolerance = 1e-5;
    bool parallel = true;
    int worst_cells = 8;
    double quad_rel_tol = 1e-4;
    double quad_abs_tol_counts = 0.01;
};

struct Chi2Result {
    bool passed = false;         // checks_passed && p_value > alpha / tests
    double p_value = 0;          // raw p-value, for Holm over a family
    double pdf_integral = 0;     // numerical integral of the pdf over the domain
    std::string summary;         // statistic, dof, checks and the worst cells
    double chi2 = 0;
    int dof = 0;
    bool checks_passed = false;  // integral <= max, no invalid samples, zero-pdf hits within tolerance
    int64_t samples = 0;
    int64_t failed_samples = 0;      // sampler returned nothing (expected: 1 - pdf_integral)
    int64_t invalid_samples = 0;     // non-finite, non-unit or out-of-domain sample values
    int64_t zero_cell_samples = 0;   // samples in cells whose pdf integral is exactly zero
    int64_t zero_pdf_samples = 0;    // samples at which pdf() itself returns zero
    int64_t bad_pdf_values = 0;      // negative or non-finite pdf values met by the quadrature
};

// ------------------------------------------------------------------------------------------------
namespace detail {

// 8-point Gauss-Legendre rule on [-1, 1] (standard tabulated nodes and weights). Each cell gets the
// whole-cell rule and its four quadrants' rules, refined where they disagree. (A 4-point rule was
// tried: it misjudges cells cut by the horizon or the critical angle, and the failure bucket, whose
// expectation is N (1 - integral), then exposes its error.)
inline constexpr int gl_order = 8;
inline constexpr double gl_nodes[gl_order] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                              -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                              0.7966664774136267,  0.9602898564975363};
inline constexpr double gl_weights[gl_order] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                                0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                                0.2223810344533745, 0.1012285362903763};

template <class F> double gauss_1d(const F& f, double x0, double x1) {
    double c = 0.5 * (x0 + x1), h = 0.5 * (x1 - x0), s = 0;
    for (int i = 0; i < gl_order; ++i) s += gl_weights[i] * f(c + h * gl_nodes[i]);
    return s * h;
}

template <class F> double gauss_2d(const F& f, double x0, double x1, double y0, double y1) {
    double cx = 0.5 * (x0 + x1), hx = 0.5 * (x1 - x0), cy = 0.5 * (y0 + y1), hy = 0.5 * (y1 - y0), s = 0;
    for (int i = 0; i < gl_order; ++i)
        for (int j = 0; j < gl_order; ++j)
            s += gl_weights[i] * gl_weights[j] * f(cx + hx * gl_nodes[i], cy + hy * gl_nodes[j]);
    return s * hx * hy;
}

// Adaptive refinement: compare the rule on the interval with the sum over its halves; recurse where
// they disagree. Peaked lobes and discontinuities (horizon, total internal reflection) need this.
template <class F> double adaptive_1d(const F& f, double x0, double x1, double whole, int depth, double abs_tol, double rel_tol) {
    double xm = 0.5 * (x0 + x1);
    double a = gauss_1d(f, x0, xm), b = gauss_1d(f, xm, x1), sum = a + b;
    if (depth <= 0 || std::abs(sum - whole) <= std::max(abs_tol, rel_tol * std::abs(sum))) return sum;
    return adaptive_1d(f, x0, xm, a, depth - 1, abs_tol * 0.5, rel_tol) +
           adaptive_1d(f, xm, x1, b, depth - 1, abs_tol * 0.5, rel_tol);
}

template <class F>
double adaptive_2d(const F& f, double x0, double x1, double y0, double y1, double whole, int depth, double abs_tol, double rel_tol) {
    double xm = 0.5 * (x0 + x1), ym = 0.5 * (y0 + y1);
    double q[4] = {gauss_2d(f, x0, xm, y0, ym), gauss_2d(f, xm, x1, y0, ym), gauss_2d(f, x0, xm, ym, y1),
                   gauss_2d(f, xm, x1, ym, y1)};
    double sum = q[0] + q[1] + q[2] + q[3];
    if (depth <= 0 || std::abs(sum - whole) <= std::max(abs_tol, rel_tol * std::abs(sum))) return sum;
    double t = abs_tol * 0.5;
    return adaptive_2d(f, x0, xm, y0, ym, q[0], depth - 1, t, rel_tol) + adaptive_2d(f, xm, x1, y0, ym, q[1], depth - 1, t, rel_tol) +
           adaptive_2d(f, x0, xm, ym, y1, q[2], depth - 1, t, rel_tol) + adaptive_2d(f, xm, x1, ym, y1, q[3], depth - 1, t, rel_tol);
}

inline void run_indexed(int64_t n, bool parallel, const std::function<void(int64_t)>& body) {
    if (parallel) parallel_for(0, n, body, 1);
    else for (int64_t i = 0; i < n; ++i) body(i);
}

inline std::string format(const char* fmt, double a = 0, double b = 0, double c = 0, double d = 0, double e = 0, double f = 0) {
    char buf[512];
    std::snprintf(buf, sizeof(buf), fmt, a, b, c, d, e, f);
    return buf;
}

// Counts per cell from the sampler; the sampler sees (u.x, u.y, u_lobe) from a PCG32 stream keyed
// by (seed, chunk), so the histogram does not depend on the thread count.
struct Histogram {
    std::vector<int64_t> counts;
    int64_t failed = 0, invalid = 0, zero_pdf = 0;
};

// bin(u0, u1, u2, counts, hist) adds one sample to the chunk-local histogram.
template <class BinOne>
Histogram histogram(int samples, size_t cells, uint64_t seed, bool parallel, const BinOne& bin_one) {
    constexpr int64_t chunk = 1 << 14;
    const int64_t chunks = (int64_t(samples) + chunk - 1) / chunk;
    std::vector<Histogram> parts(static_cast<size_t>(chunks));
    run_indexed(chunks, parallel, [&](int64_t c) {
        Histogram& h = parts[size_t(c)];
        h.counts.assign(cells, 0);
        Pcg32 rng = Pcg32::stream(seed, uint64_t(c), 0x63686932ull);
        int64_t end = std::min<int64_t>(samples, (c + 1) * chunk);
        for (int64_t i = c * chunk; i < end; ++i) {
            float u0 = rng.next_float(), u1 = rng.next_float(), u2 = rng.next_float();
            bin_one(u0, u1, u2, h);
        }
    });
    Histogram total;
    total.counts.assign(cells, 0);
    for (const Histogram& h : parts) {
        for (size_t i = 0; i < cells; ++i) total.counts[i] += h.counts[i];
        total.failed += h.failed;
        total.invalid += h.invalid;
        total.zero_pdf += h.zero_pdf;
    }
    return total;
}

}  // namespace detail

/// The Pearson statistic over given observed and expected counts, with pooling of cells expecting
/// fewer than min_expected. Cells with expected == 0 are left out of the statistic; observations
/// in them are returned in zero_cell_samples (the caller decides whether that fails the test).
/// label(i) describes cell i for the summary.
inline Chi2Result chi2_from_counts(const std::vector<double>& observed, const std::vector<double>& expected,
                                   double alpha, int tests, double min_expected = 5,
                                   const std::function<std::string(size_t)>& label = {}, int worst_cells = 8) {
    Chi2Result r;
    struct Cell { size_t index; double obs, exp; };
    std::vector<Cell> kept, low;
    double total_obs = 0;
    for (size_t i = 0; i < observed.size(); ++i) {
        total_obs += observed[i];
        if (expected[i] <= 0) {
            r.zero_cell_samples += int64_t(observed[i]);
            continue;
        }
        (expected[i] < min_expected ? low : kept).push_back({i, observed[i], expected[i]});
    }
    r.samples = int64_t(total_obs);
    // All low cells go into one pool; a pool still below the threshold joins the smallest cell.
    double pool_obs = 0, pool_exp = 0;
    for (const Cell& c : low) { pool_obs += c.obs; pool_exp += c.exp; }
    const size_t pooled_cells = low.size();
    if (pool_exp >= min_expected || (kept.empty() && pool_exp > 0)) {
        kept.push_back({size_t(-1), pool_obs, pool_exp});
    } else if (pool_exp > 0) {
        auto smallest = std::min_element(kept.begin(), kept.end(), [](const Cell& a, const Cell& b) { return a.exp < b.exp; });
        smallest->obs += pool_obs;
        smallest->exp += pool_exp;
        smallest->index = size_t(-2);
    }
    double chi2 = 0;
    for (const Cell& c : kept) chi2 += sqr(c.obs - c.exp) / c.exp;
    r.chi2 = chi2;
    r.dof = int(kept.size()) - 1;
    r.p_value = r.dof > 0 ? chi2_survival(chi2, r.dof) : (chi2 == 0 ? 1.0 : 0.0);
    r.checks_passed = true;
    r.passed = r.p_value > alpha / std::max(1, tests);

    std::string s = detail::format("chi2 = %.1f, dof = %.0f, p = %.4g (threshold %.3g); %.0f cells pooled\n", chi2, r.dof,
                                   r.p_value, alpha / std::max(1, tests), double(pooled_cells));
    std::sort(kept.begin(), kept.end(), [](const Cell& a, const Cell& b) {
        return sqr(a.obs - a.exp) / a.exp > sqr(b.obs - b.exp) / b.exp;
    });
    s += "worst cells:\n";
    for (int k = 0; k < std::min<int>(worst_cells, int(kept.size())); ++k) {
        const Cell& c = kept[size_t(k)];
        std::string name = c.index == size_t(-1) ? std::string("pool of low cells")
                           : c.index == size_t(-2) ? std::string("smallest cell + pool")
                           : label ? label(c.index) : detail::format("cell %.0f", double(c.index));
        // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on chained temporaries here.
        s += "  ";
        s += name;
        s += detail::format(": observed %.0f, expected %.1f, contribution %.1f\n", c.obs, c.exp, sqr(c.obs - c.exp) / c.exp);
    }
    r.summary = s;
    return r;
}

namespace detail {
// Shared tail of the sampled tests: the failure bucket, the checks and the summary header.
inline Chi2Result finish(std::vector<double> observed, std::vector<double> expected, const Histogram& h, double integral,
                         int samples, double alpha, int tests, double min_expected, double max_integral,
                         double zero_tol, int64_t bad_pdf, const std::function<std::string(size_t)>& label, int worst) {
    // Samples that fail are a cell of their own: the sampler fails with probability 1 - integral.
    observed.push_back(double(h.failed));
    expected.push_back(std::max(0.0, double(samples) * (1 - integral)));
    if (expected.back() == 0 && h.failed > 0) expected.back() = 1e-300;  // pooled, not a zero cell
    const size_t fail_cell = observed.size() - 1;
    auto lbl = [&](size_t i) { return i == fail_cell ? std::string("no sample returned") : label(i); };
    Chi2Result r = chi2_from_counts(observed, expected, alpha, tests, min_expected, lbl, worst);
    r.pdf_integral = integral;
    r.samples = samples;
    r.failed_samples = h.failed;
    r.invalid_samples = h.invalid;
    r.zero_pdf_samples = h.zero_pdf;
    r.bad_pdf_values = bad_pdf;
    const double allowed = zero_tol * samples;
    r.checks_passed = integral <= max_integral && h.invalid == 0 && bad_pdf == 0 &&
                      double(r.zero_cell_samples) <= allowed && double(h.zero_pdf) <= allowed;
    r.passed = r.passed && r.checks_passed;
    std::string head = std::string(r.passed ? "PASSED" : "FAILED") +
                       format(": pdf integral = %.6f (max %.6f), samples %.0f, failed %.0f\n", integral, max_integral,
                              samples, double(h.failed));
    head += format("invalid samples %.0f, samples in zero-pdf cells %.0f, samples with pdf == 0: %.0f (allowed %.1f), "
                   "bad pdf values %.0f\n",
                   double(h.invalid), double(r.zero_cell_samples), double(h.zero_pdf), allowed, double(bad_pdf));
    r.summary = head + r.summary;
    return r;
}
}  // namespace detail

/// Chi-square test of a direction sampler against its solid-angle pdf over the whole sphere.
/// sample(u, u_lobe) returns a unit direction or nothing (a failed sample, e.g. below the horizon);
/// pdf(w) is the density per steradian of the directions sample returns.
inline Chi2Result chi2_sphere(const std::function<std::optional<Vec3f>(Vec2f u, float u_lobe)>& sample,
                              const std::function<float(Vec3f)>& pdf, const Chi2Options& opt = {}) {
    const int nt = opt.theta_bins, np = opt.phi_bins;
    const size_t cells = size_t(nt) * size_t(np);
    const double dz = 2.0 / nt, dphi = 2 * 3.14159265358979323846 / np;

    detail::Histogram h = detail::histogram(opt.samples, cells, opt.seed, opt.parallel,
                                            [&](float u0, float u1, float u2, detail::Histogram& out) {
        std::optional<Vec3f> w = sample(Vec2f(u0, u1), u2);
        if (!w) { ++out.failed; return; }
        if (!is_finite(*w) || std::abs(length(*w) - 1) > 1e-3f) { ++out.invalid; return; }
        float p = pdf(*w);
        if (!(p > 0)) ++out.zero_pdf;
        int it = std::clamp(int((double(w->z) + 1) / dz), 0, nt - 1);
        double phi = std::atan2(double(w->y), double(w->x));
        if (phi < 0) phi += 2 * 3.14159265358979323846;
        int ip = std::clamp(int(phi / dphi), 0, np - 1);
        ++out.counts[size_t(it) * size_t(np) + size_t(ip)];
    });

    // Expected counts: integrate pdf(cos theta, phi) d(cos theta) d(phi) over each cell.
    std::atomic<int64_t> bad_pdf{0};
    auto f = [&](double z, double phi) {
        double s = std::sqrt(std::max(0.0, 1 - z * z));
        float p = pdf(Vec3f(float(s * std::cos(phi)), float(s * std::sin(phi)), float(z)));
        if (!std::isfinite(p) || p < 0) { bad_pdf.fetch_add(1, std::memory_order_relaxed); return 0.0; }
        return double(p);
    };
    std::vector<double> prob(cells, 0);
    const double abs_tol = opt.quad_abs_tol_counts / std::max(1, opt.samples);
    detail::run_indexed(nt, opt.parallel, [&](int64_t it) {
        double z0 = -1 + dz * double(it), z1 = it + 1 == nt ? 1.0 : z0 + dz;
        for (int ip = 0; ip < np; ++ip) {
            double p0 = dphi * ip, p1 = p0 + dphi;
            double whole = detail::gauss_2d(f, z0, z1, p0, p1);
            prob[size_t(it) * size_t(np) + size_t(ip)] = detail::adaptive_2d(f, z0, z1, p0, p1, whole, opt.quad_depth, abs_tol, opt.quad_rel_tol);
        }
    });
    double integral = 0;
    for (double p : prob) integral += p;
    std::vector<double> observed(cells), expected(cells);
    for (size_t i = 0; i < cells; ++i) {
        observed[i] = double(h.counts[i]);
        expected[i] = prob[i] * opt.samples;
    }
    auto label = [&](size_t i) {
        int it = int(i / size_t(np)), ip = int(i % size_t(np));
        return detail::format("cos(theta) [%.3f, %.3f] phi [%.3f, %.3f]", -1 + dz * it, -1 + dz * (it + 1), dphi * ip,
                              dphi * (ip + 1));
    };
    return detail::finish(std::move(observed), std::move(expected), h, integral, opt.samples, opt.alpha, opt.tests,
                          opt.min_expected, opt.max_pdf_integral, opt.zero_pdf_tolerance, bad_pdf.load(), label,
                          opt.worst_cells);
}

/// Chi-square test of a sampler on [0, 1]^2 against its density there (x_bins x y_bins cells).
inline Chi2Result chi2_square(const std::function<std::optional<Vec2f>(Vec2f u, float u_extra)>& sample,
                              const std::function<float(Vec2f)>& pdf, const Chi2GridOptions& opt = {}) {
    const int nx = opt.x_bins, ny = opt.y_bins;
    const size_t cells = size_t(nx) * size_t(ny);
    detail::Histogram h = detail::histogram(opt.samples, cells, opt.seed, opt.parallel,
                                            [&](float u0, float u1, float u2, detail::Histogram& out) {
        std::optional<Vec2f> p = sample(Vec2f(u0, u1), u2);
        if (!p) { ++out.failed; return; }
        if (!std::isfinite(p->x) || !std::isfinite(p->y) || p->x < 0 || p->x > 1 || p->y < 0 || p->y > 1) { ++out.invalid; return; }
        if (!(pdf(*p) > 0)) ++out.zero_pdf;
        int ix = std::clamp(int(double(p->x) * nx), 0, nx - 1), iy = std::clamp(int(double(p->y) * ny), 0, ny - 1);
        ++out.counts[size_t(iy) * size_t(nx) + size_t(ix)];
    });
    std::atomic<int64_t> bad_pdf{0};
    auto f = [&](double x, double y) {
        float p = pdf(Vec2f(float(x), float(y)));
        if (!std::isfinite(p) || p < 0) { bad_pdf.fetch_add(1, std::memory_order_relaxed); return 0.0; }
        return double(p);
    };
    std::vector<double> prob(cells, 0);
    const double abs_tol = opt.quad_abs_tol_counts / std::max(1, opt.samples);
    detail::run_indexed(ny, opt.parallel, [&](int64_t iy) {
        double y0 = double(iy) / ny, y1 = double(iy + 1) / ny;
        for (int ix = 0; ix < nx; ++ix) {
            double x0 = double(ix) / nx, x1 = double(ix + 1) / nx;
            double whole = detail::gauss_2d(f, x0, x1, y0, y1);
            prob[size_t(iy) * size_t(nx) + size_t(ix)] = detail::adaptive_2d(f, x0, x1, y0, y1, whole, opt.quad_depth, abs_tol, opt.quad_rel_tol);
        }
    });
    double integral = 0;
    for (double p : prob) integral += p;
    std::vector<double> observed(cells), expected(cells);
    for (size_t i = 0; i < cells; ++i) { observed[i] = double(h.counts[i]); expected[i] = prob[i] * opt.samples; }
    auto label = [&](size_t i) {
        int iy = int(i / size_t(nx)), ix = int(i % size_t(nx));
        return detail::format("x [%.3f, %.3f] y [%.3f, %.3f]", double(ix) / nx, double(ix + 1) / nx, double(iy) / ny,
                              double(iy + 1) / ny);
    };
    return detail::finish(std::move(observed), std::move(expected), h, integral, opt.samples, opt.alpha, opt.tests,
                          opt.min_expected, opt.max_pdf_integral, opt.zero_pdf_tolerance, bad_pdf.load(), label,
                          opt.worst_cells);
}

/// Chi-square test of a sampler on [0, 1] against its density there (x_bins cells).
/// sample(u, u_extra) gets two uniform numbers; use the second for discrete choices if needed.
inline Chi2Result chi2_interval(const std::function<std::optional<float>(float u, float u_extra)>& sample,
                                const std::function<float(float)>& pdf, const Chi2GridOptions& opt = {}) {
    const int nx = opt.x_bins;
    detail::Histogram h = detail::histogram(opt.samples, size_t(nx), opt.seed, opt.parallel,
                                            [&](float u0, float u1, float, detail::Histogram& out) {
        std::optional<float> x = sample(u0, u1);
        if (!x) { ++out.failed; return; }
        if (!std::isfinite(*x) || *x < 0 || *x > 1) { ++out.invalid; return; }
        if (!(pdf(*x) > 0)) ++out.zero_pdf;
        ++out.counts[size_t(std::clamp(int(double(*x) * nx), 0, nx - 1))];
    });
    std::atomic<int64_t> bad_pdf{0};
    auto f = [&](double x) {
        float p = pdf(float(x));
        if (!std::isfinite(p) || p < 0) { bad_pdf.fetch_add(1, std::memory_order_relaxed); return 0.0; }
        return double(p);
    };
    std::vector<double> prob(static_cast<size_t>(nx), 0.0);
    const double abs_tol = opt.quad_abs_tol_counts / std::max(1, opt.samples);
    for (int ix = 0; ix < nx; ++ix) {
        double x0 = double(ix) / nx, x1 = double(ix + 1) / nx;
        prob[size_t(ix)] = detail::adaptive_1d(f, x0, x1, detail::gauss_1d(f, x0, x1), opt.quad_depth + 4, abs_tol, opt.quad_rel_tol);
    }
    double integral = 0;
    for (double p : prob) integral += p;
    std::vector<double> observed(static_cast<size_t>(nx)), expected(static_cast<size_t>(nx));
    for (size_t i = 0; i < size_t(nx); ++i) { observed[i] = double(h.counts[i]); expected[i] = prob[i] * opt.samples; }
    auto label = [&](size_t i) { return detail::format("x [%.4f, %.4f]", double(i) / nx, double(i + 1) / nx); };
    return detail::finish(std::move(observed), std::move(expected), h, integral, opt.samples, opt.alpha, opt.tests,
                          opt.min_expected, opt.max_pdf_integral, opt.zero_pdf_tolerance, bad_pdf.load(), label,
                          opt.worst_cells);
}

/// Chi-square test of a discrete sampler (an alias table, a light-selection PMF) against its pmf.
/// sample(u, u_extra) returns an index in [0, pmf.size()) or nothing; x_bins/y_bins are unused.
inline Chi2Result chi2_discrete(const std::function<std::optional<int>(float u, float u_extra)>& sample,
                                const std::vector<double>& pmf, const Chi2GridOptions& opt = {}) {
    const size_t n = pmf.size();
    detail::Histogram h = detail::histogram(opt.samples, n, opt.seed, opt.parallel,
                                            [&](float u0, float u1, float, detail::Histogram& out) {
        std::optional<int> k = sample(u0, u1);
        if (!k) { ++out.failed; return; }
        if (*k < 0 || size_t(*k) >= n) { ++out.invalid; return; }
        if (!(pmf[size_t(*k)] > 0)) ++out.zero_pdf;
        ++out.counts[size_t(*k)];
    });
    double integral = 0;
    int64_t bad = 0;
    std::vector<double> observed(n), expected(n);
    for (size_t i = 0; i < n; ++i) {
        if (!std::isfinite(pmf[i]) || pmf[i] < 0) ++bad;
        integral += pmf[i];
        observed[i] = double(h.counts[i]);
        expected[i] = std::max(0.0, pmf[i]) * opt.samples;
    }
    auto label = [&](size_t i) { return detail::format("outcome %.0f", double(i)); };
    return detail::finish(std::move(observed), std::move(expected), h, integral, opt.samples, opt.alpha, opt.tests,
                          opt.min_expected, opt.max_pdf_integral, opt.zero_pdf_tolerance, bad, label, opt.worst_cells);
}

/// Numerical integral of a solid-angle density over the sphere (or any function of direction), by
/// the same quadrature as chi2_sphere on a theta_bins x phi_bins grid.
inline double integrate_sphere(const std::function<double(Vec3f)>& f, int theta_bins = 50, int phi_bins = 100, int depth = 5,
                               bool parallel = true) {
    const double dz = 2.0 / theta_bins, dphi = 2 * 3.14159265358979323846 / phi_bins;
    auto g = [&](double z, double phi) {
        double s = std::sqrt(std::max(0.0, 1 - z * z));
        return f(Vec3f(float(s * std::cos(phi)), float(s * std::sin(phi)), float(z)));
    };
    std::vector<double> rows(static_cast<size_t>(theta_bins), 0.0);
    const double abs_tol = 1e-6 / (double(theta_bins) * phi_bins);  // total error about 1e-6
    detail::run_indexed(theta_bins, parallel, [&](int64_t it) {
        double z0 = -1 + dz * double(it), z1 = z0 + dz, sum = 0;
        for (int ip = 0; ip < phi_bins; ++ip) {
            double p0 = dphi * ip, p1 = p0 + dphi;
            sum += detail::adaptive_2d(g, z0, z1, p0, p1, detail::gauss_2d(g, z0, z1, p0, p1), depth, abs_tol, 1e-5);
        }
        rows[size_t(it)] = sum;
    });
    double total = 0;
    for (double r : rows) total += r;
    return total;
}

/// A family of chi-square results judged together: Holm-Bonferroni over the p-values at alpha,
/// and every non-statistical check must hold.
class Chi2Family {
  public:
    explicit Chi2Family(double alpha = 0.01) : alpha_(alpha) {}
    void add(std::string name, Chi2Result r) { names_.push_back(std::move(name)); results_.push_back(std::move(r)); }
    size_t size() const { return results_.size(); }
    const Chi2Result& operator[](size_t i) const { return results_[i]; }
    std::vector<double> p_values() const {
        std::vector<double> p;
        for (const Chi2Result& r : results_) p.push_back(r.p_value);
        return p;
    }
    /// Indices of the members that fail (rejected by Holm or failing a check).
    std::vector<size_t> failures() const {
        std::vector<bool> rejected = holm_bonferroni(p_values(), alpha_);
        std::vector<size_t> out;
        for (size_t i = 0; i < results_.size(); ++i)
            if (rejected[i] || !results_[i].checks_passed) out.push_back(i);
        return out;
    }
    bool all_passed() const { return failures().empty(); }
    /// One line per member (name, p, dof, integral) and the full summaries of the failures.
    std::string summary() const {
        std::string s;
        std::vector<size_t> bad = failures();
        for (size_t i = 0; i < results_.size(); ++i) {
            bool failed = std::find(bad.begin(), bad.end(), i) != bad.end();
            s += failed ? "  FAIL " : "  ok   ";
            s += names_[i];
            s += detail::format(": p = %.4g, dof = %.0f, pdf integral = %.5f, failed samples %.0f\n", results_[i].p_value,
                                results_[i].dof, results_[i].pdf_integral, double(results_[i].failed_samples));
        }
        for (size_t i : bad) {
            s += "--- ";
            s += names_[i];
            s += "\n";
            s += results_[i].summary;
        }
        return s;
    }

  private:
    double alpha_;
    std::vector<std::string> names_;
    std::vector<Chi2Result> results_;
};

}  // namespace neumann::stat

namespace neumann {
// The helpers are used unqualified in tests that say `using namespace neumann`. Outside namespace
// neumann write neumann::stat::, not stat::, which is ambiguous with POSIX's struct ::stat there
// (clang rejects it, GCC does not).
using stat::Chi2Family;
using stat::Chi2GridOptions;
using stat::Chi2Options;
using stat::Chi2Result;
using stat::chi2_discrete;
using stat::chi2_from_counts;
using stat::chi2_interval;
using stat::chi2_sphere;
using stat::chi2_square;
using stat::holm_accepts_all;
using stat::holm_bonferroni;
using stat::integrate_sphere;
using stat::test_seed;
}  // namespace neumann
