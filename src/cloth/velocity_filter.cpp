#include "cloth/velocity_filter.h"
#include "cloth/parallel.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/error.h"

namespace tomato::cloth {

namespace {

// Rest spacing h: mean rest length of the structural springs (mesh edges); falls back to
// all springs with L > 0, then to 1 m.
Real meanRestSpacing(const std::vector<Spring>& springs) {
    for (bool structural_only : {true, false}) {
        Real sum = 0;
        std::size_t count = 0;
        for (const Spring& s : springs)
            if (s.rest > 0 && (!structural_only || s.kind == SpringKind::Structural)) sum += s.rest, ++count;
        if (count > 0) return sum / Real(count);
    }
    return 1;
}

}  // namespace

VelocityFilter::VelocityFilter(const ForceModel& forces, Real lambda) : forces_(forces), lambda_(lambda) {
    if (!(lambda > 0)) throw InputError("velocity filter lambda must be > 0, got " + std::to_string(lambda));
    const auto& springs = forces.springs();
    const Index n = forces.vertexCount();
    spacing_ = meanRestSpacing(springs);
    std::vector<Real> beta(springs.size()), norm(n, lambda);  // norm starts at beta(0) = lambda
    for (std::size_t s = 0; s < springs.size(); ++s) {
        beta[s] = lambda * std::exp(-lambda * std::abs(springs[s].rest / spacing_));  // eq. 4.17
        norm[springs[s].i] += beta[s];
        norm[springs[s].j] += beta[s];
    }
    const auto& m = forces.masses();
    for (std::size_t s = 0; s < springs.size(); ++s) {
        const Index i = springs[s].i, j = springs[s].j;
        if (forces.isPinned(i) || forces.isPinned(j)) continue;
        const Real c = beta[s] * std::min(m[i] / norm[i], m[j] / norm[j]);
        if (c > 0) exchanges_.push_back({i, j, c});
    }
    incident_offsets_.assign(n + 1, 0);
    for (const Exchange& e : exchanges_) ++incident_offsets_[e.i + 1], ++incident_offsets_[e.j + 1];
    for (Index i = 0; i < n; ++i) incident_offsets_[i + 1] += incident_offsets_[i];
    incident_.resize(incident_offsets_[n]);
    std::vector<Index> fill(incident_offsets_.begin(), incident_offsets_.end() - 1);
    for (Index e = 0; e < Index(exchanges_.size()); ++e) {
        incident_[fill[exchanges_[e].i]++] = 2 * e;
        incident_[fill[exchanges_[e].j]++] = 2 * e + 1;
    }
    scratch_.resize(n);
    // Largest eigenvalue of G = I - F (self-adjoint in the mass inner product) by power
    // iteration from a fixed random start; Rayleigh quotient in the M norm.
    if (springs.empty() || n == 0) return;
    std::mt19937 rng(7);
    std::uniform_real_distribution<Real> u(-1, 1);
    Vec3Array q(n), fq(n);
    for (Vec3& e : q) e = Vec3(u(rng), u(rng), u(rng));
    Real rho = 0;
    for (int it = 0; it < 200; ++it) {
        applyTo(q, fq);
        Real num = 0, den = 0;
        for (Index i = 0; i < n; ++i) {
            fq[i] = q[i] - fq[i];  // G q
            num += m[i] * q[i].dot(fq[i]);
            den += m[i] * q[i].squaredNorm();
        }
        if (!(den > 0)) break;
        const Real next = num / den;
        Real scale = 0;
        for (Index i = 0; i < n; ++i) scale = std::max(scale, fq[i].cwiseAbs().maxCoeff());
        if (!(scale > 0)) break;
        for (Index i = 0; i < n; ++i) q[i] = fq[i] / scale;
        const bool converged = it > 20 && std::abs(next - rho) <= 1e-4 * next;
        rho = next;
        if (converged) break;
    }
    if (rho > kMaxRemoval) {
        cap_scale_ = kMaxRemoval / rho;
        for (Exchange& e : exchanges_) e.c *= cap_scale_;
    }
}

void VelocityFilter::applyTo(const Vec3Array& v, Vec3Array& out) const {
    const Index n = forces_.vertexCount();
    const auto& inv_m = forces_.inverseMasses();
    // Same terms in the same order on both paths: bitwise equal for any thread count.
    if (omp_get_max_threads() == 1 || n < kParallelMinimum) {
        std::copy(v.begin(), v.end(), out.begin());
        // Consecutive exchanges share their first end: keep it in registers over the run
        // (the same additions in the same order as the gather below).
        Index run = -1;
        Vec3 acc = Vec3::Zero();
        for (const Exchange& e : exchanges_) {
            if (e.i != run) {
                if (run >= 0) out[run] = acc;
                run = e.i, acc = out[run];
            }
            const Vec3 p = e.c * (v[e.j] - v[e.i]);  // momentum exchanged
            acc += inv_m[e.i] * p;
            out[e.j] -= inv_m[e.j] * p;
        }
        if (run >= 0) out[run] = acc;
    } else {
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) {
            Vec3 vi = v[i];
            for (Index k = incident_offsets_[i]; k < incident_offsets_[i + 1]; ++k) {
                const Index code = incident_[k];
                const Exchange& e = exchanges_[code >> 1];
                const Vec3 p = e.c * (v[e.j] - v[e.i]);
                if (code & 1)
                    vi -= inv_m[e.j] * p;
                else
                    vi += inv_m[e.i] * p;
            }
            out[i] = vi;
        }
    }
}

void VelocityFilter::apply(Vec3Array& v) const {
    applyTo(v, scratch_);
    v.swap(scratch_);
}

}  // namespace tomato::cloth
