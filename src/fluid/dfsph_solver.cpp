
#include "fluid/dfsph_solver.h"

#include <algorithm>
#include <cmath>

namespace tomato::fluid {
namespace {
// Relative density below which a particle counts as deficient (see step()).
constexpr Real kDeficientDensity = 0.9;
// Share of last step's (smoothed) stiffness the density solve starts from (warmStart).
constexpr Real kDensityWarmFactor = 0.7;
}  // namespace

DfsphSolver::DfsphSolver(const FluidSettings& s, const DfsphPairLoops& loops)
    : s_(s), W_(s.radius), loops_(loops) {
    static_assert(sizeof(Vec3) == 3 * sizeof(Real), "the pair loops read positions as xyz triples");
}

Real DfsphSolver::particleMass(Real spacing) const {
    return s_.rest_density / latticeKernelSum(s_.radius, spacing, [&](Real r) { return W_.W(r); });
}

void DfsphSolver::setup(const WallSet& walls, Real spacing) {
    walls_ = WallField(
        &walls, s_.radius, spacing, particleMass(spacing), [&](Real r) { return W_.W(r); },
        [&](Real r) { return W_.dW(r); });
}

void DfsphSolver::boundaryPsi(BoundarySamples& b, const spatial::NeighbourLists& nl) const {
    for (Index i = 0; i < b.size(); ++i) {
        Real sum = 0;
        for (Index k = nl.begin(i); k < nl.end(i); ++k)
            sum += W_.W((b.x[i] - b.x[nl.indices[k]]).norm());
        b.psi[i] = s_.rest_density / sum;
    }
}

void DfsphSolver::resize(Index n) {
    const std::size_t old = alpha_.size();
    alpha_.resize(n), alpha_div_.resize(n), error_.resize(n), boundary_grad_.resize(n),
        acc_.resize(n), kr_.resize(n);
    drho_.resize(n), warm_s_.resize(n), inv_rho_.resize(n), moving_rate_.resize(n);
    kappa_sum_.resize(n, 0), kappa_v_sum_.resize(n, 0);
    warm_.resize(n, 0);
    for (std::size_t i = old; i < std::size_t(n); ++i) warm_[i] = 0;
}

void DfsphSolver::permute(const std::vector<Index>& order) {
    // Warm-start values follow their particles.
    std::vector<Real>& tmp = error_;
    for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = warm_[order[k]];
    std::swap(warm_, tmp);
}

Real DfsphSolver::cflDt(const FluidParticles& p, Real cfl, const Vec3& gravity) const {
    // No sound speed: the solver removes compression instead of propagating it.
    const Real vmax = std::max(maxSpeed(p), std::sqrt(gravity.norm() * s_.radius) * 0.5);
    return cfl * s_.radius / (vmax + 1e-12);
}

void DfsphSolver::applyKr(const StepContext& c, Real dt) {
    FluidParticles& p = c.p;
    const Index n = p.size();
    const auto& nl = c.nl;
    // Reads kappa / rho only, so velocities are updated in place.
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Real ki = kr_[i];
        Vec3 d;
        loops_.kr(pair_.data(), nl.begin(i), nl.end(i), kr_.data(), ki, d.data());
        // Boundary term as in Bender & Koschier 2015 with Akinci samples (kappa_i only;
        // mirroring it, 2 kappa_i, was measured to pump energy into tank edges).
        p.v[i] -= dt * (d + ki * boundary_grad_[i]);
    }
}

Real DfsphSolver::movingSampleRate(const StepContext& c, Index i) const {
    const FluidParticles& p = c.p;
    const auto& bs = c.boundary;
    Real drho = 0;
    forEachSampleOf(c, i, [&](Index b) {
        if (bs.v[b].squaredNorm() == 0) return;
        const Vec3 r = p.x[i] - bs.x[b];
        drho -= bs.psi[b] * bs.v[b].dot(W_.grad(r, r.norm()));
    });
    return drho;
}

