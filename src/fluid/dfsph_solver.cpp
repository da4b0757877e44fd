
#include "fluid/dfsph_solver.h"

#include <algorithm>
#include <cmath>

namespace tomato::fluid {
namespace {
// Relative density below which a particle counts as deficient (see step()).
constexpr Real kDeficientDensity = 0.9;
}  // namespace

DfsphSolver::DfsphSolver(const FluidSettings& s) : s_(s), W_(s.radius) {}

Real DfsphSolver::particleMass(Real spacing) const {
    return s_.rest_density / latticeKernelSum(s_.radius, spacing, [&](Real r) { return W_.W(r); });
}

void DfsphSolver::setup(const WallSet& walls, Real spacing) {
    walls_ = WallField(&walls, s_.radius, spacing, particleMass(spacing), [&](Real r) { return W_.W(r); },
                       [&](Real r) { return W_.dW(r); });
}

void DfsphSolver::boundaryPsi(BoundarySamples& b, const spatial::NeighbourLists& nl) const {
    for (Index i = 0; i < b.size(); ++i) {
        Real sum = 0;
        for (Index k = nl.begin(i); k < nl.end(i); ++k) sum += W_.W((b.x[i] - b.x[nl.indices[k]]).norm());
        b.psi[i] = s_.rest_density / sum;
    }
}

void DfsphSolver::resize(Index n) {
    const std::size_t old = alpha_.size();
    alpha_.resize(n), alpha_div_.resize(n), error_.resize(n), boundary_grad_.resize(n), acc_.resize(n), kr_.resize(n);
    kappa_.resize(n), kappa_v_.resize(n), kappa_sum_.resize(n, 0), kappa_v_sum_.resize(n, 0);
    warm_.resize(n, 0), warm_v_.resize(n, 0);
    for (std::size_t i = old; i < std::size_t(n); ++i) warm_[i] = warm_v_[i] = 0;
}

void DfsphSolver::permute(const std::vector<Index>& order) {
    // Warm-start values follow their particles.
    auto apply = [&](std::vector<Real>& a) {
        std::vector<Real>& tmp = error_;
        for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = a[order[k]];
        std::swap(a, tmp);
    };
    apply(warm_);
    apply(warm_v_);
}

Real DfsphSolver::cflDt(const FluidParticles& p, Real cfl, const Vec3& gravity) const {
    // No sound speed: the solver removes compression instead of propagating it.
    const Real vmax = std::max(maxSpeed(p), std::sqrt(gravity.norm() * s_.radius) * 0.5);
    return cfl * s_.radius / (vmax + 1e-12);
}

void DfsphSolver::applyKr(const StepContext& c, Real dt) {
    FluidParticles& p = c.p;
    const Index n = p.size();
    const auto& off = c.nl.offsets;
    // Reads kappa / rho only, so velocities are updated in place.
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Real ki = kr_[i];
        Real dx = 0, dy = 0, dz = 0;
        for (Index e = off[i]; e < off[i + 1]; ++e) {
            const Real k = ki + kr_[pair_j_[e]];
            const Grad& g = pair_g_[e];
            dx += k * g.x, dy += k * g.y, dz += k * g.z;
        }
        // Boundary term as in Bender & Koschier 2015 with Akinci samples (kappa_i only;
        // mirroring it, 2 kappa_i, was measured to pump energy into tank edges).
        p.v[i] -= dt * (Vec3(dx, dy, dz) + ki * boundary_grad_[i]);
    }
}

Real DfsphSolver::densityRate(const StepContext& c, Index i) const {
    const FluidParticles& p = c.p;
    const Index n = p.size();
    const auto& nl = c.nl;
    const auto& off = nl.offsets;
    const auto& bs = c.boundary;
    const Vec3 vi = p.v[i];
    // D rho / Dt = sum m_j (v_i - v_j) . grad W_ij (+ boundary samples, walls).
    Real dx = 0, dy = 0, dz = 0;
    for (Index e = off[i]; e < off[i + 1]; ++e) {
        const Vec3& vj = p.v[pair_j_[e]];
        const Grad& g = pair_g_[e];
        dx += (vi.x() - vj.x()) * g.x, dy += (vi.y() - vj.y()) * g.y, dz += (vi.z() - vj.z()) * g.z;
    }
    // Samples: psi_b (v_i - v_b) . grad W; vi . boundary_grad_ holds the static
    // part, the samples' own velocities (moving membranes) add -psi v_b . grad W.
    Real drho = dx + dy + dz + vi.dot(boundary_grad_[i]);
    if (moving_samples_)
        for (Index e = nl.begin(i); e < nl.end(i); ++e) {
            const Index j = nl.indices[e];
            if (j < n) continue;
            const Index b = j - n;
            if (bs.v[b].squaredNorm() == 0) continue;
            const Vec3 r = p.x[i] - bs.x[b];
            drho -= bs.psi[b] * bs.v[b].dot(W_.grad(r, r.norm()));
        }
    return drho;
}

