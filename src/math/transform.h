// Affine transforms as 4x4 matrices with their inverses (normals transform by the inverse transpose).
#pragma once
#include <optional>
#include "math/bounds.h"

namespace neumann {

struct Mat4 {
    float m[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    Mat4 operator*(const Mat4& b) const {
        Mat4 r;
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) {
                double s = 0;
                for (int k = 0; k < 4; ++k) s += double(m[i][k]) * b.m[k][j];
                r.m[i][j] = float(s);
            }
        return r;
    }
    Mat4 transposed() const {
        Mat4 r;
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) r.m[i][j] = m[j][i];
        return r;
    }
    /// Gauss-Jordan inverse in double precision; empty for singular matrices.
    std::optional<Mat4> inverse() const;
};

class Transform {
  public:
    Transform() = default;
    explicit Transform(const Mat4& m);  // computes the inverse; m must be invertible
    Transform(const Mat4& m, const Mat4& inv) : m_(m), inv_(inv) {}

    static Transform translate(const Vec3f& t);
    static Transform scale(const Vec3f& s);
    /// Rotation by angle_deg degrees about axis (right-handed, counter-clockwise looking down the axis).
    static Transform rotate(float angle_deg, const Vec3f& axis);
    /// The transform whose matrix has columns x, y, z and translation origin (local -> world).
    static Transform from_basis(const Vec3f& x, const Vec3f& y, const Vec3f& z, const Vec3f& origin);

    Transform operator*(const Transform& b) const { return {m_ * b.m_, b.inv_ * inv_}; }
    Transform inverse() const { return {inv_, m_}; }
    const Mat4& matrix() const { return m_; }

    Vec3f point(const Vec3f& p) const {
        const auto& a = m_.m;
        return {a[0][0] * p.x + a[0][1] * p.y + a[0][2] * p.z + a[0][3],
                a[1][0] * p.x + a[1][1] * p.y + a[1][2] * p.z + a[1][3],
                a[2][0] * p.x + a[2][1] * p.y + a[2][2] * p.z + a[2][3]};
    }
    Vec3f vector(const Vec3f& v) const {
        const auto& a = m_.m;
        return {a[0][0] * v.x + a[0][1] * v.y + a[0][2] * v.z,
                a[1][0] * v.x + a[1][1] * v.y + a[1][2] * v.z,
                a[2][0] * v.x + a[2][1] * v.y + a[2][2] * v.z};
    }
    /// Normals use the inverse transpose; the result is not renormalised.
    Vec3f normal(const Vec3f& n) const {
        const auto& a = inv_.m;
        return {a[0][0] * n.x + a[1][0] * n.y + a[2][0] * n.z,
                a[0][1] * n.x + a[1][1] * n.y + a[2][1] * n.z,
                a[0][2] * n.x + a[1][2] * n.y + a[2][2] * n.z};
    }
    /// True when the transform flips handedness (negative determinant of the 3x3 part).
    bool swaps_handedness() const;

  private:
    Mat4 m_, inv_;
};

}  // namespace neumann
