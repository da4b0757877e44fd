#pragma once
// Spring damping models of the mass-spring model (thesis 9.2) and their exact Jacobians.
//   Spring    (eq. 9.8):  f_i = d (v_j - v_i)                       per spring
//   Point     (eq. 9.9):  f_i = -d v_i                              per vertex (the thesis
//                          writes the magnitude; the force opposes the velocity)
//   Projected (eq. 9.10): f_i = d ((v_j - v_i) . u) u,  u = (x_j - x_i)/|x_j - x_i|
// The projected model damps only along the spring, so it leaves bending and swinging
// free; it depends on positions too, and its position Jacobian
//   d f_i/d x_j = (d/l) [ u w^T P + (u . w) P ],  w = v_j - v_i,  P = I - u u^T
// is not symmetric. The implicit integrators drop it (as Baraff-Witkin do) so their
// matrix stays symmetric; exact mode keeps it (tests check it by finite differences).
#include "cloth/cloth_settings.h"
#include "cloth/spring_force.h"

namespace tomato::cloth {

// Damping force on the first end i of a spring (Spring and Projected models; the Point
// model is per vertex, see ForceModel).
inline Vec3 dampingForce(DampingModel model, Real d, const Vec3& xi, const Vec3& xj, const Vec3& vi,
                         const Vec3& vj) {
    switch (model) {
        case DampingModel::Spring:
            return d * (vj - vi);
        case DampingModel::Projected: {
            const Vec3 r = xj - xi;
            const Real l = r.norm();
            if (l == 0) return Vec3::Zero();
            const Vec3 u = r / l;
            return (d * (vj - vi).dot(u)) * u;
        }
        default:
            return Vec3::Zero();
    }
}

// df_i/dv_j of a spring's damping (= -df_i/dv_i).
inline Mat3 dampingVelocityJacobian(DampingModel model, Real d, const Vec3& xi, const Vec3& xj) {
    switch (model) {
        case DampingModel::Spring:
            return d * Mat3::Identity();
        case DampingModel::Projected: {
            const Vec3 r = xj - xi;
            const Real l = r.norm();
            if (l == 0) return Mat3::Zero();
            const Vec3 u = r / l;
            return d * (u * u.transpose());
        }
        default:
            return Mat3::Zero();
    }
}

// df_i/dx_j of the projected damping (= -df_i/dx_i); zero for the other models.
inline Mat3 dampingPositionJacobian(DampingModel model, Real d, const Vec3& xi, const Vec3& xj,
                                    const Vec3& vi, const Vec3& vj) {
    if (model != DampingModel::Projected) return Mat3::Zero();
    const Vec3 r = xj - xi;
    const Real l = r.norm();
    if (l == 0) return Mat3::Zero();
    const Vec3 u = r / l, w = vj - vi;
    const Mat3 P = Mat3::Identity() - u * u.transpose();
    return (d / l) * (u * w.transpose() * P + u.dot(w) * P);
}

}  // namespace tomato::cloth