Real DfsphSolver::densityRate(const StepContext& c, Index i) const {
    const FluidParticles& p = c.p;
    const Vec3& vi = p.v[i];
    // D rho / Dt = sum m_j (v_i - v_j) . grad W_ij (+ boundary samples, walls).
    // Samples: psi_b (v_i - v_b) . grad W; vi . boundary_grad_ holds the static
    // part, the samples' own velocities (moving membranes) add -psi v_b . grad W.
    Real drho =
        loops_.rate(pair_.data(), c.nl.begin(i), c.nl.end(i), p.v.data()->data(), vi.data()) +
        vi.dot(boundary_grad_[i]);
    if (moving_samples_) drho += moving_rate_[i];  // fixed over the step's sweeps
    return drho;
}

template <bool Density>
Real DfsphSolver::iterate(const StepContext& c) {
    FluidParticles& p = c.p;
    const Index n = p.size();
    const Real dt = c.dt, rho0 = s_.rest_density;
    std::vector<Real>& ksum = Density ? kappa_sum_ : kappa_v_sum_;
    const Real scale = Density ? 1 / (dt * dt) : 1 / dt, irho0 = 1 / rho0;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Real drho = densityRate(c, i);
        Real source, kappa;
        if constexpr (Density) {
            // Predicted density after this step; only compression is corrected.
            source = std::max<Real>(p.density[i] + dt * drho - rho0, 0);
            kappa = source * alpha_[i] * scale;
        } else {
            // Deficient particles (alpha_div_ = 0) are left to the density solve, so
            // their rate is not this solve's residual either: counted, a few splash
            // particles hitting a wall would hold the mean over the tolerance, and the
            // solve would sweep to its cap with nothing left to correct.
            source = alpha_div_[i] > 0 ? std::max<Real>(drho, 0) : 0;
            kappa = source * alpha_div_[i] * scale;
            drho_[i] = drho;  // the last sweep's is the density warm start's test
            source *= dt;     // density change over the step, comparable to the other solver
        }
        ksum[i] += kappa;
        kr_[i] = float(kappa * inv_rho_[i]);
        error_[i] = source * irho0;
    }
    applyKr(c, dt);
    Real sum = 0, worst = 0;
    for (Index i = 0; i < n; ++i) sum += error_[i], worst = std::max(worst, error_[i]);
    worst_error_ = worst;
    return n ? sum / n : 0;
}

