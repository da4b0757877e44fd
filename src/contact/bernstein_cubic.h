#pragma once
// The root search shared by the two conservative CCD tests (vertex–face, contact/ccd.h,
// and edge–edge, contact/edge_edge_ccd.h; thesis sec. 6.2.1, eq. 6.9): a coplanarity cubic
// given by its Bernstein coefficients on [0, 1] with a certified error bound, its roots
// isolated by subdivision and safeguarded Newton, and on every interval that may hold a
// root a caller's distance test (which must never say "no" for an interval holding a
// contact). Internal to the contact module.
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/types.h"

namespace tomato::contact::bernstein {

constexpr Real kUnitRoundoff = std::numeric_limits<Real>::epsilon() / 2;  // 2^-53

// The cubic on a time interval [l, r], in the Bernstein basis of that interval:
// f(l + s (r - l)) = sum_k b[k] C(3,k) s^k (1-s)^(3-k). Its values lie in the convex hull
// of the coefficients, which makes the sign tests conservative.
struct Interval {
    Real l, r;
    Real b[4];
};

// -1, 0 or +1: the sign of x when |x| exceeds its error bound, else 0 (unknown).
inline int certainSign(Real x, Real bound) { return x > bound ? 1 : (x < -bound ? -1 : 0); }

inline bool noRootIn(const Real b[4], Real bound) {
    return (b[0] > bound && b[1] > bound && b[2] > bound && b[3] > bound) ||
           (b[0] < -bound && b[1] < -bound && b[2] < -bound && b[3] < -bound);
}

// De Casteljau at s: the value of the Bernstein cubic, and the coefficients of both halves.
inline Real deCasteljau(const Real b[4], Real s, Real left[4], Real right[4]) {
    const Real q = 1 - s;
    const Real b01 = q * b[0] + s * b[1], b12 = q * b[1] + s * b[2], b23 = q * b[2] + s * b[3];
    const Real b012 = q * b01 + s * b12, b123 = q * b12 + s * b23;
    const Real mid = q * b012 + s * b123;
    left[0] = b[0], left[1] = b01, left[2] = b012, left[3] = mid;
    right[0] = mid, right[1] = b123, right[2] = b23, right[3] = b[3];
    return mid;
}

// The value and derivative (in s) of the Bernstein cubic at s, through its power form
// c0 + c1 s + c2 s^2 + c3 s^3, which degrades by itself to a quadratic or a line when the
// leading coefficients vanish (Newton then solves the lower-degree equation).
struct PowerCubic {
    Real c0, c1, c2, c3;
    explicit PowerCubic(const Real b[4])
        : c0(b[0]),
          c1(3 * (b[1] - b[0])),
          c2(3 * (b[2] - 2 * b[1] + b[0])),
          c3(b[3] - 3 * b[2] + 3 * b[1] - b[0]) {}
    Real value(Real s) const { return ((c3 * s + c2) * s + c1) * s + c0; }
    Real slope(Real s) const { return (3 * c3 * s + 2 * c2) * s + c1; }
};

// The value of the Bernstein cubic at s (stable: a convex combination of the coefficients).
inline Real bernsteinValue(const Real b[4], Real s) {
    Real left[4], right[4];
    return deCasteljau(b, s, left, right);
}

// The Bernstein coefficients on [0, 1] of det(e1(t), e2(t), e3(t)), each e linear in t
// (e[0] at t = 0, e[1] at t = 1): the determinant is linear in each argument, so the
// coefficients are averages of the eight determinants that mix start and end vectors.
// Also the error bound of every computed coefficient: |det(x, y, z)| <= |x|_1 |y|_1 |z|_1,
// and each computed determinant is within 16 u of that product (the differences and the
// products each round once); the halvings of de Casteljau add at most 3 u of it per level.
// `magnitude` receives that product.
inline void tripleProductCoefficients(const Vec3 e1[2], const Vec3 e2[2], const Vec3 e3[2],
                                      Real b[4], Real* coeff_bound, Real* magnitude) {
    const Vec3 x00 = e2[0].cross(e3[0]), x01 = e2[0].cross(e3[1]);
    const Vec3 x10 = e2[1].cross(e3[0]), x11 = e2[1].cross(e3[1]);
    b[0] = e1[0].dot(x00);
    b[1] = (e1[1].dot(x00) + e1[0].dot(x10) + e1[0].dot(x01)) / 3;
    b[2] = (e1[1].dot(x10) + e1[1].dot(x01) + e1[0].dot(x11)) / 3;
    b[3] = e1[1].dot(x11);
    auto norm1 = [](const Vec3& x) { return x.cwiseAbs().sum(); };
    *magnitude = std::max(norm1(e1[0]), norm1(e1[1])) * std::max(norm1(e2[0]), norm1(e2[1])) *
                 std::max(norm1(e3[0]), norm1(e3[1]));
    *coeff_bound = 256 * kUnitRoundoff * *magnitude + 16 * std::numeric_limits<Real>::denorm_min();
}

// Where the Bernstein coefficients of an interval certify exactly one simple root
// (one certain sign change, Descartes' rule for the Bernstein basis), Newton's method
// on the cubic finds it and two certified sign evaluations bracket it in a small
// interval [*lo, *hi] of times. False when the bracket cannot be certified (the cubic is
// too flat there); the caller then splits the interval instead.
inline bool bracketSingleRoot(const Interval& iv, Real coeff_bound, Real eval_bound, Real width,
                              Real* lo, Real* hi, Real* root) {
    int signs[4];
    for (int k = 0; k < 4; ++k) {
        signs[k] = certainSign(iv.b[k], coeff_bound);
        if (signs[k] == 0) return false;
    }
    int changes = 0;
    for (int k = 0; k < 3; ++k) changes += signs[k] != signs[k + 1];
    if (changes != 1) return false;

    const PowerCubic f(iv.b);
    const Real len = iv.r - iv.l;
    // Safeguarded Newton in the local parameter s: the bracket [sl, sr] keeps f(sl) of the
    // sign of b[0] and f(sr) of the sign of b[3].
    Real sl = 0, sr = 1;
    Real s = iv.b[0] / (iv.b[0] - iv.b[3]);  // the chord's root
    for (int it = 0; it < 12; ++it) {
        const Real fs = f.value(s);
        if (fs == 0) break;  // on the root (as far as rounding tells)
        if ((fs > 0) == (signs[0] > 0))
            sl = s;
        else
            sr = s;
        const Real d = f.slope(s);
        Real next = d != 0 ? s - fs / d : 0.5 * (sl + sr);
        if (!(next > sl && next < sr)) next = 0.5 * (sl + sr);
        const bool converged = std::abs(next - s) * len < 0.25 * width;
        s = next;
        if (converged) break;
    }
    const Real t = iv.l + s * len;
    const Real tl = std::max(iv.l, t - 0.5 * width), tr = std::min(iv.r, t + 0.5 * width);
    const Real fl = tl == iv.l ? iv.b[0] : bernsteinValue(iv.b, (tl - iv.l) / len);
    const Real fr = tr == iv.r ? iv.b[3] : bernsteinValue(iv.b, (tr - iv.l) / len);
    if (certainSign(fl, eval_bound) != signs[0] || certainSign(fr, eval_bound) != signs[3])
        return false;
    *lo = tl, *hi = tr, *root = t;
    return true;
}

// Depth-first over halves of [0, 1], earliest first, so that the first interval that may
// hold a contact gives the time of impact. may_touch(l, r): whether the features may touch
// at some time of [l, r] (never false for an interval holding a contact); fill(t,
// estimate): records a hit at time of impact t, the best estimate of the contact time
// being `estimate`. Returns whether a hit was recorded.
template <class MayTouch, class Fill>
bool searchRoots(const Interval& root, Real coeff_bound, Real eval_bound, Real width,
                 int max_intervals, MayTouch&& may_touch, Fill&& fill) {
    constexpr int kStack = 64;
    Interval stack[kStack];
    int top = 0;
    stack[top++] = root;
    int examined = 0;
    while (top > 0) {
        const Interval iv = stack[--top];
        if (noRootIn(iv.b, coeff_bound)) continue;
        Real lo, hi, estimate;
        if (iv.r - iv.l > width &&
            bracketSingleRoot(iv, coeff_bound, eval_bound, width, &lo, &hi, &estimate)) {
            // The one root of this interval lies in [lo, hi]; the rest holds none.
            if (may_touch(lo, hi)) {
                fill(lo, estimate);
                return true;
            }
            continue;
        }
        if (!may_touch(iv.l, iv.r)) continue;
        if (iv.r - iv.l <= width || ++examined > max_intervals || top + 2 > kStack) {
            fill(iv.l, 0.5 * (iv.l + iv.r));
            return true;
        }
        Interval left{iv.l, 0.5 * (iv.l + iv.r), {}}, right{left.r, iv.r, {}};
        deCasteljau(iv.b, 0.5, left.b, right.b);
        stack[top++] = right;
        stack[top++] = left;
    }
    return false;
}

}  // namespace tomato::contact::bernstein
