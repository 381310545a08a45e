// Family-wise error control over several p-values: Bonferroni, Holm's step-down (Holm 1979), Sidak.
#pragma once
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace neumann::stat {

/// Holm-Bonferroni: returns, for each p-value, whether its null hypothesis is rejected at family
/// level alpha. Sort ascending; reject p_(k) while p_(k) <= alpha / (m - k); stop at the first accept.
inline std::vector<bool> holm_bonferroni(const std::vector<double>& p_values, double alpha) {
    const size_t m = p_values.size();
    std::vector<size_t> order(m);
    std::iota(order.begin(), order.end(), size_t(0));
    // NaN sorts first and counts as a rejection: a broken test must never look like a passing one.
    auto key = [&](size_t i) { return std::isnan(p_values[i]) ? -1.0 : p_values[i]; };
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return key(a) < key(b); });
    std::vector<bool> rejected(m, false);
    for (size_t k = 0; k < m; ++k) {
        double p = p_values[order[k]];
        if (std::isnan(p) || p <= alpha / double(m - k)) rejected[order[k]] = true;
        else break;
    }
    return rejected;
}

/// True when Holm rejects none of the hypotheses (equivalently: min p > alpha / m).
inline bool holm_accepts_all(const std::vector<double>& p_values, double alpha) {
    auto r = holm_bonferroni(p_values, alpha);
    return std::none_of(r.begin(), r.end(), [](bool b) { return b; });
}

/// Per-test level that keeps the family-wise error at alpha for m independent tests (Sidak).
inline double sidak_level(double alpha, int m) { return 1 - std::pow(1 - alpha, 1.0 / double(m)); }

}  // namespace neumann::stat
