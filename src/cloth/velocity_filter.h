#pragma once
// Velocity filter for explicit integrators (thesis sec. 4.4.2, Algorithm 1): each vertex's
// velocity is blended with its spring-connected neighbours' with the exponential kernel
// beta(d) = lambda e^(-lambda |d|) (eq. 4.17), mimicking the low-pass filtering that an
// implicit solve performs.
//
// Units of d. The distance enters the kernel in units of the cloth's rest spacing h (the
// mean rest length of its structural springs, i.e. of the mesh edges): d_ij = L_ij / h.
// In metres, d ~ 1/N on an N x N sheet, e^(-lambda d) ~ 1 for every neighbour and lambda
// cancels in the normalised weights (it controlled nothing, gain 1.15x). In spacing
// units the kernel is resolution independent and lambda sets how fast the weight decays
// from the vertex itself (beta(0) = lambda) over the structural (d = 1), shear (sqrt 2)
// and bend (2) neighbours, as fig. 4.2 draws it.
//
// Weights. The thesis's filtered velocity is the kernel-weighted average
//   v_i' = (lambda v_i + sum_j beta_ij v_j) / norm_i,  norm_i = lambda + sum_j beta_ij
//        = v_i + sum_j (beta_ij / norm_i) (v_j - v_i),
// which is not symmetric where norms or masses differ (borders, irregular meshes). The
// thesis repairs that with (v_i + v_j)/2, which also halves every neighbour's share (the
// vertex keeps at least half of its own velocity); that halved form can no longer
// reach the gains the thesis reports (lambda = 1 doubles dt, k0 / 4: sec. 4.4.3) and gave
// us 1.15x. We repair the asymmetry without halving: a momentum exchange
//   p_ij = c_ij (v_j - v_i),  c_ij = beta_ij min(m_i / norm_i, m_j / norm_j),
// so sum_i m_i dv_i = 0 exactly (linear momentum is preserved) and, for equal masses and
// norms (the inside of a regular sheet), it is the thesis's weighted average itself.
// Pinned vertices neither give nor take momentum.
//
// Excessive filtering (the thesis warns about lambda < 1): with the full weights the
// filter I - G (G = M^-1 L, L the weighted graph Laplacian) could reverse the sign of the
// roughest velocity modes (an eigenvalue of G above 1), and a reversed mode grows under
// symplectic Euler at any dt. The constructor estimates G's largest eigenvalue by power
// iteration and, where it exceeds kMaxRemoval, scales all c_ij down to it: every mode keeps
// a factor >= 1 - kMaxRemoval >= 0. At lambda >= 1 on grids the cap is inactive.
//
// The kernel is evaluated at rest distances, once (cloth springs stretch by a few percent
// at most; it saves an exp() per spring per step, keeping the filter cheap next to the
// force pass it follows).
#include <vector>

#include "cloth/force_model.h"

namespace tomato::cloth {

class VelocityFilter {
public:
    static constexpr Real kMaxRemoval = 0.98;

    VelocityFilter(const ForceModel& forces, Real lambda);
    Real lambda() const { return lambda_; }
    Real restSpacing() const { return spacing_; }  // h, m: the unit of d in the kernel
    Real capScale() const { return cap_scale_; }    // 1 unless the sign cap engaged
    // Filters v in place (positions do not enter: the kernel uses rest distances).
    void apply(Vec3Array& v) const;

private:
    void applyTo(const Vec3Array& v, Vec3Array& out) const;

    const ForceModel& forces_;
    Real lambda_;
    Real spacing_ = 1, cap_scale_ = 1;
    // Per spring with a non-zero exchange, in spring order: the ends and c_ij (16 bytes:
    // the pass streams this array, so it is kept small); dv_i = c_ij m_i^-1 (v_j - v_i).
    struct Exchange {
        Index i, j;
        Real c;
    };
    std::vector<Exchange> exchanges_;
    std::vector<Index> incident_offsets_, incident_;  // vertex -> exchange entries (2e + is_j)
    mutable Vec3Array scratch_;
};

}  // namespace tomato::cloth
