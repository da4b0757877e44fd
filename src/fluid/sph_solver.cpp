
#include "fluid/sph_solver.h"

#include <algorithm>
#include <cmath>

namespace tomato::fluid {

SphSolver::SphSolver(const FluidSettings& s)
    : s_(s), poly6_(s.radius), spiky_(s.radius), visc_(s.radius) {}

Real SphSolver::particleMass(Real spacing) const {
    return s_.rest_density / latticeKernelSum(s_.radius, spacing, [&](Real r) { return poly6_.W(r * r); });
}

void SphSolver::setup(const WallSet& walls, Real spacing) {
    mass_ = particleMass(spacing);
    walls_ = WallField(&walls, s_.radius, spacing, mass_, [&](Real r) { return poly6_.W(r * r); },
                       [&](Real r) { return spiky_.dW(r); });
}

void SphSolver::boundaryPsi(BoundarySamples& b, const spatial::NeighbourLists& nl) const {
    for (Index i = 0; i < b.size(); ++i) {
        Real sum = 0;
        for (Index k = nl.begin(i); k < nl.end(i); ++k) sum += poly6_.W((b.x[i] - b.x[nl.indices[k]]).squaredNorm());
        b.psi[i] = s_.rest_density / sum;
    }
}

void SphSolver::resize(Index n) {
    acc_.resize(n), boundary_grad_.resize(n), smoothed_.resize(n), error_.resize(n);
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
        Real rho = 0;
        Vec3 gb = Vec3::Zero();
        for (Index e = nl.begin(i); e < nl.end(i); ++e) {
            const Index j = nl.indices[e];
            if (j < n) {
                rho += p.mass[j] * poly6_.W((xi - p.x[j]).squaredNorm());
            } else {
                const Index b = j - n;
                const Vec3 r = xi - bs.x[b];
                const Real r2 = r.squaredNorm();
                rho += bs.psi[b] * poly6_.W(r2);
                gb += bs.psi[b] * spiky_.grad(r, std::sqrt(r2));
            }
        }
        walls_.add(xi, rho, gb);
        p.density[i] = rho;
        p.pressure[i] = std::max<Real>(k * (rho - rho0), 0);
        boundary_grad_[i] = gb;
        error_[i] = std::max<Real>(rho - rho0, 0) / rho0;
    }

    // Pass 2: accelerations.
    const Real mu = s_.viscosity, sigma = s_.surface_tension;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Vec3 xi = p.x[i], vi = p.v[i];
        const Real rhoi = p.density[i], pi_r2 = p.pressure[i] / (rhoi * rhoi);
        Vec3 a_p = Vec3::Zero(), a_v = Vec3::Zero(), normal = Vec3::Zero();
        Real lap_c = 0;
        for (Index e = nl.begin(i); e < nl.end(i); ++e) {
            const Index j = nl.indices[e];
            if (j >= n || j == i) continue;
            const Vec3 r = xi - p.x[j];
            const Real r2 = r.squaredNorm();
            if (r2 >= h2) continue;
            const Real rl = std::sqrt(r2);
            const Real mj = p.mass[j], rhoj = p.density[j];
            // eq. 9.5, symmetric: -sum m_j (p_i/rho_i^2 + p_j/rho_j^2) grad W_spiky
            a_p -= mj * (pi_r2 + p.pressure[j] / (rhoj * rhoj)) * spiky_.grad(r, rl);
            a_v += (mj / rhoj) * visc_.laplacian(rl) * (p.v[j] - vi);
            if (sigma > 0) {
                normal += (mj / rhoj) * poly6_.grad(r, r2);
                lap_c += (mj / rhoj) * poly6_.laplacian(r2);
            }
        }
        // Akinci 2012: the boundary term is the derivative of the wall density, so the
        // force stays conservative (a mirrored 2 p_i injects energy at tank edges).
        a_p -= pi_r2 * boundary_grad_[i];
        Vec3 a = c.gravity + a_p + (mu / rhoi) * a_v;
        if (sigma > 0) {
            // Colour field: force density -sigma lap(c) n/|n| where the surface is.
            const Real nn = normal.norm();
            if (nn > 1e-3 / s_.radius) a -= (sigma / rhoi) * lap_c * normal / nn;
        }
        acc_[i] = a;
    }

    const Real dt = c.dt;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) p.v[i] += dt * acc_[i];

    if (s_.xsph > 0) {
        // XSPH (Monaghan 1989): v_i += eps sum 2 m_j/(rho_i+rho_j) (v_j - v_i) W_ij.
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) {
            Vec3 dv = Vec3::Zero();
            for (Index e = nl.begin(i); e < nl.end(i); ++e) {
                const Index j = nl.indices[e];
                if (j >= n || j == i) continue;
                dv += (2 * p.mass[j] / (p.density[i] + p.density[j])) *
                      poly6_.W((p.x[i] - p.x[j]).squaredNorm()) * (p.v[j] - p.v[i]);
            }
            smoothed_[i] = p.v[i] + s_.xsph * dv;
        }
        std::swap(p.v, smoothed_);
    }
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) p.x[i] += dt * p.v[i];

    StepResult r;
    Real sum = 0;
    for (Index i = 0; i < n; ++i) r.max_density_error = std::max(r.max_density_error, error_[i]), sum += error_[i];
    r.mean_density_error = n ? sum / n : 0;
    return r;
}

}  // namespace tomato::fluid
