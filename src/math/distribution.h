// Tabulated distributions for importance sampling: piecewise-constant 1-D and 2-D densities on the
// unit interval/square sampled by CDF inversion (pbrt-v3 13.3.1, 13.6.7), and Walker's alias method
// in Vose's O(n) construction (Vose 1991) for discrete choices in O(1).
#pragma once
#include <cstdint>
#include <span>
#include <vector>
#include "math/vec.h"

namespace neumann {

/// Piecewise-constant density over [0, 1) with n equal cells, proportional to the given weights.
/// Negative or non-finite weights are read as 0. When every weight is 0 the distribution samples
/// uniformly (is_zero() says so) so that callers never divide by a zero integral.
class Distribution1D {
  public:
    Distribution1D() = default;
    explicit Distribution1D(std::span<const float> weights);

    size_t size() const { return func_.size(); }
    bool empty() const { return func_.empty(); }
    /// True when all weights were zero; sampling and densities are then uniform.
    bool is_zero() const { return is_zero_; }
    /// Integral of the piecewise-constant function over [0, 1): sum(weights) / n (0 when is_zero()).
    float integral() const { return integral_; }
    float weight(int i) const { return func_[size_t(i)]; }

    /// Continuous sample x in [0, 1) by inverting the CDF. Writes the density at x (with respect to
    /// dx) and the index of the cell holding x; the density equals pdf(x) bit for bit.
    float sample_continuous(float u, float* pdf = nullptr, int* offset = nullptr) const;
    /// Discrete sample of a cell index with probability pmf(i); u_remapped is u re-stretched to
    /// [0, 1) inside the chosen cell's CDF interval, so it can feed a further decision.
    int sample_discrete(float u, float* pmf = nullptr, float* u_remapped = nullptr) const;

    /// Density at x in [0, 1) with respect to dx (0 outside [0, 1)).
    float pdf(float x) const;
    /// Probability of choosing cell i in sample_discrete (0 outside the range).
    float pmf(int i) const;
    /// Cell index holding x, clamped to [0, n-1].
    int cell(float x) const;

    /// Cells per bucket of the guide table that starts the CDF search (for n >= 32): coarser than
    /// one bucket per cell so that the guides of many distributions (an environment map's rows)
    /// stay in cache, while the search within a bucket reads one or two cache lines of the CDF.
    static constexpr size_t k_cells_per_guide_bucket = 16;

  private:
    // Density of cell i; the one formula used by sampling and by the queries, so they agree exactly.
    float cell_pdf(size_t i) const { return is_zero_ ? 1.0f : func_[i] / integral_; }
    float cell_pmf(size_t i) const { return is_zero_ ? 1.0f / float(func_.size()) : func_[i] / (integral_ * float(func_.size())); }
    // Index i with cdf_[i] <= u < cdf_[i + 1]; skips empty cells.
    size_t find_interval(float u) const;

    std::vector<float> func_;  // n clamped weights
    std::vector<float> cdf_;   // n + 1 entries, cdf_[0] = 0, cdf_[n] = 1
    // Guide table (Chen and Asau 1974): guide_[j] is the first CDF index above j / m, for the m
    // buckets of u above. Empty for small n, where the plain search is as fast.
    std::vector<uint32_t> guide_;
    float integral_ = 0;
    bool is_zero_ = true;
};

/// One sample of a 2-D distribution: a point in [0, 1)^2 and its density with respect to du dv.
struct Distribution2DSample {
    Vec2f point;
    float pdf = 0;
};

/// Piecewise-constant density over [0, 1)^2 on an nu x nv grid, sampled as a marginal over v
/// (rows) and a conditional over u within the chosen row (pbrt-v3 13.6.7). Weights are row-major:
/// weights[v * nu + u], so an image with row 0 at the top maps v = 0 to the top row.
class Distribution2D {
  public:
    Distribution2D() = default;
    Distribution2D(std::span<const float> weights, int nu, int nv);

    bool empty() const { return conditional_.empty(); }
    int nu() const { return conditional_.empty() ? 0 : int(conditional_[0].size()); }
    int nv() const { return int(conditional_.size()); }
    /// Integral of the weights over the unit square: sum / (nu * nv).
    float integral() const { return marginal_.integral(); }
    bool is_zero() const { return marginal_.is_zero(); }

    /// Point in [0, 1)^2 with density proportional to the weights; pdf equals pdf(point).
    Distribution2DSample sample(Vec2f u) const;
    /// Density at p with respect to du dv (0 outside the unit square).
    float pdf(Vec2f p) const;

  private:
    std::vector<Distribution1D> conditional_;  // one per row v, over u
    Distribution1D marginal_;                  // over v, weights = row integrals
};

/// Walker's alias method (Vose's construction): O(1) discrete sampling whose probabilities equal
/// pmf(i) up to float rounding of the stored thresholds, with pmf(i) returned exactly by sample().
/// All-zero (or empty-sum) weights fall back to a uniform choice; is_zero() says so.
class AliasTable {
  public:
    struct Bin {
        float q = 1;        // probability of keeping this bin's own index once the bin is chosen
        uint32_t alias = 0; // index returned otherwise
    };

    AliasTable() = default;
    explicit AliasTable(std::span<const float> weights);

    size_t size() const { return bins_.size(); }
    bool empty() const { return bins_.empty(); }
    bool is_zero() const { return is_zero_; }
    /// Index in [0, n) (or -1 when empty) chosen with probability pmf(index); writes pmf(index) and
    /// u re-stretched to [0, 1) within the part of [0, 1) that led to the choice.
    int sample(float u, float* pmf = nullptr, float* u_remapped = nullptr) const;
    float pmf(int i) const { return (i < 0 || size_t(i) >= pmf_.size()) ? 0.0f : pmf_[size_t(i)]; }
    /// The table itself, so tests can recompute the exact probability of every index.
    std::span<const Bin> bins() const { return bins_; }

  private:
    std::vector<Bin> bins_;
    std::vector<float> pmf_;
    bool is_zero_ = true;
};

}  // namespace neumann
