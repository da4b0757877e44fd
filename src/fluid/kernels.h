#pragma once
// SPH smoothing kernels (thesis 9.1, eqs. 9.1-9.6): each is normalised (eq. 9.2) over
// its support radius h and vanishes beyond it. Müller et al. 2003 use three: poly6 for
// densities (eq. 9.6), spiky for the pressure gradient (its gradient does not vanish at
// r = 0, so close particles still repel) and the viscosity kernel for its positive
// Laplacian. DFSPH uses the cubic spline, whose gradient is the derivative of its own
// density, as the pressure solver's linearisation needs.
#include <cmath>
#include <numbers>

#include "core/types.h"

namespace tomato::fluid {

// Below this distance (relative to h) a pair direction is undefined: gradients are 0.
inline constexpr Real kCoincidentFraction = 1e-9;

struct Poly6Kernel {
    Real h, h2, k, kg, kl;
    explicit Poly6Kernel(Real h_)
        : h(h_),
          h2(h_ * h_),
          k(315.0 / (64.0 * std::numbers::pi * std::pow(h_, 9))),
          kg(-945.0 / (32.0 * std::numbers::pi * std::pow(h_, 9))),
          kl(kg) {}
    Real W(Real r2) const {  // takes r^2: no square root in density loops
        if (r2 >= h2) return 0;
        const Real d = h2 - r2;
        return k * d * d * d;
    }
    Vec3 grad(const Vec3& r, Real r2) const {
        if (r2 >= h2) return Vec3::Zero();
        const Real d = h2 - r2;
        return kg * d * d * r;
    }
    Real laplacian(Real r2) const {
        if (r2 >= h2) return 0;
        return kl * (h2 - r2) * (3 * h2 - 7 * r2);
    }
    Real dW(Real r) const { return r >= h ? 0 : kg * (h2 - r * r) * (h2 - r * r) * r; }
};

struct SpikyKernel {
    Real h, k, kg;
    explicit SpikyKernel(Real h_)
        : h(h_),
          k(15.0 / (std::numbers::pi * std::pow(h_, 6))),
          kg(-45.0 / (std::numbers::pi * std::pow(h_, 6))) {}
    Real W(Real r) const { return r >= h ? 0 : k * (h - r) * (h - r) * (h - r); }
    Real dW(Real r) const { return r >= h ? 0 : kg * (h - r) * (h - r); }
    Vec3 grad(const Vec3& rv, Real r) const {
        if (r >= h || r <= kCoincidentFraction * h) return Vec3::Zero();
        return (dW(r) / r) * rv;
    }
};

struct ViscosityKernel {
    Real h, k, kl;
    explicit ViscosityKernel(Real h_)
        : h(h_),
          k(15.0 / (2.0 * std::numbers::pi * h_ * h_ * h_)),
          kl(45.0 / (std::numbers::pi * std::pow(h_, 6))) {}
    Real W(Real r) const {
        if (r >= h || r <= 0) return 0;
        const Real q = r / h;
        return k * (-0.5 * q * q * q + q * q + 0.5 / q - 1);
    }
    Real laplacian(Real r) const { return r >= h ? 0 : kl * (h - r); }
};

// Cubic B-spline with support h (the form SPlisHSPlasH uses).
struct CubicSplineKernel {
    Real h, inv_h, k, l;
    explicit CubicSplineKernel(Real h_)
        : h(h_),
          inv_h(1 / h_),
          k(8.0 / (std::numbers::pi * h_ * h_ * h_)),
          l(48.0 / (std::numbers::pi * h_ * h_ * h_)) {}
    Real W(Real r) const {
        const Real q = r * inv_h;
        if (q >= 1) return 0;
        if (q <= 0.5) return k * (6 * q * q * (q - 1) + 1);
        const Real f = 1 - q;
        return k * 2 * f * f * f;
    }
    Real dW(Real r) const {  // dW/dr
        const Real q = r * inv_h;
        if (q >= 1) return 0;
        if (q <= 0.5) return l * q * (3 * q - 2) * inv_h;
        const Real f = 1 - q;
        return -l * f * f * inv_h;
    }
    Vec3 grad(const Vec3& rv, Real r) const {
        if (r >= h || r <= kCoincidentFraction * h) return Vec3::Zero();
        return (dW(r) / r) * rv;
    }
    // W and dW/dr together (one q, one branch).
    void WdW(Real r, Real& w, Real& dw) const {
        const Real q = r * inv_h;
        if (q >= 1) {
            w = dw = 0;
        } else if (q <= 0.5) {
            w = k * (6 * q * q * (q - 1) + 1), dw = l * q * (3 * q - 2) * inv_h;
        } else {
            const Real f = 1 - q;
            w = k * 2 * f * f * f, dw = -l * f * f * inv_h;
        }
    }
};

}  // namespace tomato::fluid
