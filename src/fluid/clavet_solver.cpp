#include "fluid/clavet_solver.h"

#include <algorithm>
#include <cmath>

namespace tomato::fluid {

ClavetSolver::ClavetSolver(const FluidSettings& s) : s_(s), h_(s.radius) {
    k_ = s.stiffness / h_;
    k_near_ = (s.near_stiffness > 0 ? s.near_stiffness : 2.5 * s.stiffness) / h_;
}

Real ClavetSolver::particleMass(Real spacing) const {
    return s_.rest_density * spacing * spacing * spacing;
}

void ClavetSolver::setup(const WallSet& walls, Real spacing) {
    auto far = [&](Real r) {
        const Real q = 1 - r / h_;
        return r < h_ ? q * q : 0;
    };
    rest_ = latticeKernelSum(h_, spacing, far) - 1;
    walls_ =
        WallField(&walls, h_, spacing, 1, far, [&](Real r) { return r < h_ ? -(1 - r / h_) : 0; });
    walls_near_ = WallField(
        &walls, h_, spacing, 1,
        [&](Real r) {
            const Real q = 1 - r / h_;
            return r < h_ ? q * q * q : 0;
        },
        [&](Real r) {
            const Real q = 1 - r / h_;
            return r < h_ ? -q * q : 0;
        });
}

void ClavetSolver::boundaryPsi(BoundarySamples& b, const spatial::NeighbourLists& nl) const {
    // A sample weighs as much fluid-lattice volume as its share of the local sample
    // density (Akinci 2012's psi, in Clavet's dimensionless kernel sums).
    for (Index i = 0; i < b.size(); ++i) {
        Real sum = 0;
        for (Index k = nl.begin(i); k < nl.end(i); ++k) {
            const Real q = 1 - (b.x[i] - b.x[nl.indices[k]]).norm() / h_;
            if (q > 0) sum += q * q;
        }
        b.psi[i] = (rest_ + 1) / sum;
    }
}

void ClavetSolver::resize(Index n) {
    rho_.resize(n), rho_near_.resize(n), x_prev_.resize(n), dx_.resize(n), wall_g_.resize(n),
        wall_gn_.resize(n);
}

Real ClavetSolver::cflDt(const FluidParticles& p, Real cfl, const Vec3&) const {
    return cfl * h_ / (std::sqrt(2 * std::max<Real>(s_.stiffness, 0)) + maxSpeed(p) + 1e-12);
}

StepResult ClavetSolver::step(const StepContext& c) {
    FluidParticles& p = c.p;
    const Index n = p.size();
    resize(n);
    const auto& nl = c.nl;
    const auto& bs = c.boundary;
    const Real dt = c.dt, inv_h = 1 / h_;

    // Viscosity impulses between approaching pairs (Clavet's linear term), Jacobi.
    if (s_.viscosity > 0) {
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) {
            Vec3 dv = Vec3::Zero();
            for (Index e = nl.begin(i); e < nl.end(i); ++e) {
                const Index j = nl.indices[e];
                if (j >= n || j == i) continue;
                const Vec3 r = p.x[j] - p.x[i];
                const Real rl = r.norm();
                if (rl >= h_ || rl <= kCoincidentFraction * h_) continue;
                const Vec3 u = r / rl;
                const Real approach = (p.v[i] - p.v[j]).dot(u);
                if (approach > 0) dv -= 0.5 * dt * (1 - rl * inv_h) * s_.viscosity * approach * u;
            }
            dx_[i] = dv;
        }
        for (Index i = 0; i < n; ++i) p.v[i] += dx_[i];
    }
    // Prediction.
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        p.v[i] += dt * c.gravity;
        x_prev_[i] = p.x[i];
        p.x[i] += dt * p.v[i];
    }
    // Double density at predicted positions (self excluded, as in Clavet 2005).
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        Real rho = 0, rhon = 0;
        for (Index e = nl.begin(i); e < nl.end(i); ++e) {
            const Index j = nl.indices[e];
            if (j == i) continue;
            const Real w = j < n ? 1 : bs.psi[j - n];
            const Real q = 1 - ((j < n ? p.x[j] : bs.x[j - n]) - p.x[i]).norm() * inv_h;
            if (q <= 0) continue;
            rho += w * q * q;
            rhon += w * q * q * q;
        }
        Vec3 g = Vec3::Zero(), gn = Vec3::Zero();
        walls_.add(p.x[i], rho, g);
        walls_near_.add(p.x[i], rhon, gn);
        rho_[i] = rho, rho_near_[i] = rhon, wall_g_[i] = g, wall_gn_[i] = gn;
    }
    // Relaxation displacement, symmetrised pair terms.
    const Real dt2 = dt * dt;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        const Real Pi = k_ * (rho_[i] / rest_ - 1), Pni = k_near_ * rho_near_[i] / rest_;
        Vec3 d = Vec3::Zero();
        for (Index e = nl.begin(i); e < nl.end(i); ++e) {
            const Index j = nl.indices[e];
            if (j == i) continue;
            const bool fluid = j < n;
            const Vec3 r = (fluid ? p.x[j] : bs.x[j - n]) - p.x[i];
            const Real rl = r.norm();
            if (rl >= h_ || rl <= kCoincidentFraction * h_) continue;
            const Real q = 1 - rl * inv_h;
            Real P = Pi, Pn = Pni, w = 1;
            if (fluid) {
                P = 0.5 * (Pi + k_ * (rho_[j] / rest_ - 1));
                Pn = 0.5 * (Pni + k_near_ * rho_near_[j] / rest_);
            } else {
                w = bs.psi[j - n];
            }
            d -= w * dt2 * (P * q + Pn * q * q) * (r / rl);
        }
        d -= dt2 * (Pi * wall_g_[i] + Pni * wall_gn_[i]);
        dx_[i] = d;
    }
    StepResult res;
    Real sum = 0;
    for (Index i = 0; i < n; ++i) {
        p.x[i] += dx_[i];
        p.v[i] = (p.x[i] - x_prev_[i]) / dt;
        p.density[i] = s_.rest_density * rho_[i] / rest_;
        p.pressure[i] = s_.stiffness * s_.rest_density * (rho_[i] / rest_ - 1);
        const Real e = std::max<Real>(rho_[i] / rest_ - 1, 0);
        res.max_density_error = std::max(res.max_density_error, e);
        sum += e;
    }
    res.mean_density_error = n ? sum / n : 0;
    if (s_.xsph > 0) {
        // XSPH (Monaghan 1989) in Clavet's kernel: v_i += eps sum_j w_ij (v_j - v_i)
        // with w_ij = (1 - r/h)^2 / (lattice sum + 1), symmetric in i and j, so momentum
        // is kept; it is what lets the relaxation settle (its own viscosity impulses
        // only act on approaching pairs).
        const Real norm = s_.xsph / (rest_ + 1);
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) {
            Vec3 dv = Vec3::Zero();
            for (Index e = nl.begin(i); e < nl.end(i); ++e) {
                const Index j = nl.indices[e];
                if (j >= n || j == i) continue;
                const Real q = 1 - (p.x[j] - p.x[i]).norm() * inv_h;
                if (q > 0) dv += q * q * (p.v[j] - p.v[i]);
            }
            dx_[i] = norm * dv;
        }
        for (Index i = 0; i < n; ++i) p.v[i] += dx_[i];
    }
    return res;
}

}  // namespace tomato::fluid
