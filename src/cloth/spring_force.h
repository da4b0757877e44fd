#pragma once
// Hooke spring force of the mass-spring model (thesis eq. 9.7) and its exact Jacobian.
// For the spring (i, j) with r = x_j - x_i, l = |r|, u = r / l:
//   f_i = k (l - L) u = k (1 - L/l) r,   f_j = -f_i
//   df_i/dx_j = k [ u u^T + (1 - L/l) (I - u u^T) ] = -df_i/dx_i
// Zero rest length (L = 0) is an ordinary linear spring, f_i = k r, Jacobian k I, defined
// even at l = 0. A spring with L > 0 whose two ends coincide (l below 1e-12 L) has no
// direction: it exerts no force and contributes a zero Jacobian, so a collapsed spring
// never produces NaN.
// The "definite" Jacobian clamps the transverse factor (1 - L/l) at 0 for compressed
// springs (Choi-Ko's buckling fix): the axial stiffness k u u^T stays exact and the
// implicit system matrix stays symmetric positive definite.
#include <algorithm>
#include <cmath>

#include "core/types.h"

namespace tomato::cloth {

inline bool springHasDirection(Real l, Real rest) { return rest == 0 || l > 1e-12 * rest; }

// Force on the first end i.
inline Vec3 springForce(const Vec3& xi, const Vec3& xj, Real k, Real rest) {
    const Vec3 r = xj - xi;
    if (rest == 0) return k * r;
    const Real l = r.norm();
    if (!springHasDirection(l, rest)) return Vec3::Zero();
    return (k * (1 - rest / l)) * r;
}

inline Real springEnergy(const Vec3& xi, const Vec3& xj, Real k, Real rest) {
    const Real e = (xj - xi).norm() - rest;
    return 0.5 * k * e * e;
}

// df_i/dx_j (= df_j/dx_i = -df_i/dx_i = -df_j/dx_j).
inline Mat3 springJacobian(const Vec3& xi, const Vec3& xj, Real k, Real rest, bool definite) {
    const Vec3 r = xj - xi;
    if (rest == 0) return k * Mat3::Identity();
    const Real l = r.norm();
    if (!springHasDirection(l, rest)) return Mat3::Zero();
    const Vec3 u = r / l;
    Real a = 1 - rest / l;
    if (definite) a = std::max<Real>(a, 0);
    const Mat3 uu = u * u.transpose();
    return k * (uu + a * (Mat3::Identity() - uu));
}

}  // namespace tomato::cloth
