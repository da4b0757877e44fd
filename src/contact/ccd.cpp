#include "contact/ccd.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "contact/point_triangle.h"

namespace tomato::contact {

namespace {

constexpr Real kUnitRoundoff = std::numeric_limits<Real>::epsilon() / 2;  // 2^-53

// The cubic f of eq. 6.9 on a time interval [l, r], in the Bernstein basis of that
// interval: f(l + s (r - l)) = sum_k b[k] C(3,k) s^k (1-s)^(3-k). Its values lie in the
// convex hull of the coefficients, which makes the sign tests conservative.
struct Interval {
    Real l, r;
    Real b[4];
};

// -1, 0 or +1: the sign of x when |x| exceeds its error bound, else 0 (unknown).
int certainSign(Real x, Real bound) { return x > bound ? 1 : (x < -bound ? -1 : 0); }

bool noRootIn(const Real b[4], Real bound) {
    return (b[0] > bound && b[1] > bound && b[2] > bound && b[3] > bound) ||
           (b[0] < -bound && b[1] < -bound && b[2] < -bound && b[3] < -bound);
}

// De Casteljau at s: the value of the Bernstein cubic, and the coefficients of both halves.
Real deCasteljau(const Real b[4], Real s, Real left[4], Real right[4]) {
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
Real bernsteinValue(const Real b[4], Real s) {
    Real left[4], right[4];
    return deCasteljau(b, s, left, right);
}

struct Query {
    const VertexFaceMotion& m;
    Vec3 vp, va, vb, vc;  // displacements over the step
    Real lipschitz;       // bound on |d/dt distance(point, triangle)|
    Real tolerance;       // eq. 6.11's enlargement plus rounding, as a distance
    Real coeff_bound;     // error bound of every computed Bernstein coefficient
    Real eval_bound;      // error bound of a computed value of f

    // Whether the point may touch the triangle at some time of [l, r]: the distance at
    // the middle of the interval, less what the points can move in half of it, against
    // the tolerance. Never false for an interval that holds a contact.
    bool mayTouch(Real l, Real r) const {
        const Real tm = 0.5 * (l + r);
        const Vec3 p = m.p0 + tm * vp, a = m.a0 + tm * va, b = m.b0 + tm * vb, c = m.c0 + tm * vc;
        const Real reach = 0.5 * (r - l) * lipschitz + tolerance;
        return squaredDistanceToTriangle(p, a, b, c) <= reach * reach;
    }

    // The hit at time of impact t; the barycentric coordinates are those at `contact`,
    // the best estimate of the contact time (t is never later, by up to the resolution),
    // so that a contact on an edge or a vertex is seen there (fig. 6.3).
    void fill(Real t, Real contact, VertexFaceHit* hit) const {
        if (!hit) return;
        const Real s = contact;
        const Vec3 p = m.p0 + s * vp, a = m.a0 + s * va, b = m.b0 + s * vb, c = m.c0 + s * vc;
        const TrianglePoint q = closestPointOnTriangle(p, a, b, c);
        *hit = {t, q.u, q.v, q.w};
    }
};

// Where the Bernstein coefficients of an interval certify exactly one simple root
// (one certain sign change, Descartes' rule for the Bernstein basis), Newton's method
// on the cubic finds it and two certified sign evaluations bracket it in a small
// interval [*lo, *hi] of times. False when the bracket cannot be certified (the cubic is
// too flat there); the caller then splits the interval instead.
bool bracketSingleRoot(const Interval& iv, const Query& q, Real width, Real* lo, Real* hi,
                       Real* root) {
    int signs[4];
    for (int k = 0; k < 4; ++k) {
        signs[k] = certainSign(iv.b[k], q.coeff_bound);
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
    if (certainSign(fl, q.eval_bound) != signs[0] || certainSign(fr, q.eval_bound) != signs[3])
        return false;
    *lo = tl, *hi = tr, *root = t;
    return true;
}

}  // namespace

bool vertexFaceCcd(const VertexFaceMotion& m, const CcdSettings& settings, VertexFaceHit* hit) {
    // Box filter: the point's path against the box of the triangle's two positions, which
    // holds the triangle at every time (convex hull), enlarged by the tolerance.
    const Vec3 tri_lo =
        m.a0.cwiseMin(m.b0).cwiseMin(m.c0).cwiseMin(m.a1.cwiseMin(m.b1).cwiseMin(m.c1));
    const Vec3 tri_hi =
        m.a0.cwiseMax(m.b0).cwiseMax(m.c0).cwiseMax(m.a1.cwiseMax(m.b1).cwiseMax(m.c1));
    const Vec3 p_lo = m.p0.cwiseMin(m.p1), p_hi = m.p0.cwiseMax(m.p1);
    const Real scale = std::max({tri_lo.cwiseAbs().maxCoeff(), tri_hi.cwiseAbs().maxCoeff(),
                                 p_lo.cwiseAbs().maxCoeff(), p_hi.cwiseAbs().maxCoeff()});
    const Real size = (tri_hi - tri_lo).maxCoeff();
    // Rounding of the positions interpolated in time and of the distance computed from
    // them, a few hundred units in the last place of the coordinates; the smallest
    // normal number keeps it positive at the origin.
    const Real rounding = 4096 * kUnitRoundoff * scale + std::numeric_limits<Real>::min();
    const Real tolerance = settings.eps * size + rounding;
    if ((p_lo.array() > tri_hi.array() + tolerance).any() ||
        (p_hi.array() < tri_lo.array() - tolerance).any())
        return false;

    // Eq. 6.9: f(t) = det(e1(t), e2(t), e3(t)) with e1 = b - a, e2 = c - a, e3 = p - a,
    // each linear in t. Expanding the determinant, which is linear in each argument,
    // gives the Bernstein coefficients on [0, 1] as averages of the eight determinants
    // that mix start and end vectors; b[0] and b[3] are eq. 6.1's start and end signed
    // distances, b[1] and b[2] the mixed ones.
    const Vec3 e1[2] = {m.b0 - m.a0, m.b1 - m.a1};
    const Vec3 e2[2] = {m.c0 - m.a0, m.c1 - m.a1};
    const Vec3 e3[2] = {m.p0 - m.a0, m.p1 - m.a1};
    const Vec3 x00 = e2[0].cross(e3[0]), x01 = e2[0].cross(e3[1]);
    const Vec3 x10 = e2[1].cross(e3[0]), x11 = e2[1].cross(e3[1]);
    Interval root{0, 1, {}};
    root.b[0] = e1[0].dot(x00);
    root.b[1] = (e1[1].dot(x00) + e1[0].dot(x10) + e1[0].dot(x01)) / 3;
    root.b[2] = (e1[1].dot(x10) + e1[1].dot(x01) + e1[0].dot(x11)) / 3;
    root.b[3] = e1[1].dot(x11);
    // |det(x, y, z)| <= |x|_1 |y|_1 |z|_1, and each computed determinant is within
    // 16 u of that product (the differences and the products each round once); the
    // halvings of de Casteljau add at most 3 u of it per level.
    auto norm1 = [](const Vec3& x) { return x.cwiseAbs().sum(); };
    const Real magnitude = std::max(norm1(e1[0]), norm1(e1[1])) *
                           std::max(norm1(e2[0]), norm1(e2[1])) *
                           std::max(norm1(e3[0]), norm1(e3[1]));
    const Real coeff_bound =
        256 * kUnitRoundoff * magnitude + 16 * std::numeric_limits<Real>::denorm_min();
    if (noRootIn(root.b, coeff_bound)) return false;

    Query q{m,           m.p1 - m.p0, m.a1 - m.a0,
            m.b1 - m.b0, m.c1 - m.c0, 0,
            tolerance,   coeff_bound, coeff_bound + 16 * kUnitRoundoff * magnitude};
    // The distance is unchanged by a common translation, so only the motions relative to
    // the triangle's mean motion count.
    const Vec3 mean = (q.va + q.vb + q.vc) / 3;
    q.lipschitz = ((q.vp - mean).norm() +
                   std::max({(q.va - mean).norm(), (q.vb - mean).norm(), (q.vc - mean).norm()})) *
                  (1 + 1e-12);

    // Depth-first over halves, earliest first, so the first interval that may hold a
    // contact gives the time of impact.
    const Real width = settings.time_resolution;
    constexpr int kStack = 64;
    Interval stack[kStack];
    int top = 0;
    stack[top++] = root;
    int examined = 0;
    while (top > 0) {
        const Interval iv = stack[--top];
        if (noRootIn(iv.b, coeff_bound)) continue;
        Real lo, hi, estimate;
        if (iv.r - iv.l > width && bracketSingleRoot(iv, q, width, &lo, &hi, &estimate)) {
            // The one root of this interval lies in [lo, hi]; the rest holds none.
            if (q.mayTouch(lo, hi)) {
                q.fill(lo, estimate, hit);
                return true;
            }
            continue;
        }
        if (!q.mayTouch(iv.l, iv.r)) continue;
        if (iv.r - iv.l <= width || ++examined > settings.max_intervals || top + 2 > kStack) {
            q.fill(iv.l, 0.5 * (iv.l + iv.r), hit);
            return true;
        }
        Interval left{iv.l, 0.5 * (iv.l + iv.r), {}}, right{left.r, iv.r, {}};
        deCasteljau(iv.b, 0.5, left.b, right.b);
        stack[top++] = right;
        stack[top++] = left;
    }
    return false;
}

bool vertexFaceCcd(const VertexFaceMotion& m, Real eps, VertexFaceHit* hit) {
    CcdSettings settings;
    settings.eps = eps;
    return vertexFaceCcd(m, settings, hit);
}

}  // namespace tomato::contact
