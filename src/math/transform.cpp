#include "math/transform.h"

namespace neumann {

std::optional<Mat4> Mat4::inverse() const {
    double a[4][8];
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            a[i][j] = m[i][j];
            a[i][j + 4] = i == j ? 1 : 0;
        }
    for (int c = 0; c < 4; ++c) {
        int pivot = c;
        for (int r = c + 1; r < 4; ++r)
            if (std::abs(a[r][c]) > std::abs(a[pivot][c])) pivot = r;
        if (std::abs(a[pivot][c]) < 1e-300 || !std::isfinite(a[pivot][c])) return std::nullopt;
        if (pivot != c)
            for (int j = 0; j < 8; ++j) std::swap(a[c][j], a[pivot][j]);
        double inv_p = 1.0 / a[c][c];
        for (int j = 0; j < 8; ++j) a[c][j] *= inv_p;
        for (int r = 0; r < 4; ++r) {
            if (r == c) continue;
            double f = a[r][c];
            for (int j = 0; j < 8; ++j) a[r][j] -= f * a[c][j];
        }
    }
    Mat4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) r.m[i][j] = float(a[i][j + 4]);
    return r;
}

Transform::Transform(const Mat4& m) : m_(m), inv_(m.inverse().value_or(Mat4{})) {}

Transform Transform::translate(const Vec3f& t) {
    Mat4 m, inv;
    m.m[0][3] = t.x; m.m[1][3] = t.y; m.m[2][3] = t.z;
    inv.m[0][3] = -t.x; inv.m[1][3] = -t.y; inv.m[2][3] = -t.z;
    return {m, inv};
}

Transform Transform::scale(const Vec3f& s) {
    Mat4 m, inv;
    m.m[0][0] = s.x; m.m[1][1] = s.y; m.m[2][2] = s.z;
    inv.m[0][0] = 1 / s.x; inv.m[1][1] = 1 / s.y; inv.m[2][2] = 1 / s.z;
    return {m, inv};
}

Transform Transform::rotate(float angle_deg, const Vec3f& axis) {
    Vec3f a = normalize(axis);
    float s = std::sin(radians(angle_deg)), c = std::cos(radians(angle_deg));
    Mat4 m;
    m.m[0][0] = a.x * a.x + (1 - a.x * a.x) * c;
    m.m[0][1] = a.x * a.y * (1 - c) - a.z * s;
    m.m[0][2] = a.x * a.z * (1 - c) + a.y * s;
    m.m[1][0] = a.x * a.y * (1 - c) + a.z * s;
    m.m[1][1] = a.y * a.y + (1 - a.y * a.y) * c;
    m.m[1][2] = a.y * a.z * (1 - c) - a.x * s;
    m.m[2][0] = a.x * a.z * (1 - c) - a.y * s;
    m.m[2][1] = a.y * a.z * (1 - c) + a.x * s;
    m.m[2][2] = a.z * a.z + (1 - a.z * a.z) * c;
    return {m, m.transposed()};
}

Transform Transform::from_basis(const Vec3f& x, const Vec3f& y, const Vec3f& z, const Vec3f& origin) {
    Mat4 m;
    for (int i = 0; i < 3; ++i) {
        m.m[i][0] = x[i]; m.m[i][1] = y[i]; m.m[i][2] = z[i]; m.m[i][3] = origin[i];
    }
    return Transform(m);
}

bool Transform::swaps_handedness() const {
    const auto& a = m_.m;
    float det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
    return det < 0;
}

}  // namespace neumann