template <bool Density>
Real DfsphSolver::iterate(const StepContext& c) {
    FluidParticles& p = c.p;
    const Index n = p.size();
    const Real dt = c.dt, rho0 = s_.rest_density;
    std::vector<Real>& kappa = Density ? kappa_ : kappa_v_;
    std::vector<Real>& ksum = Density ? kappa_sum_ : kappa_v_sum_;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Real drho = densityRate(c, i);
        Real source;
        if constexpr (Density) {
            // Predicted density after this step; only compression is corrected.
            source = std::max<Real>(p.density[i] + dt * drho - rho0, 0);
            kappa[i] = source * alpha_[i] / (dt * dt);
        } else {
            source = std::max<Real>(drho, 0);
            kappa[i] = source * alpha_div_[i] / dt;
            source *= dt;  // density change over the step, comparable to the other solver
        }
        ksum[i] += kappa[i];
        kr_[i] = kappa[i] / p.density[i];
        error_[i] = source / rho0;
    }
    applyKr(c, dt);
    Real sum = 0, worst = 0;
    for (Index i = 0; i < n; ++i) sum += error_[i], worst = std::max(worst, error_[i]);
    worst_error_ = worst;
    return n ? sum / n : 0;
}

template <bool Density>
void DfsphSolver::warmStart(const StepContext& c) {
    // Bender & Koschier 2017 / SPlisHSPlasH: half of last step's total stiffness, but
    // (1) rescaled to this step's dt, since kappa ~ 1/dt^2 (density) or 1/dt
    // (divergence) while the stored values are dt-free, and (2) only for particles
    // that are compressed (or compressing) now. Applied to every particle, the warm
    // start pushed a particle that had just bounced off a wall a second time (a
    // geometric series doubling the impulse), which is what made splashes against the
    // tank's ceiling and corners run away at the dam break's impact.
    FluidParticles& p = c.p;
    const Index n = p.size();
    const Real dt = c.dt, rho0 = s_.rest_density;
    std::vector<Real>& kappa = Density ? kappa_ : kappa_v_;
    std::vector<Real>& ksum = Density ? kappa_sum_ : kappa_v_sum_;
    std::vector<Real>& stored = Density ? warm_ : warm_v_;
    const Real scale = Density ? 0.5 / (dt * dt) : 0.5 / dt;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        Real k = 0;
        if (stored[i] > 0) {
            const Real drho = densityRate(c, i);
            const bool compressing = Density ? p.density[i] + dt * drho > rho0 : drho > 0 && alpha_div_[i] > 0;
            if (compressing) k = scale * stored[i];
        }
        kappa[i] = k;
        ksum[i] = k;
        kr_[i] = k / p.density[i];
    }
    applyKr(c, dt);
}

