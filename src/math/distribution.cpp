// Construction and sampling of the tabulated distributions in distribution.h (CDF inversion after
// pbrt-v3 13.3.1 and 13.6.7; alias tables after Vose 1991).
#include "math/distribution.h"
#include <algorithm>

namespace neumann {

namespace {
float clean_weight(float w) { return (std::isfinite(w) && w > 0) ? w : 0.0f; }
// NaN maps to 0 so a bad random number can never index out of range.
float clamp_unit(float u) { return u > 0 ? std::min(u, one_minus_epsilon) : 0.0f; }
}  // namespace

// ---------------------------------------------------------------------------------------------
// Distribution1D

Distribution1D::Distribution1D(std::span<const float> weights) : func_(weights.size()), cdf_(weights.size() + 1) {
    const size_t n = weights.size();
    if (n == 0) { cdf_.clear(); return; }
    // The running sum is kept in double so a long tail of small cells is not rounded away.
    double sum = 0;
    std::vector<double> running(n + 1, 0.0);
    for (size_t i = 0; i < n; ++i) {
        func_[i] = clean_weight(weights[i]);
        sum += double(func_[i]);
        running[i + 1] = sum;
    }
    is_zero_ = !(sum > 0) || !std::isfinite(sum);
    if (is_zero_) {
        integral_ = 0;
        for (size_t i = 0; i <= n; ++i) cdf_[i] = float(double(i) / double(n));
    } else {
        integral_ = float(sum / double(n));
        // Rounding monotone doubles keeps the CDF monotone, and an empty cell keeps zero width.
        for (size_t i = 0; i <= n; ++i) cdf_[i] = float(running[i] / sum);
    }
    cdf_[0] = 0;
    cdf_[n] = 1;
    if (n >= 32) {
        const size_t m = n / k_cells_per_guide_bucket;
        guide_.resize(m + 1);
        for (size_t j = 0; j <= m; ++j)
            guide_[j] = uint32_t(std::upper_bound(cdf_.begin(), cdf_.end(), float(double(j) / double(m))) - cdf_.begin());
    }
}

size_t Distribution1D::find_interval(float u) const {
    // Last i with cdf_[i] <= u: among equal CDF entries (empty cells) it lands on the one that
    // starts a cell of positive width, because u < cdf_[n] = 1.
    const size_t n = func_.size();
    if (guide_.empty()) {
        auto it = std::upper_bound(cdf_.begin(), cdf_.end(), u);
        size_t i = size_t(it - cdf_.begin());
        i = i == 0 ? 0 : i - 1;
        return std::min(i, n - 1);
    }
    // The first index above u lies in (lo, hi] once cdf_[lo] <= u < cdf_[hi]; the guide gives both
    // bounds for u's bucket, and the two loops undo any rounding of u * n or of j / n.
    const size_t m = guide_.size() - 1;
    const size_t j = std::min(size_t(u * float(m)), m - 1);
    size_t lo = guide_[j] - 1, hi = guide_[j + 1];
    while (lo > 0 && cdf_[lo] > u) --lo;
    while (hi < n && cdf_[hi] <= u) ++hi;
    const size_t first_above = size_t(std::upper_bound(cdf_.begin() + std::ptrdiff_t(lo) + 1, cdf_.begin() + std::ptrdiff_t(hi), u) - cdf_.begin());
    return std::min(first_above - 1, n - 1);
}

int Distribution1D::cell(float x) const {
    const int n = int(func_.size());
    if (!(x > 0)) return 0;
    return std::min(int(x * float(n)), n - 1);
}

float Distribution1D::sample_continuous(float u, float* pdf, int* offset) const {
    if (func_.empty()) {
        if (pdf) *pdf = 0;
        if (offset) *offset = 0;
        return 0;
    }
    u = clamp_unit(u);
    const size_t i = find_interval(u);
    const float c0 = cdf_[i], c1 = cdf_[i + 1];
    float du = c1 > c0 ? (u - c0) / (c1 - c0) : 0.0f;
    du = clamp_unit(du);
    float x = std::min((float(i) + du) / float(func_.size()), one_minus_epsilon);
    // (i + du) / n can round across the cell border; nudge x back so pdf(x) names the same cell.
    while (cell(x) > int(i)) x = next_float_down(x);
    while (cell(x) < int(i)) x = next_float_up(x);
    if (pdf) *pdf = cell_pdf(i);
    if (offset) *offset = int(i);
    return x;
}

int Distribution1D::sample_discrete(float u, float* pmf, float* u_remapped) const {
    if (func_.empty()) {
        if (pmf) *pmf = 0;
        if (u_remapped) *u_remapped = 0;
        return -1;
    }
    u = clamp_unit(u);
    const size_t i = find_interval(u);
    if (pmf) *pmf = cell_pmf(i);
    if (u_remapped) {
        const float c0 = cdf_[i], c1 = cdf_[i + 1];
        *u_remapped = clamp_unit(c1 > c0 ? (u - c0) / (c1 - c0) : 0.0f);
    }
    return int(i);
}

float Distribution1D::pdf(float x) const {
    if (func_.empty() || !(x >= 0 && x < 1)) return 0;
    return cell_pdf(size_t(cell(x)));
}

float Distribution1D::pmf(int i) const {
    if (i < 0 || size_t(i) >= func_.size()) return 0;
    return cell_pmf(size_t(i));
}

// ---------------------------------------------------------------------------------------------
// Distribution2D

Distribution2D::Distribution2D(std::span<const float> weights, int nu, int nv) {
    if (nu <= 0 || nv <= 0 || weights.size() < size_t(nu) * size_t(nv)) return;
    conditional_.reserve(size_t(nv));
    std::vector<float> row_integrals(static_cast<size_t>(nv));
    for (int v = 0; v < nv; ++v) {
        conditional_.emplace_back(weights.subspan(size_t(v) * size_t(nu), size_t(nu)));
        row_integrals[size_t(v)] = conditional_.back().integral();
    }
    marginal_ = Distribution1D(row_integrals);
}

Distribution2DSample Distribution2D::sample(Vec2f u) const {
    if (conditional_.empty()) return {};
    float pdf_v = 0, pdf_u = 0;
    int row = 0;
    const float v = marginal_.sample_continuous(u.y, &pdf_v, &row);
    const float x = conditional_[size_t(row)].sample_continuous(u.x, &pdf_u);
    return {Vec2f(x, v), pdf_u * pdf_v};
}

float Distribution2D::pdf(Vec2f p) const {
    if (conditional_.empty() || !(p.x >= 0 && p.x < 1 && p.y >= 0 && p.y < 1)) return 0;
    const int row = marginal_.cell(p.y);
    // Same factors in the same order as sample(), so the two agree bit for bit.
    return conditional_[size_t(row)].pdf(p.x) * marginal_.pdf(p.y);
}

// ---------------------------------------------------------------------------------------------
// AliasTable

AliasTable::AliasTable(std::span<const float> weights) : bins_(weights.size()), pmf_(weights.size()) {
    const size_t n = weights.size();
    if (n == 0) return;
    double sum = 0;
    for (float w : weights) sum += double(clean_weight(w));
    is_zero_ = !(sum > 0) || !std::isfinite(sum);
    if (is_zero_) {
        for (size_t i = 0; i < n; ++i) {
            pmf_[i] = float(1.0 / double(n));
            bins_[i] = {1.0f, uint32_t(i)};
        }
        return;
    }
    // Vose: every bin holds 1/n of the mass; "small" entries (scaled p < 1) are topped up from one
    // "large" entry, which then re-enters the lists with what it has left.
    std::vector<double> scaled(n);
    std::vector<uint32_t> small, large;
    size_t heaviest = 0;
    for (size_t i = 0; i < n; ++i) {
        const double p = double(clean_weight(weights[i])) / sum;
        pmf_[i] = float(p);
        scaled[i] = p * double(n);
        if (p > double(pmf_[heaviest])) heaviest = i;
        (scaled[i] < 1 ? small : large).push_back(uint32_t(i));
    }
    while (!small.empty() && !large.empty()) {
        const uint32_t s = small.back(); small.pop_back();
        const uint32_t l = large.back(); large.pop_back();
        bins_[s] = {float(scaled[s]), l};
        scaled[l] -= 1 - scaled[s];
        (scaled[l] < 1 ? small : large).push_back(l);
    }
    // Whatever is left is 1 up to rounding; a zero-weight entry must still never be returned.
    for (uint32_t i : large) bins_[i] = {1.0f, i};
    for (uint32_t i : small) {
        if (pmf_[i] > 0) bins_[i] = {1.0f, i};
        else bins_[i] = {0.0f, uint32_t(heaviest)};
    }
}

int AliasTable::sample(float u, float* pmf, float* u_remapped) const {
    const size_t n = bins_.size();
    if (n == 0) {
        if (pmf) *pmf = 0;
        if (u_remapped) *u_remapped = 0;
        return -1;
    }
    // In double, u * n is exact, so the position inside the bin keeps all of u's bits.
    const double scaled = double(clamp_unit(u)) * double(n);
    const size_t bin = std::min(size_t(scaled), n - 1);
    const double up = std::min(scaled - double(bin), 1.0);
    const Bin& b = bins_[bin];
    const bool keep = up < double(b.q);
    const uint32_t index = keep ? uint32_t(bin) : b.alias;
    if (pmf) *pmf = pmf_[index];
    if (u_remapped) {
        const double q = double(b.q);
        const double r = keep ? up / q : (q < 1 ? (up - q) / (1 - q) : 0.0);
        *u_remapped = clamp_unit(float(r));
    }
    return int(index);
}

}  // namespace neumann