bool DfsphSolver::warmStart(const StepContext& c) {
    // Bender & Koschier 2017 / SPlisHSPlasH start from half of last step's stiffness,
    // rescaled to this step's dt. Here, for the density solve only:
    // (1) Only for particles that are compressed (or compressing) now. Applied to every
    // particle, the warm start pushes a particle that has just bounced off a wall a
    // second time (a geometric series doubling the impulse), which makes splashes
    // against the tank's ceiling and corners run away at the dam break's impact. The
    // test reads D rho_i / Dt from the divergence solve's last sweep (before its
    // update) plus gravity's part at the boundary: known before the non-pressure pass,
    // so that pass applies the warm start too.
    // (2) Last step's stiffness not rescaled by (dt_old / dt)^2, smoothed over the
    // neighbours (the density pass's Shepard average). Why: the Jacobi sweeps stop at
    // the tolerance, mostly after their minimum of two, so the share of the slowly
    // varying (hydrostatic) pressure the warm start does not carry is rebuilt every
    // step from a standing residual compression: carrying all of it lowers the measured
    // mean density error at the same sweeps (docs/fluid.md "Known limits").
    // kappa ~ p / rho^2 is a physical field, not a per-step correction: rescaled by
    // (dt_old / dt)^2 it grows whenever the CFL step shrinks, pushes harder, makes
    // particles faster and the step shorter still (factor 0.7 rescaled: the 1e5
    // collapse takes 190 steps instead of 92, worst particle 70 %). Unsmoothed, a large
    // factor makes water at rest ring (FluidAtRest): the sweeps' particle-scale,
    // alternating part of kappa is carried over and grows; the Shepard average removes
    // most of it. (3) The share is 0.7, not 0.85: at 0.85 water at rest never settles
    // (the tank of FluidAtRest rings at a mean speed of 0.03 m/s through 2 s, the
    // pressure at depth swinging 0.98-1.21 of rho g h from frame to frame); at 0.75 it
    // still rings at 0.013 m/s, at 0.7 it settles (0.008 m/s after 2 s, pressure
    // 1.01-1.12). The price: at tolerance 0.1 % the dam break's mean density error is
    // 0.032 % against 0.029 % at 0.85, and DFSPH's matched ratio to WCSPH is lower.
    // (4) The divergence solve starts from zero: its warm start (half of the
    // dt-rescaled stiffness) does not change CPU x sqrt(error) on the dam break (the
    // solve mostly stops after one sweep anyway), and without it the density pass needs
    // neither the start velocities' density rate nor a second Shepard sum, and the step
    // makes one pass over the pairs less: 6 % less per step.
    FluidParticles& p = c.p;
    const Index n = p.size();
    const Real dt = c.dt, rho0 = s_.rest_density;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        Real k = 0;
        if (warm_s_[i] > 0 &&
            p.density[i] + dt * (drho_[i] + dt * c.gravity.dot(boundary_grad_[i])) > rho0)
            k = kDensityWarmFactor * warm_s_[i];
        kappa_sum_[i] = k;
        kr_[i] = float(k * inv_rho_[i]);
    }
    // Nothing to apply (e.g. the first step, a fluid at rest): no pass.
    bool any = false;
    for (Index i = 0; i < n && !any; ++i) any = kr_[i] != 0;
    return any;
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
    pair_.resize(nl.indices.size());
    pair_w_.resize(nl.indices.size());
    moving_samples_ = false;
    for (const Vec3& v : bs.v) moving_samples_ = moving_samples_ || v.squaredNorm() > 0;
    const SplineConstants sc = splineConstants(W_);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Vec3 xi = p.x[i];
        // Kernels, pair records, density, alpha's sums and the warm start's Shepard
        // sum over the fluid neighbours (dfsph_pair_loops.h). Self needs no case of its
        // own: r = 0 gives W(0) and a zero gradient.
        const DensitySums f =
            loops_.density(i, n, nl.indices.data(), nl.begin(i), nl.end(i), p.x.data()->data(),
                           p.mass.data(), warm_.data(), sc, pair_.data(), pair_w_.data());
        Real rho = f.rho, rhob = 0;
        Vec3 gb = Vec3::Zero();
        if (f.boundary || c.samples)  // boundary samples: their density and gradient here
            forEachSampleOf(c, i, [&](Index b) {
                const Vec3 r = xi - bs.x[b];
                const Real rl = r.norm();
                rhob += bs.psi[b] * W_.W(rl);
                gb += bs.psi[b] * W_.grad(r, rl);
            });
        const Vec3 g(f.gx, f.gy, f.gz);
        const Real sw = f.sw, sq = f.sq;
        // Warm-start value smoothed over the fluid neighbours (Shepard, weights m_j W_ij;
        // rho holds their sum here, W(0) m_i > 0 at least): see warmStart().
        warm_s_[i] = sw / rho;
        rho += rhob;
        walls_.add(xi, rho, gb);
        p.density[i] = rho;
        inv_rho_[i] = 1 / rho;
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
        // The moving samples' part of D rho_i / Dt depends on x(t) and the samples'
        // velocities only: once per step, not once per sweep.
        if (moving_samples_) moving_rate_[i] = movingSampleRate(c, i);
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

    // Divergence-free solver, from zero (warmStart, (4)).
    std::fill(kappa_v_sum_.begin(), kappa_v_sum_.end(), Real(0));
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
    // on v* before the constant-density solve: applied after it, it would move the
    // particles off the solved positions.
    const Real nu = s_.viscosity / rho0, h2 = s_.radius * s_.radius, xsph = s_.xsph;
    // The constant-density solve's warm start: its kappa are known before this pass
    // (warmStart), so the pass applies it as well, v = v* - dt (sum_j (kr_i + kr_j)
    // m_j grad W_ij + kr_i boundary), as applyKr would, one pass over the pairs less.
    const bool warm = warmStart(c);
    if (nu > 0 || xsph > 0) {
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) {
            const ForceSums f = loops_.forces(i, pair_.data(), pair_w_.data(), off[i], off[i + 1],
                                              p.x.data()->data(), p.v.data()->data(),
                                              p.density.data(), kr_.data(), nu, h2);
            const Vec3 a(f.a[0], f.a[1], f.a[2]), dv(f.dv[0], f.dv[1], f.dv[2]),
                kg(f.kg[0], f.kg[1], f.kg[2]);
            acc_[i] = p.v[i] + dt * (a + c.gravity) + xsph * dv -
                      dt * (kg + Real(kr_[i]) * boundary_grad_[i]);
        }
        std::swap(p.v, acc_);  // the new velocities (no copy; acc_ keeps the old buffer)
    } else {
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) p.v[i] += dt * c.gravity;
        if (warm) applyKr(c, dt);
    }

    // Constant-density solver, warm-started above.
    converged = false;
    for (int it = 0; it < s_.max_iterations && !converged; ++it) {
        ++iters;
        // Mean (Bender & Koschier 2017) and, if asked, the worst particle.
        converged = iterate<true>(c) <= s_.density_tolerance && it >= 1 &&
                    (s_.max_density_tolerance <= 0 || worst_error_ <= s_.max_density_tolerance);
    }
    if (!converged) ++result.capped;
    result.iterations = iters;

    if (c.impulses) sampleImpulses(c);  // from x(t), before the positions move
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        p.pressure[i] = p.density[i] * (kappa_sum_[i] + kappa_v_sum_[i]);
        warm_[i] = kappa_sum_[i];  // the stiffness itself (see warmStart)
        p.x[i] += dt * p.v[i];
    }
    return result;
}

