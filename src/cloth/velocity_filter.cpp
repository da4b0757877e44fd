#include "cloth/velocity_filter.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "cloth/parallel.h"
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
            if (s.rest > 0 && (!structural_only || s.kind == SpringKind::Structural))
                sum += s.rest, ++count;
        if (count > 0) return sum / Real(count);
    }
    return 1;
}

}  // namespace

VelocityFilter::VelocityFilter(const ForceModel& forces, Real lambda, FilterNeighbours neighbours)
    : forces_(forces), lambda_(lambda), inv_m_(forces.inverseMasses()) {
    if (!(lambda > 0))
        throw InputError("velocity filter lambda must be > 0, got " + std::to_string(lambda));
    const auto& springs = forces.springs();
    const Index n = forces.vertexCount();
    spacing_ = meanRestSpacing(springs);
    std::vector<Real> beta(springs.size()), norm(n, lambda);  // norm starts at beta(0) = lambda
    const auto used = [&](std::size_t s) {
        return neighbours == FilterNeighbours::AllSprings ||
               springs[s].kind == SpringKind::Structural;
    };
    for (std::size_t s = 0; s < springs.size(); ++s) {
        if (!used(s)) continue;  // beta = 0: no weight, no exchange
        beta[s] = lambda * std::exp(-lambda * std::abs(springs[s].rest / spacing_));  // eq. 4.17
        norm[springs[s].i] += beta[s];
        norm[springs[s].j] += beta[s];
    }
    const auto& m = forces.masses();
    struct Exchange {
        Index i, j;
        Real c;
    };
    std::vector<Exchange> exchanges;
    for (std::size_t s = 0; s < springs.size(); ++s) {
        const Index i = springs[s].i, j = springs[s].j;
        if (forces.isPinned(i) || forces.isPinned(j)) continue;
        const Real c = beta[s] * std::min(m[i] / norm[i], m[j] / norm[j]);
        if (c > 0) exchanges.push_back({i, j, c});
    }
    // Orient i < j, sort by the first end (stable: spring order within a vertex).
    for (Exchange& e : exchanges)
        if (e.i > e.j) std::swap(e.i, e.j);
    std::stable_sort(exchanges.begin(), exchanges.end(),
                     [](const Exchange& a, const Exchange& b) { return a.i < b.i; });
    const Index ne = Index(exchanges.size());
    first_.resize(ne), second_.resize(ne), weight_.resize(ne);
    own_offsets_.assign(n + 1, 0);
    incident_offsets_.assign(n + 1, 0);
    for (Index e = 0; e < ne; ++e) {
        first_[e] = exchanges[e].i, second_[e] = exchanges[e].j, weight_[e] = exchanges[e].c;
        ++own_offsets_[first_[e] + 1];
        ++incident_offsets_[first_[e] + 1], ++incident_offsets_[second_[e] + 1];
    }
    for (Index i = 0; i < n; ++i) {
        own_offsets_[i + 1] += own_offsets_[i];
        incident_offsets_[i + 1] += incident_offsets_[i];
    }
    incident_.resize(incident_offsets_[n]);
    std::vector<Index> fill(incident_offsets_.begin(), incident_offsets_.end() - 1);
    for (Index e = 0; e < ne; ++e) {  // exchange order at every vertex
        incident_[fill[first_[e]]++] = 2 * e;
        incident_[fill[second_[e]]++] = 2 * e + 1;
    }
    dv_.assign(n, Vec3::Zero());
    scratch_.resize(n);
    // Largest eigenvalue of G = I - F (self-adjoint in the mass inner product) by power
    // iteration from a fixed random start; Rayleigh quotient in the M norm.
    if (springs.empty() || n == 0) {
        full_weight_ = weight_;
        return;
    }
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
        for (Real& c : weight_) c *= cap_scale_;
    }
    full_weight_ = weight_;
}

void VelocityFilter::setStrength(Real s) {
    s = std::clamp<Real>(s, 0, 1);
    if (s == strength_) return;
    strength_ = s;
    for (std::size_t e = 0; e < weight_.size(); ++e) weight_[e] = s * full_weight_[e];
}

bool VelocityFilter::sequential(Index n) {
    return omp_get_max_threads() == 1 || n < kParallelMinimum;
}

void VelocityFilter::applyTo(const Vec3Array& v, Vec3Array& out) const {
    const Index n = forces_.vertexCount();
    const Vec3* w = v.data();
    if (sequential(n)) {
        for (Index i = 0; i < n; ++i) out[i] = filteredInOrder(i, w, dv_.data());
    } else {
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) out[i] = filteredGather(i, w);
    }
}

void VelocityFilter::apply(Vec3Array& v) const {
    applyTo(v, scratch_);
    v.swap(scratch_);
}

}  // namespace tomato::cloth
