#include "cloth/filter_schedule.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "cloth/jacobian_assembly.h"

namespace tomato::cloth {

namespace {

using Mat2 = Eigen::Matrix<Real, 2, 2>;

// Margin on k0: the power method approaches it from below, and a hanging cloth's springs
// stretch (a stretched spring is stiffer across its axis), so the rest-state k0 is a
// little low for the run.
constexpr Real kStiffnessMargin = 1.02;
constexpr int kModeSamples = 48;
constexpr Real kStrengthSafety = 2;
// The modes are judged at this multiple of the step. The modal families misjudge where the
// coupled unfiltered step turns unstable under strong damping (a 7^2 sheet with spring
// damping 1, RK4: unstable from 5.36e-4 s, the model asked for s > 0 only from ~6e-4 s,
// 1.12-1.16x later), and in between the filtered step ran unfiltered and grew: its stable
// dts had a hole. Judging at 1.25 h starts the filter that much before the model's limit;
// below 0.8 of it s stays 0, so the consistency as dt -> 0 is untouched.
constexpr Real kOnsetMargin = 1.25;
constexpr Real kRadiusTolerance = 1e-9;  // undamped symplectic modes sit at exactly 1

Real radius(const Mat2& m) {
    const Real tr = m.trace(), det = m.determinant();
    const Real disc = tr * tr / 4 - det;
    if (disc < 0) return std::sqrt(std::max<Real>(det, 0));
    const Real r = std::sqrt(disc);
    return std::max(std::abs(tr / 2 + r), std::abs(tr / 2 - r));
}

}  // namespace

FilterModes analyseFilterModes(const ForceModel& forces, const Vec3Array& x,
                               VelocityFilter& filter) {
    FilterModes out;
    const Index n = forces.vertexCount();
    const auto& m = forces.masses();
    const auto& inv_m = forces.inverseMasses();
    bool any_free = false;
    for (Index i = 0; i < n; ++i) any_free = any_free || inv_m[i] > 0;
    if (!any_free || forces.springs().empty()) return out;
    const Real strength = filter.strength();
    filter.setStrength(1);
    JacobianAssembly stiffness(forces), damping(forces);
    const Vec3Array v0(n, Vec3::Zero());
    stiffness.fill(x, v0, 0, 0, -1, JacobianMode::Definite, true);  // K = -df/dx
    damping.fill(x, v0, 0, -1, 0, JacobianMode::Definite, true);    // D = -df/dv
    const auto mdot = [&](const VectorX& a, const VectorX& b) {
        Real sum = 0;
        for (Index i = 0; i < 3 * n; ++i)
            if (inv_m[i / 3] > 0) sum += m[i / 3] * a[i] * b[i];
        return sum;
    };
    Vec3Array w(n);
    const auto applyFilter = [&](VectorX& u) {  // u <- F u
        for (Index i = 0; i < n; ++i) w[i] = u.segment<3>(3 * i);
        filter.apply(w);
        for (Index i = 0; i < n; ++i) u.segment<3>(3 * i) = w[i];
    };
    const auto measure = [&](const VectorX& u) {
        FilterMode mode;
        const Real mm = mdot(u, u);
        VectorX y = stiffness.matrix() * u;
        mode.stiffness = u.dot(y) / mm;
        y = damping.matrix() * u;
        mode.damping = std::max<Real>(0, u.dot(y) / mm);
        VectorX f = u;
        applyFilter(f);
        mode.removal = std::clamp<Real>(mdot(u, u - f) / mm, 0, 1);
        return mode;
    };
    // Power method on M^-1 K (with_filter: on F M^-1 K, Algorithm 2), from a fixed start;
    // stops when the growth ratio settles.
    const auto dominant = [&](Real with_filter, const SparseMatrix& A) {
        filter.setStrength(with_filter);
        std::mt19937 rng(2024);
        std::uniform_real_distribution<Real> uni(-1, 1);
        VectorX u(3 * n), y(3 * n);
        for (Index i = 0; i < 3 * n; ++i) u[i] = inv_m[i / 3] > 0 ? uni(rng) : 0;
        Real previous = 0;
        for (int it = 0; it < 600; ++it) {
            y.noalias() = A * u;
            for (Index i = 0; i < 3 * n; ++i) y[i] *= inv_m[i / 3];
            if (with_filter > 0) applyFilter(y);
            const Real ratio = y.norm() / u.norm();
            const Real scale = y.cwiseAbs().maxCoeff();
            if (!(scale > 0)) break;
            u = y / scale;
            const bool done = it > 10 && std::abs(ratio - previous) <= 1e-7 * ratio;
            previous = ratio;
            if (done) break;
        }
        return u;
    };
    {
        const VectorX u = dominant(0, stiffness.matrix());
        filter.setStrength(1);
        out.modes.push_back(measure(u));
    }
    for (Real s : FilterModes::kStrengths) {
        const VectorX u = dominant(s, stiffness.matrix());
        filter.setStrength(1);  // removal measured at full strength, scaled by s in use
        out.modes.push_back(measure(u));
    }
    // The most damped mode (top of M^-1 D): damping lowers symplectic Euler's and
    // Verlet's limit (h^2 w^2 + 2 h c <= 4 on a mode), and where it is strong the mode
    // that limits the unfiltered step is not K's top one. Without it, a 7^2 sheet with
    // projected damping 1 was given s = 0 where its unfiltered step grows.
    bool damped = false;
    for (int k = 0; k < damping.matrix().outerSize() && !damped; ++k)
        for (SparseMatrix::InnerIterator it(damping.matrix(), k); it; ++it)
            if (it.value() != 0) {
                damped = true;
                break;
            }
    if (damped) {
        const VectorX u = dominant(0, damping.matrix());
        filter.setStrength(1);
        out.modes.push_back(measure(u));
    }
    filter.setStrength(strength);
    return out;
}

Real modalSpectralRadius(IntegratorKind kind, Real h, Real w2, Real c, Real g) {
    Mat2 a;  // y' = a y on y = (x, v): x'' = -w2 x - c v
    a << 0, 1, -w2, -c;
    const Mat2 I = Mat2::Identity();
    Mat2 step;
    switch (kind) {
        case IntegratorKind::ForwardEuler:
            step = I + h * a;
            break;
        case IntegratorKind::SymplecticEuler: {
            // v' = g (v + h a(x, v)), then x' = x + h v' (the filter sits between).
            Mat2 kick;
            kick << 1, 0, -g * h * w2, g * (1 - h * c);
            Mat2 drift;
            drift << 1, h, 0, 1;
            return radius(drift * kick);
        }
        case IntegratorKind::Verlet: {
            // Kick, filter, drift, kick, filter (the second kick at the new x; its
            // damping sees the predicted velocity, modelled here as the half-step one).
            Mat2 kick;
            kick << 1, 0, -0.5 * h * w2, 1 - 0.5 * h * c;
            Mat2 drift;
            drift << 1, h, 0, 1;
            Mat2 f;
            f << 1, 0, 0, g;
            return radius(f * kick * drift * f * kick);
        }
        case IntegratorKind::RK4: {
            // RK4 on x' = g v, v' = -w2 x - c v (the stages move the positions with the
            // filtered velocity), then the new velocity filtered.
            Mat2 b;
            b << 0, g, -w2, -c;
            const Mat2 hb = h * b;
            step = I + hb * (I + hb / 2 * (I + hb / 3 * (I + hb / 4)));
            break;
        }
        default:
            return 0;  // implicit: no filter
    }
    Mat2 f;
    f << 1, 0, 0, g;
    return radius(f * step);
}

Real consistentStrength(IntegratorKind kind, Real step, const FilterModes& modes) {
    if (!(modes.k0() > 0)) return 0;
    const Real h = kOnsetMargin * step;
    const auto stable = [&](Real s) {
        for (const FilterMode& mode : modes.modes)
            for (int k = 1; k <= kModeSamples; ++k) {
                const Real r = Real(k) / kModeSamples;
                const Real g = 1 - s * r * mode.removal;
                if (modalSpectralRadius(kind, h, r * mode.stiffness * kStiffnessMargin,
                                        r * mode.damping, g) > 1 + kRadiusTolerance)
                    return false;
            }
        return true;
    };
    if (stable(0)) return 0;
    if (!stable(1)) return 1;
    // The bisection's s, doubled: the modal families are a model of the coupled
    // spectrum, and on a 12^2 sheet the model's own s left the step unstable between
    // 1.13x and 1.38x the unfiltered dt_max (the coupled modes between the sampled ones).
    // Below the unfiltered limit s stays 0, so consistency is untouched.
    Real lo = 0, hi = 1;  // unstable at lo, stable at hi
    for (int it = 0; it < 40; ++it) {
        const Real mid = (lo + hi) / 2;
        (stable(mid) ? hi : lo) = mid;
    }
    return std::min<Real>(1, kStrengthSafety * hi);
}

}  // namespace tomato::cloth
