#pragma once
// The dt-consistent velocity filter: how much of Algorithm 1 (sec. 4.4.2) a step of
// size h needs.
//
// Why. Applied once per step at full strength, the filter removes a fixed fraction of
// every rough velocity mode per step, so halving dt doubles the smoothing per second: the
// filtered run converges to no physical solution as dt -> 0. The filter is only there to
// let an explicit step survive modes it cannot resolve, so its strength should be what
// stability needs at that h, and nothing where the unfiltered step is already stable.
//
// Model. The filter is I - s G (G = M^-1 L, velocity_filter.h) with a strength s in
// [0, 1]. On a mode with stiffness w^2 (s^-2, Rayleigh quotient of M^-1 K), damping rate
// c (s^-1, of the damping and air-friction Jacobian) and filter removal gamma (of G),
// the integrator's step on (x, v) is a 2 x 2 map S(h, w^2, c) (the linear oscillator
// x'' = -w^2 x - c x'), with the filter factor g = 1 - s gamma where the step applies it:
// after the step for forward Euler (diag(1, g) S), between the kick and the drift for
// symplectic Euler (Algorithm 1), on the half-step and the new velocity for velocity
// Verlet, and on
// every stage's position slope and the new velocity for RK4 (explicit_integrators.cpp
// says why: filtering only after the step leaves Verlet's limit where it was). Modes are measured
// once by power iteration: the top mode of M^-1 K (k0) and the dominant mode of F_s M^-1 K
// (Algorithm 2) at strengths s = 1/4, 1/2, 3/4, 1: the stiff mode the filter at that strength
// removes least, which is what limits the filtered step. K is anisotropic and its springs are
// weighted otherwise than the kernel's, so the top mode of K is not the one the filter finds
// hardest, and which mode that is shifts with s (with the top mode and s = 1 alone, a 12^2 sheet
// ran at 1.13x the unfiltered dt_max where Algorithm 1 holds 1.38x). Each is extended to a family
// by the Laplacian-like scaling w^2 = r w0^2, c = r c0, gamma = r gamma0 (0 < r <= 1: K, the spring
// damping and L are all graph Laplacians of the mesh), sampled so that an unstable mode inside the
// spectrum is seen too.
//
// Rule. s(h) = the least s in [0, 1] for which every sampled mode's spectral radius is
// <= 1 (bisection). Hence:
//   - s = 0 wherever the unfiltered step is stable: symplectic Euler and Verlet then run
//     bit for bit unfiltered, so the filtered run converges to the unfiltered one at the
//     integrator's own order;
//   - where s > 0 is needed only weakly (forward Euler's slow growth of barely damped
//     modes: rho^2 ~ 1 + h^2 w^2 - h c), s = O(h^2 k0 / gamma0): O(h^2) per step, O(h) over a
//     run, forward Euler's own order;
//   - past the unfiltered limit s grows with h to the least that holds the step; once
//     s = 1 is not enough the filter cannot help (s stays 1: Algorithm 1's limit).
// E.g. for symplectic Euler on the undamped top mode the map has trace
// 1 + g - g h^2 k0 and determinant g (g = 1 - s gamma0), stable while
// g (h^2 k0 - 2) <= 2: s gamma0 = (h^2 k0 - 4) / (h^2 k0 - 2) for h^2 k0 > 4 (eq. 4.18
// reached at s = 0), which the bisection finds with the damping included.
#include <vector>

#include "cloth/cloth_settings.h"
#include "cloth/force_model.h"
#include "cloth/velocity_filter.h"

namespace tomato::cloth {

struct FilterMode {
    Real stiffness = 0;  // u.K u / u.M u, s^-2
    Real damping = 0;    // u.D u / u.M u, s^-1 (D = -df/dv)
    Real removal = 0;    // u.M G u / u.M u: the fraction of the mode the full filter removes
};
struct FilterModes {
    // [0]: top mode of M^-1 K (stiffness = k0); then the dominant mode of F_s M^-1 K for
    // each s of kStrengths; last, where the cloth is damped, the top mode of M^-1 D.
    std::vector<FilterMode> modes;
    static constexpr Real kStrengths[] = {0.25, 0.5, 0.75, 1};
    Real k0() const { return modes.empty() ? 0 : modes.front().stiffness; }
};

// The modes at positions x; `filter` is read at full strength (its strength is
// restored). Zeros when nothing is free or there are no springs.
FilterModes analyseFilterModes(const ForceModel& forces, const Vec3Array& x,
                               VelocityFilter& filter);

// Spectral radius of one step of `kind` on the mode (w2, c) with the filter factor g on
// the velocity (1 = unfiltered). Explicit kinds only.
Real modalSpectralRadius(IntegratorKind kind, Real h, Real w2, Real c, Real g);

// The least strength in [0, 1] that keeps every sampled mode's radius <= 1 (1 when even
// full strength does not).
Real consistentStrength(IntegratorKind kind, Real h, const FilterModes& modes);

}  // namespace tomato::cloth
