#pragma once
// Velocity filter for explicit integrators (thesis sec. 4.4.2, Algorithm 1, symmetric
// form): each vertex's velocity is blended with its spring-connected neighbours' with the
// exponential kernel beta(d) = lambda e^(-lambda |d|) (eq. 4.17), mimicking the low-pass
// filtering that an implicit solve performs.
//
// Symmetric, momentum-preserving form. Algorithm 1 for vertex i gives
//   v_i' = (lambda v_i + sum_j beta_ij (v_i + v_j)/2) / norm_i,  norm_i = lambda + sum_j beta_ij
//        = v_i + sum_j beta_ij / (2 norm_i) (v_j - v_i).
// We write it as a momentum exchange p_ij = c_ij (v_j - v_i) with the symmetric coefficient
//   c_ij = (beta_ij / 2) min(m_i / norm_i, m_j / norm_j),
// so sum_i m_i dv_i = 0 exactly (linear momentum is preserved) and, for equal masses and
// equal neighbour counts, it is Algorithm 1 itself. Every vertex keeps a convex
// combination (sum_j c_ij / m_i < 1/2), so the filter never amplifies a velocity.
// Pinned vertices neither give nor take momentum.
//
// The kernel is evaluated at the rest distance of each spring, once: cloth springs stretch
// by a few percent at most, and that saves an exp() per spring per step (the filter has to
// stay cheap next to the force pass it follows).
#include <vector>

#include "cloth/force_model.h"

namespace tomato::cloth {

class VelocityFilter {
public:
    VelocityFilter(const ForceModel& forces, Real lambda);
    Real lambda() const { return lambda_; }
    // Filters v in place (positions do not enter: the kernel uses rest distances).
    void apply(Vec3Array& v) const;

private:
    const ForceModel& forces_;
    Real lambda_;
    std::vector<Real> wi_, wj_;  // per spring: c_ij / m_i and c_ij / m_j
    mutable Vec3Array scratch_;
};

}  // namespace tomato::cloth
