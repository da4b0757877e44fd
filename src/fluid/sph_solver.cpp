
#include "fluid/sph_solver.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tomato::fluid {

SphSolver::SphSolver(const FluidSettings& s, const SphPairLoops& loops)
    : s_(s),
      poly6_(s.radius),
      spiky_(s.radius),
      visc_(s.radius),
      loops_(loops),
      k_{s.radius, s.radius * s.radius, poly6_.k, spiky_.kg, visc_.kl},
      cohesion_k_(32 / (std::numbers::pi * std::pow(s.radius, 9))) {
    static_assert(sizeof(Vec3) == 3 * sizeof(Real), "the pair loops read positions as xyz triples");
}

Real SphSolver::cohesion(Real r) const {
    // Akinci et al. 2013, eq. 2: attraction at long range, repulsion below h/2.
    const Real h = s_.radius;
    if (r >= h) return 0;
    const Real f = (h - r) * (h - r) * (h - r) * r * r * r;
    if (2 * r > h) return cohesion_k_ * f;
    return cohesion_k_ * (2 * f - std::pow(h, 6) / 64);
}

Real SphSolver::particleMass(Real spacing) const {
    return s_.rest_density /
           latticeKernelSum(s_.radius, spacing, [&](Real r) { return poly6_.W(r * r); });
}

void SphSolver::setup(const WallSet& walls, Real spacing) {
    mass_ = particleMass(spacing);
    walls_ = WallField(
        &walls, s_.radius, spacing, mass_, [&](Real r) { return poly6_.W(r * r); },
        [&](Real r) { return spiky_.dW(r); });
}

void SphSolver::boundaryPsi(BoundarySamples& b, const spatial::NeighbourLists& nl) const {
    for (Index i = 0; i < b.size(); ++i) {
        Real sum = 0;
        for (Index k = nl.begin(i); k < nl.end(i); ++k)
            sum += poly6_.W((b.x[i] - b.x[nl.indices[k]]).squaredNorm());
        b.psi[i] = s_.rest_density / sum;
    }
}

void SphSolver::resize(Index n) {
    acc_.resize(n), boundary_grad_.resize(n), smoothed_.resize(n), normal_.resize(n),
        error_.resize(n), pr2_.resize(n), mr_.resize(n);
}

Real SphSolver::cflDt(const FluidParticles& p, Real cfl, const Vec3& gravity) const {
    // Sound speed of p = k (rho - rho0) is sqrt(k); plus the fastest particle.
    const Real c = std::sqrt(std::max<Real>(s_.stiffness, 0));
    Real dt = cfl * s_.radius / (c + maxSpeed(p) + 1e-12);
    const Real g = gravity.norm();
    if (g > 0) dt = std::min(dt, 0.25 * std::sqrt(s_.radius / g));
    return dt;
}

