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

// Which springs' ends exchange. The thesis filters over all spring-connected neighbours
// (Algorithm 1); Structural keeps only the stretch springs (mesh edges): a third of the
// exchanges on a grid (an option, measured in docs/cloth.md; not the thesis's filter).
enum class FilterNeighbours { AllSprings, Structural };

class VelocityFilter {
  public:
    static constexpr Real kMaxRemoval = 0.98;

    VelocityFilter(const ForceModel& forces, Real lambda,
                   FilterNeighbours neighbours = FilterNeighbours::AllSprings);
    Real lambda() const { return lambda_; }
    Real restSpacing() const { return spacing_; }  // h, m: the unit of d in the kernel
    Real capScale() const { return cap_scale_; }   // 1 unless the sign cap engaged
    // Fraction s in [0, 1] of every exchange that apply() and the fused passes perform:
    // the filter becomes I - s G (G as above). 1 (the default) is Algorithm 1; the
    // dt-consistent form (filter_schedule.h) sets the least s that its step needs.
    void setStrength(Real s);
    Real strength() const { return strength_; }
    // Filters v in place (positions do not enter: the kernel uses rest distances).
    void apply(Vec3Array& v) const;
    // True when filteredInOrder may be used by a loop over the vertices (one thread).
    static bool sequential(Index n);

    // The pass fused into an integrator's update loop. w: the unfiltered velocities,
    // complete for every vertex before the loop starts (Algorithm 1 filters v + h a).
    //
    // Exchanges are oriented i < j and sorted by i. Vertex i's momentum received is
    // the sum, in exchange order, of +p_e over its exchanges as first end and -p_e as
    // second end, p_e = c_e (w_j - w_i): every exchange gives and takes the same p_e, so
    // sum_i m_i dv_i = 0 up to the rounding of the per-vertex sums.
    //
    // filteredInOrder(i, w, dv): one thread visits i = 0, 1, .. n-1 in order. Each
    // exchange is evaluated once, when its first end is visited; its second end (j > i,
    // not visited yet) gets -p_e in dv[j]. dv must be zero before the sweep and is zero
    // again after it (each entry is consumed when its vertex is visited).
    // filteredGather(i, w): any order, any thread: the same terms in the same order
    // (the exchanges with i as second end come first in exchange order, then its own),
    // so both give the same bits.
    Vec3 filteredInOrder(Index i, const Vec3* w, Vec3* dv) const {
        const Vec3 wi = w[i];
        Vec3 acc = dv[i];
        dv[i] = Vec3::Zero();
        const Index end = own_offsets_[i + 1];
        for (Index e = own_offsets_[i]; e < end; ++e) {
            const Index j = second_[e];
            const Vec3 p = weight_[e] * (w[j] - wi);
            acc += p;
            dv[j] -= p;
        }
        return wi + inv_m_[i] * acc;
    }
    Vec3 filteredGather(Index i, const Vec3* w) const {
        Vec3 acc = Vec3::Zero();
        for (Index k = incident_offsets_[i]; k < incident_offsets_[i + 1]; ++k) {
            const Index code = incident_[k];
            const Index e = code >> 1;
            const Vec3 p = weight_[e] * (w[second_[e]] - w[first_[e]]);
            if (code & 1)
                acc -= p;
            else
                acc += p;
        }
        return w[i] + inv_m_[i] * acc;
    }
    Index exchangeCount() const { return Index(weight_.size()); }

  private:
    void applyTo(const Vec3Array& v, Vec3Array& out) const;

    const ForceModel& forces_;
    Real lambda_;
    Real spacing_ = 1, cap_scale_ = 1, strength_ = 1;
    // Exchanges (structure of arrays, sorted by first end): ends and c_e. own_offsets_:
    // vertex -> its exchanges as first end. incident_: vertex -> codes 2e + (is second end).
    std::vector<Index> first_, second_, own_offsets_, incident_offsets_, incident_;
    std::vector<Real> weight_;       // c_e times strength_
    std::vector<Real> full_weight_;  // c_e (after the sign cap)
    const std::vector<Real>& inv_m_;
    mutable Vec3Array scratch_;
    mutable Vec3Array dv_;  // filteredInOrder's workspace for apply()
};

}  // namespace tomato::cloth
