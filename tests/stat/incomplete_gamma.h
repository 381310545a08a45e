// Regularized incomplete gamma functions P(a, x) and Q(a, x), for chi-square p-values.
// Series expansion below x = a + 1, Lentz's continued fraction above (Numerical Recipes, 3rd ed., 6.2).
#pragma once
#include <cmath>
#include <limits>

namespace neumann::stat {

namespace detail {
// P(a, x) by its power series; converges quickly for x < a + 1.
inline double gamma_p_series(double a, double x) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 100000; ++n) {
        term *= x / (a + n);
        sum += term;
        if (std::abs(term) < std::abs(sum) * 1e-16) break;
    }
    return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}
// Q(a, x) by its continued fraction (modified Lentz); converges quickly for x > a + 1.
inline double gamma_q_fraction(double a, double x) {
    constexpr double tiny = 1e-300;
    double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
    for (int i = 1; i < 100000; ++i) {
        double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1 / d;
        double delta = d * c;
        h *= delta;
        if (std::abs(delta - 1) < 1e-16) break;
    }
    return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}
}  // namespace detail

/// Regularized lower incomplete gamma P(a, x) = gamma(a, x) / Gamma(a), a > 0, x >= 0.
inline double regularized_gamma_p(double a, double x) {
    if (!(a > 0) || std::isnan(x)) return std::numeric_limits<double>::quiet_NaN();
    if (x <= 0) return 0;
    if (std::isinf(x)) return 1;
    return x < a + 1 ? detail::gamma_p_series(a, x) : 1 - detail::gamma_q_fraction(a, x);
}

/// Regularized upper incomplete gamma Q(a, x) = 1 - P(a, x), computed without cancellation.
inline double regularized_gamma_q(double a, double x) {
    if (!(a > 0) || std::isnan(x)) return std::numeric_limits<double>::quiet_NaN();
    if (x <= 0) return 1;
    if (std::isinf(x)) return 0;
    return x < a + 1 ? 1 - detail::gamma_p_series(a, x) : detail::gamma_q_fraction(a, x);
}

/// Upper tail probability of the chi-square distribution with dof degrees of freedom.
inline double chi2_survival(double chi2, double dof) { return regularized_gamma_q(dof / 2, chi2 / 2); }

}  // namespace neumann::stat