StepResult SphSolver::step(const StepContext& c) {
    FluidParticles& p = c.p;
    const Index n = p.size();
    resize(n);
    const auto& nl = c.nl;
    const auto& bs = c.boundary;
    const Real rho0 = s_.rest_density, k = s_.stiffness;
    const Real h2 = s_.radius * s_.radius;

    // Pass 1: density (eq. 9.4, poly6) including boundary samples and walls; pressure.
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Vec3 xi = p.x[i];
        bool samples = false;
        Real rho = loops_.density(i, n, nl.indices.data(), nl.begin(i), nl.end(i),
                                  p.x.data()->data(), p.mass.data(), k_, &samples);
        Vec3 gb = Vec3::Zero();
        if (samples || c.samples)
            forEachSampleOf(c, i, [&](Index b) {
                const Vec3 r = xi - bs.x[b];
                const Real r2 = r.squaredNorm();
                rho += bs.psi[b] * poly6_.W(r2);
                gb += bs.psi[b] * spiky_.grad(r, std::sqrt(r2));
            });
        walls_.add(xi, rho, gb);
        p.density[i] = rho;
        p.pressure[i] = std::max<Real>(k * (rho - rho0), 0);
        pr2_[i] = p.pressure[i] / (rho * rho);
        mr_[i] = p.mass[i] / rho;
        boundary_grad_[i] = gb;
        error_[i] = std::max<Real>(rho - rho0, 0) / rho0;
    }

    // Pass 1b (surface tension only): Akinci 2013 surface normals
    // n_i = h sum m_j / rho_j grad W_ij, large at the surface, ~0 inside.
    const Real mu = s_.viscosity, sigma = s_.surface_tension;
    if (sigma > 0) {
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) {
            Vec3 nrm = Vec3::Zero();
            for (Index e = nl.begin(i); e < nl.end(i); ++e) {
                const Index j = nl.indices[e];
                if (j >= n || j == i) continue;
                const Vec3 r = p.x[i] - p.x[j];
                nrm += (p.mass[j] / p.density[j]) * poly6_.grad(r, r.squaredNorm());
            }
            normal_[i] = s_.radius * nrm;
        }
    }

    // Pass 2: accelerations (the pair loops without surface tension, this loop with it).
    if (sigma > 0) {
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) {
            const Vec3 xi = p.x[i], vi = p.v[i];
            const Real rhoi = p.density[i], pi_r2 = pr2_[i];
            Vec3 a_p = Vec3::Zero(), a_v = Vec3::Zero(), a_s = Vec3::Zero();
            for (Index e = nl.begin(i); e < nl.end(i); ++e) {
                const Index j = nl.indices[e];
                if (j >= n || j == i) continue;
                const Vec3 r = xi - p.x[j];
                const Real r2 = r.squaredNorm();
                if (r2 >= h2) continue;
                const Real rl = std::sqrt(r2);
                const Real mj = p.mass[j], rhoj = p.density[j];
                // eq. 9.5, symmetric: -sum m_j (p_i/rho_i^2 + p_j/rho_j^2) grad W_spiky
                a_p -= mj * (pi_r2 + pr2_[j]) * spiky_.grad(r, rl);
                a_v += mr_[j] * visc_.laplacian(rl) * (p.v[j] - vi);
                // Akinci et al. 2013: cohesion m_j C(r) r/|r| plus curvature n_i - n_j,
                // weighted by K_ij = 2 rho0 / (rho_i + rho_j) (antisymmetric pair terms).
                const Real Kij = 2 * rho0 / (rhoi + rhoj);
                const Vec3 coh = rl > kCoincidentFraction * s_.radius
                                     ? Vec3((mj * cohesion(rl) / rl) * r)
                                     : Vec3::Zero();
                a_s -= Kij * (coh + normal_[i] - normal_[j]);
            }
            // Akinci 2012: the boundary term is the derivative of the wall density, so the
            // force stays conservative (a mirrored 2 p_i injects energy at tank edges).
            a_p -= pi_r2 * boundary_grad_[i];
            const Vec3 a = c.gravity + a_p + (mu / rhoi) * a_v + sigma * a_s;
            acc_[i] = a;
        }
    } else {
        // XSPH in the same pass, from the step's start velocities (as DFSPH's
        // non-pressure pass), rather than a pass of its own after the velocity update.
        const bool xsph = s_.xsph > 0;
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) {
            Vec3 a_p, a_v, dv = Vec3::Zero();
            loops_.forces(i, n, nl.indices.data(), nl.begin(i), nl.end(i), p.x.data()->data(),
                          p.v.data()->data(), p.mass.data(), mr_.data(), pr2_.data(),
                          p.density.data(), k_, a_p.data(), a_v.data(), xsph ? dv.data() : nullptr);
            a_p -= pr2_[i] * boundary_grad_[i];  // the boundary term, as above
            acc_[i] = c.gravity + a_p + (mu / p.density[i]) * a_v;
            smoothed_[i] = s_.xsph * dv;
        }
    }

    // v += dt a + xsph dv: XSPH (Monaghan 1989), dv = sum 2 m_j / (rho_i + rho_j) (v_j - v_i)
    // W_ij from the start velocities, computed above or, with surface tension, here.
    const Real dt = c.dt;
    if (s_.xsph > 0 && sigma > 0) {
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) {
            Vec3 dv;
            loops_.xsph(i, n, nl.indices.data(), nl.begin(i), nl.end(i), p.x.data()->data(),
                        p.v.data()->data(), p.mass.data(), p.density.data(), k_, dv.data());
            smoothed_[i] = s_.xsph * dv;
        }
    }
    if (c.impulses) {
        // The reaction of the boundary term a_p -= p_i / rho_i^2 sum_b psi_b grad W_ib on
        // each sample (Akinci 2012 eq. 10), from x(t); serial, in particle order.
        const Index first = c.impulse_first;
        Vec3Array& out = *c.impulses;
        for (Index i = 0; i < n; ++i) {
            if (pr2_[i] == 0 || boundary_grad_[i].squaredNorm() == 0) continue;
            const Real s = p.mass[i] * dt * pr2_[i];
            forEachSampleOf(c, i, [&](Index b) {
                if (b < first) return;
                const Vec3 r = p.x[i] - bs.x[b];
                out[std::size_t(b - first)] += (s * bs.psi[b]) * spiky_.grad(r, r.norm());
            });
        }
    }
    const bool smooth = s_.xsph > 0;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        p.v[i] += dt * acc_[i];
        if (smooth) p.v[i] += smoothed_[i];
        p.x[i] += dt * p.v[i];
    }

    StepResult r;
    Real sum = 0;
    for (Index i = 0; i < n; ++i)
        r.max_density_error = std::max(r.max_density_error, error_[i]), sum += error_[i];
    r.mean_density_error = n ? sum / n : 0;
    return r;
}

}  // namespace tomato::fluid