StepResult DfsphSolver::step(const StepContext& c) {
    FluidParticles& p = c.p;
    const Index n = p.size();
    resize(n);
    const auto& nl = c.nl;
    const auto& off = nl.offsets;
    const auto& bs = c.boundary;
    const Real rho0 = s_.rest_density, dt = c.dt;

    // Density and the DFSPH factor alpha_i = rho_i / (|sum m grad W|^2 + sum |m grad W|^2)
    // (Bender & Koschier 2015, eq. 8); boundary gradients join the first sum.
    pair_j_.resize(nl.indices.size());
    pair_g_.resize(nl.indices.size());
    moving_samples_ = false;
    for (const Vec3& v : bs.v) moving_samples_ = moving_samples_ || v.squaredNorm() > 0;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Vec3 xi = p.x[i];
        Real rho = 0, sq = 0;
        Vec3 g = Vec3::Zero(), gb = Vec3::Zero();
        for (Index e = nl.begin(i); e < nl.end(i); ++e) {
            const Index j = nl.indices[e];
            pair_j_[e] = i;
            pair_g_[e] = Grad{0, 0, 0, 0};
            if (j < n) {
                const Vec3 r = xi - p.x[j];
                const Real rl = r.norm();
                Real w, dw;
                W_.WdW(rl, w, dw);
                rho += p.mass[j] * w;
                if (j == i) continue;
                const Vec3 gj = (rl > kCoincidentFraction * s_.radius ? p.mass[j] * dw / rl : 0) * r;
                // Float pair gradient; the sums below use it so that the solver's
                // linearisation and its updates see the same numbers. g_ji = -g_ij
                // exactly (r and its norm are negated exactly), so momentum is kept.
                pair_j_[e] = j;
                pair_g_[e] = Grad{float(gj.x()), float(gj.y()), float(gj.z()), float(p.mass[j] * w)};
                const Vec3 gf(pair_g_[e].x, pair_g_[e].y, pair_g_[e].z);
                g += gf;
                sq += gf.squaredNorm();
            } else {
                const Index b = j - n;
                const Vec3 r = xi - bs.x[b];
                const Real rl = r.norm();
                rho += bs.psi[b] * W_.W(rl);
                gb += bs.psi[b] * W_.grad(r, rl);
            }
        }
        walls_.add(xi, rho, gb);
        p.density[i] = rho;
        boundary_grad_[i] = gb;
        const Real denom = (g + gb).squaredNorm() + sq;
        // A particle with (almost) no neighbours cannot be compressed: no correction.
        alpha_[i] = denom > 1e-6 * rho0 * rho0 / std::pow(s_.radius, 2) ? rho / denom : 0;
        // Particle deficiency (as SPlisHSPlasH's DFSPH: no divergence solve for a
        // particle with under 20 of a full lattice's 26 neighbours). Walls here are
        // analytic, so the count is read from the density the particle sees, fluid and
        // walls: a lattice particle at a flat free surface (17 neighbours) has 0.85
        // rho0, one missing six of its twelve edge neighbours 0.90 rho0. Sparse
        // splash particles have a kappa field that is not smooth; solving their
        // divergence (and warm-starting it) kicked them to 10-200 m/s, the runaway
        // that stopped the dam break.
        alpha_div_[i] = rho >= kDeficientDensity * rho0 ? alpha_[i] : 0;
    }
    StepResult result;
    {
        Real sum = 0;
        for (Index i = 0; i < n; ++i) {
            const Real e = std::max<Real>(p.density[i] - rho0, 0) / rho0;
            result.max_density_error = std::max(result.max_density_error, e);
            sum += e;
        }
        result.mean_density_error = n ? sum / n : 0;
    }

    // Divergence-free solver, warm-started (warmStart).
    warmStart<false>(c);
    int iters = 0;
    bool converged = false;
    for (int it = 0; it < s_.max_iterations && !converged; ++it) {
        ++iters;
        converged = iterate<false>(c) <= s_.divergence_tolerance;
    }
    if (!converged) ++result.capped;

    // Non-pressure terms, from one state and in one pass over the cached pair data:
    // gravity, the viscosity of SPlisHSPlasH's "standard" model (momentum conserving)
    // and XSPH (Monaghan 1989; symmetric weights 2 m_j W_ij / (rho_i + rho_j), so
    // momentum is kept too), then v* = v + dt a + xsph dv. XSPH damps the
    // particle-scale noise the Jacobi solves leave (drift along tank edges); it acts
    // on v* before the constant-density solve: applied after it (until 2026-12-13) it
    // moved the particles off the solved positions.
    const Real nu = s_.viscosity / rho0, h2 = s_.radius * s_.radius, xsph = s_.xsph;
    if (nu > 0 || xsph > 0) {
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) {
            const Vec3 xi = p.x[i], vi = p.v[i];
            const Real rhoi = p.density[i];
            Vec3 a = Vec3::Zero(), dv = Vec3::Zero();
            for (Index e = off[i]; e < off[i + 1]; ++e) {
                const Index j = pair_j_[e];  // i itself (zero terms) for self and boundary
                const Grad& g = pair_g_[e];
                const Vec3 r = xi - p.x[j], vij = vi - p.v[j];
                const Real rhoj = p.density[j];
                a += (10 * nu / rhoj) * vij.dot(r) / (r.squaredNorm() + 0.01 * h2) * Vec3(g.x, g.y, g.z);
                dv -= (2 * g.w / (rhoi + rhoj)) * vij;
            }
            acc_[i] = dt * (a + c.gravity) + xsph * dv;
        }
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) p.v[i] += acc_[i];
    } else {
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) p.v[i] += dt * c.gravity;
    }

    // Constant-density solver, warm-started likewise.
    warmStart<true>(c);
    converged = false;
    for (int it = 0; it < s_.max_iterations && !converged; ++it) {
        ++iters;
        // Mean (Bender & Koschier 2017) and, if asked, the worst particle.
        converged = iterate<true>(c) <= s_.density_tolerance && it >= 1 &&
                    (s_.max_density_tolerance <= 0 || worst_error_ <= s_.max_density_tolerance);
    }
    if (!converged) ++result.capped;
    result.iterations = iters;

#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        p.pressure[i] = p.density[i] * (kappa_sum_[i] + kappa_v_sum_[i]);
        warm_[i] = kappa_sum_[i] * dt * dt, warm_v_[i] = kappa_v_sum_[i] * dt;  // dt-free
        p.x[i] += dt * p.v[i];
    }
    return result;
}

}  // namespace tomato::fluid