void DfsphSolver::sampleImpulses(const StepContext& c) const {
    // Every sweep (the divergence solve, the warm start, the density solve) changed v_i
    // by -dt kr_i sum_b psi_b grad W_ib, with kr_i = kappa_i / rho_i; summed over the
    // sweeps that is -dt (kappa_sum + kappa_v_sum) / rho_i times the same sum. Sample b
    // receives the opposite of its own term (Akinci 2012 eq. 10: the boundary force is
    // the reaction of the pressure force on the particle), so the momentum the particles
    // lose to the samples is exactly what the samples gain. Serial, in particle order:
    // one and two threads add in the same order.
    const FluidParticles& p = c.p;
    const Index n = p.size(), first = c.impulse_first;
    const auto& bs = c.boundary;
    Vec3Array& out = *c.impulses;
    for (Index i = 0; i < n; ++i) {
        const Real k = (kappa_sum_[i] + kappa_v_sum_[i]) * inv_rho_[i];
        if (k == 0 || boundary_grad_[i].squaredNorm() == 0) continue;
        const Real s = p.mass[i] * c.dt * k;
        forEachSampleOf(c, i, [&](Index b) {
            if (b < first) return;
            const Vec3 r = p.x[i] - bs.x[b];
            out[std::size_t(b - first)] += (s * bs.psi[b]) * W_.grad(r, r.norm());
        });
    }
}

// The stiffness of the last density solve is the next step's warm start; the rest is
// saved too so that nothing a step reads before writing it is left to chance.
void DfsphSolver::saveState(BinaryWriter& out) const {
    out.vector(warm_), out.vector(kappa_sum_), out.vector(kappa_v_sum_), out.vector(drho_);
}

void DfsphSolver::loadState(BinaryReader& in, Index n) {
    for (std::vector<Real>* v : {&warm_, &kappa_sum_, &kappa_v_sum_, &drho_}) {
        *v = in.vector<Real>();
        if (v->size() != std::size_t(n) && !v->empty())
            throw corruptData("the DFSPH warm start has ", v->size(), " values for ", n,
                              " particles");
    }
    // The other per-particle buffers at the same size (warm_ etc. are kept by resize).
    const std::vector<Real> warm = warm_, ks = kappa_sum_, kv = kappa_v_sum_, dr = drho_;
    resize(n);
    if (!warm.empty()) warm_ = warm;
    if (!ks.empty()) kappa_sum_ = ks;
    if (!kv.empty()) kappa_v_sum_ = kv;
    if (!dr.empty()) drho_ = dr;
}

}  // namespace tomato::fluid
