#pragma once
// The exact reference of the vertex–face CCD tests: whether a point touches a triangle
// at some time of [0, 1], all four moving linearly, decided in rational arithmetic (GMP)
// on the double inputs. No rounding anywhere: roots of the polynomials involved are
// isolated with Sturm sequences and signs at them decided with gcds and refinement.
//
// With e1 = b - a, e2 = c - a, n = e1 x e2 and f = n . (p - a) (eq. 6.9), the point is in
// the triangle's plane exactly at the roots of f. There it is inside when the three
// areas g_a = n . ((b-p) x (c-p)), g_b, g_c are >= 0 (they are |n|^2 times the
// barycentric coordinates), or, where n = 0 (a degenerate triangle), when it lies on one
// of the three edges. When f vanishes identically (coplanar motion), the first time of
// contact is 0 or a root of one of the g's, so those candidates are tested.
#include <gmpxx.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "contact/ccd.h"

namespace tomato::exact {

using Q = mpq_class;

// A polynomial in t with rational coefficients, c[k] of t^k, no trailing zeros.
struct Poly {
    std::vector<Q> c;
    Poly() = default;
    explicit Poly(std::vector<Q> coeffs) : c(std::move(coeffs)) { trim(); }
    void trim() {
        while (!c.empty() && sgn(c.back()) == 0) c.pop_back();
    }
    bool zero() const { return c.empty(); }
    int degree() const { return static_cast<int>(c.size()) - 1; }
    Q operator()(const Q& t) const {
        Q v = 0;
        for (std::size_t k = c.size(); k-- > 0;) v = v * t + c[k];
        return v;
    }
};

inline Poly operator+(const Poly& a, const Poly& b) {
    std::vector<Q> c(std::max(a.c.size(), b.c.size()));
    for (std::size_t k = 0; k < a.c.size(); ++k) c[k] += a.c[k];
    for (std::size_t k = 0; k < b.c.size(); ++k) c[k] += b.c[k];
    return Poly(std::move(c));
}
inline Poly operator-(const Poly& a) {
    Poly r = a;
    for (Q& x : r.c) x = -x;
    return r;
}
inline Poly operator-(const Poly& a, const Poly& b) { return a + (-b); }
inline Poly operator*(const Poly& a, const Poly& b) {
    if (a.zero() || b.zero()) return {};
    std::vector<Q> c(a.c.size() + b.c.size() - 1);
    for (std::size_t i = 0; i < a.c.size(); ++i)
        for (std::size_t j = 0; j < b.c.size(); ++j) c[i + j] += a.c[i] * b.c[j];
    return Poly(std::move(c));
}
inline Poly derivative(const Poly& a) {
    std::vector<Q> c;
    for (std::size_t k = 1; k < a.c.size(); ++k) c.push_back(a.c[k] * static_cast<long>(k));
    return Poly(std::move(c));
}
// Remainder of a by b (b not zero).
inline Poly remainder(Poly a, const Poly& b) {
    while (!a.zero() && a.degree() >= b.degree()) {
        const Q f = a.c.back() / b.c.back();
        const int shift = a.degree() - b.degree();
        for (std::size_t k = 0; k < b.c.size(); ++k) a.c[k + shift] -= f * b.c[k];
        a.c.pop_back();  // cancelled exactly
        a.trim();
    }
    return a;
}
inline Poly quotient(Poly a, const Poly& b) {
    if (a.degree() < b.degree()) return {};
    std::vector<Q> q(a.degree() - b.degree() + 1);
    while (!a.zero() && a.degree() >= b.degree()) {
        const Q f = a.c.back() / b.c.back();
        const int shift = a.degree() - b.degree();
        q[shift] = f;
        for (std::size_t k = 0; k < b.c.size(); ++k) a.c[k + shift] -= f * b.c[k];
        a.c.pop_back();
        a.trim();
    }
    return Poly(std::move(q));
}
inline Poly monic(Poly a) {
    if (a.zero()) return a;
    const Q lead = a.c.back();
    for (Q& x : a.c) x /= lead;
    return a;
}
inline Poly gcd(Poly a, Poly b) {
    while (!b.zero()) {
        Poly r = remainder(a, b);
        a = std::move(b);
        b = std::move(r);
    }
    return monic(a);
}
// The same roots, each simple.
inline Poly squarefree(const Poly& a) {
    if (a.degree() <= 1) return a;
    return quotient(a, gcd(a, derivative(a)));
}

// Sturm sequence of a squarefree polynomial: number of distinct roots in (lo, hi].
class Sturm {
  public:
    explicit Sturm(const Poly& p) {
        chain_.push_back(p);
        if (p.degree() <= 0) return;
        chain_.push_back(derivative(p));
        while (chain_.back().degree() > 0) {
            Poly r = -remainder(chain_[chain_.size() - 2], chain_.back());
            if (r.zero()) break;
            chain_.push_back(std::move(r));
        }
    }
    int rootsIn(const Q& lo, const Q& hi) const { return variations(lo) - variations(hi); }

  private:
    int variations(const Q& t) const {
        int v = 0, last = 0;
        for (const Poly& p : chain_) {
            const int s = sgn(p(t));
            if (s == 0) continue;
            if (last != 0 && s != last) ++v;
            last = s;
        }
        return v;
    }
    std::vector<Poly> chain_;
};

// A real algebraic number: the one root of the squarefree `poly` in the open interval
// (lo, hi), or the rational lo when exact.
struct Root {
    Poly poly;
    Q lo, hi;
    bool exact = false;
};

// The roots of p (not zero) in [0, 1], each isolated; an inexact root's interval has
// no root of its polynomial at either end.
inline std::vector<Root> rootsInUnitInterval(const Poly& p) {
    std::vector<Root> roots;
    const Poly sf = squarefree(p);
    if (sf.degree() <= 0) return roots;
    const Sturm sturm(sf);
    if (sgn(sf(Q(0))) == 0) roots.push_back({sf, Q(0), Q(0), true});
    std::vector<std::pair<Q, Q>> todo{{Q(0), Q(1)}};
    while (!todo.empty()) {
        auto [lo, hi] = todo.back();
        todo.pop_back();
        const int k = sturm.rootsIn(lo, hi);  // in (lo, hi]
        if (k == 0) continue;
        if (k > 1) {
            const Q mid = (lo + hi) / 2;
            todo.push_back({mid, hi});
            todo.push_back({lo, mid});
            continue;
        }
        if (sgn(sf(hi)) == 0) {
            roots.push_back({sf, hi, hi, true});
            continue;
        }
        bool exact = false;
        while (sgn(sf(lo)) == 0) {  // lo is another root: move it off, keeping the one root
            const Q mid = (lo + hi) / 2;
            if (sgn(sf(mid)) == 0) {
                roots.push_back({sf, mid, mid, true});
                exact = true;
                break;
            }
            if (sturm.rootsIn(lo, mid) == 1)
                hi = mid;
            else
                lo = mid;
        }
        if (!exact) roots.push_back({sf, lo, hi, false});
    }
    return roots;
}

// Sign of g at the root (refines the root's interval as needed).
inline int signAt(const Poly& g, Root& r) {
    if (g.zero()) return 0;
    if (r.exact) return sgn(g(r.lo));
    const int s_hi = sgn(r.poly(r.hi));
    // Fast path: bisect the root's interval until g's value at its middle exceeds what g
    // can change over half of it (|g'| <= the sum of |coefficients| of g' on [0, 1]).
    Q slope = 0;
    const Poly dg = derivative(g);
    for (const Q& x : dg.c) slope += abs(x);
    for (int it = 0; it < 80; ++it) {
        const Q mid = (r.lo + r.hi) / 2;
        const Q gm = g(mid);
        if (abs(gm) > slope * (r.hi - r.lo) / 2) return sgn(gm);
        const int s_mid = sgn(r.poly(mid));
        if (s_mid == 0) {
            r.lo = r.hi = mid;
            r.exact = true;
            return sgn(g(mid));
        }
        if (s_mid == s_hi)
            r.hi = mid;
        else
            r.lo = mid;
    }
    // g(root) is zero or tiny. The root is the only one of r.poly in (lo, hi), simple,
    // and neither end is a root: g vanishes there exactly when gcd(r.poly, g) changes
    // sign over the interval.
    const Poly h = gcd(r.poly, g);
    if (h.degree() >= 1 && sgn(h(r.lo)) * sgn(h(r.hi)) < 0) return 0;
    const Poly gs = squarefree(g);
    if (gs.degree() <= 0) return sgn(g(r.lo));
    const Sturm gsturm(gs);
    for (;;) {
        if (sgn(gs(r.lo)) != 0 && gsturm.rootsIn(r.lo, r.hi) == 0) return sgn(g(r.lo));
        const Q mid = (r.lo + r.hi) / 2;
        const int s_mid = sgn(r.poly(mid));
        if (s_mid == 0) {
            r.lo = r.hi = mid;
            r.exact = true;
            return sgn(g(mid));
        }
        if (s_mid == s_hi)
            r.hi = mid;
        else
            r.lo = mid;
    }
}

using PVec = std::array<Poly, 3>;

inline PVec linear(const Vec3& x0, const Vec3& x1) {
    PVec v;
    for (int i = 0; i < 3; ++i) v[i] = Poly({Q(x0[i]), Q(x1[i]) - Q(x0[i])});
    return v;
}
inline PVec operator-(const PVec& a, const PVec& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
inline PVec cross(const PVec& a, const PVec& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Poly dot(const PVec& a, const PVec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

class Oracle {
  public:
    explicit Oracle(const contact::VertexFaceMotion& m)
        : p_(linear(m.p0, m.p1)),
          a_(linear(m.a0, m.a1)),
          b_(linear(m.b0, m.b1)),
          c_(linear(m.c0, m.c1)) {
        n_ = cross(b_ - a_, c_ - a_);
        f_ = dot(n_, p_ - a_);
    }

    // Whether the point touches the (closed) triangle at some t in [0, 1].
    bool touches() {
        if (!f_.zero()) {
            // The Bernstein coefficients of f on [0, 1], exact: one strict sign, no root.
            Q c[4] = {0, 0, 0, 0};
            for (std::size_t k = 0; k < f_.c.size(); ++k) c[k] = f_.c[k];
            const Q b[4] = {c[0], c[0] + c[1] / 3, c[0] + (2 * c[1] + c[2]) / 3,
                            c[0] + c[1] + c[2] + c[3]};
            const int s = sgn(b[0]);
            if (s != 0 && sgn(b[1]) == s && sgn(b[2]) == s && sgn(b[3]) == s) return false;
            computeAreas();
            // One sign change between nonzero end values: one simple root in (0, 1)
            // (Descartes' rule in the Bernstein basis), isolated by [0, 1] itself.
            const int s3 = sgn(b[3]);
            int changes = 0;
            bool zeros = false;
            for (int k = 0; k < 4; ++k) zeros |= sgn(b[k]) == 0;
            for (int k = 0; k < 3; ++k) changes += sgn(b[k]) != sgn(b[k + 1]);
            if (!zeros && s != s3 && changes == 1) {
                Root r{f_, Q(0), Q(1), false};
                return insideAt(r);
            }
            for (Root& r : rootsInUnitInterval(f_))
                if (insideAt(r)) return true;
            return false;
        }
        computeAreas();
        if (nn_.zero()) throw std::logic_error("oracle: the triangle is degenerate all along");
        std::vector<Root> candidates{{Poly({Q(0), Q(1)}), Q(0), Q(0), true}};
        for (const Poly* g : {&ga_, &gb_, &gc_})
            if (!g->zero())
                for (Root& r : rootsInUnitInterval(*g)) candidates.push_back(r);
        for (Root& r : candidates)
            if (insideAt(r)) return true;
        return false;
    }

  private:
    void computeAreas() {
        nn_ = dot(n_, n_);
        ga_ = dot(n_, cross(b_ - p_, c_ - p_));
        gb_ = dot(n_, cross(c_ - p_, a_ - p_));
        gc_ = dot(n_, cross(a_ - p_, b_ - p_));
    }
    // At a root of f: the point is in the triangle's plane.
    bool insideAt(Root& r) {
        // A negative area rules the point out whatever |n|^2 is (it is >= 0).
        if (signAt(ga_, r) < 0 || signAt(gb_, r) < 0 || signAt(gc_, r) < 0) return false;
        if (signAt(nn_, r) > 0) return true;
        return onSegment(a_, b_, r) || onSegment(b_, c_, r) || onSegment(c_, a_, r);
    }
    bool onSegment(const PVec& x, const PVec& y, Root& r) {
        const PVec d = y - x, q = p_ - x;
        const PVec k = cross(d, q);
        for (const Poly& ki : k)
            if (signAt(ki, r) != 0) return false;
        const Poly along = dot(q, d);
        return signAt(along, r) >= 0 && signAt(dot(d, d) - along, r) >= 0;
    }

    PVec p_, a_, b_, c_, n_;
    Poly f_, nn_, ga_, gb_, gc_;
};

// The common case in integers, much faster than the rationals above: the coordinates,
// doubles, are scaled by one power of two to integers (signs of the homogeneous
// polynomials f, g are unchanged), times are dyadic m / 2^k, and a polynomial's sign at
// such a time is that of the integer sum_i c_i m^i 2^(k (d - i)). Decides the queries whose
// f has one simple root in (0, 1) (one sign change of its Bernstein coefficients) or none;
// says "undecided" for the others, which go to the general rational procedure.
class IntegerOracle {
  public:
    enum Answer { kNo = 0, kYes = 1, kUndecided = -1 };

    explicit IntegerOracle(const contact::VertexFaceMotion& m) {
        const Vec3* pts[8] = {&m.p0, &m.a0, &m.b0, &m.c0, &m.p1, &m.a1, &m.b1, &m.c1};
        exponent_ = 0;
        bool any = false;
        for (const Vec3* x : pts)
            for (int i = 0; i < 3; ++i)
                if ((*x)[i] != 0) {
                    int e;
                    std::frexp((*x)[i], &e);
                    exponent_ = any ? std::min(exponent_, e - 53) : e - 53;
                    any = true;
                }
        p_ = linear(m.p0, m.p1), a_ = linear(m.a0, m.a1), b_ = linear(m.b0, m.b1),
        c_ = linear(m.c0, m.c1);
        n_ = cross(b_ - a_, c_ - a_);
        f_ = dot(n_, p_ - a_);
    }

    Answer decide() {
        // 3 x the Bernstein coefficients of f on [0, 1].
        mpz_class c[4];
        for (int k = 0; k < f_.n && k < 4; ++k) c[k] = f_.c[k];
        const mpz_class b[4] = {3 * c[0], 3 * c[0] + c[1], 3 * c[0] + 2 * c[1] + c[2],
                                3 * (c[0] + c[1] + c[2] + c[3])};
        int sign[4], changes = 0;
        bool zero = false;
        for (int k = 0; k < 4; ++k) sign[k] = sgn(b[k]), zero |= sign[k] == 0;
        for (int k = 0; k < 3; ++k) changes += sign[k] != sign[k + 1];
        if (!zero && changes == 0) return kNo;
        if (zero || changes != 1) return kUndecided;
        s_hi_ = sign[3];
        lo_ = 0, hi_ = 1, level_ = 0, exact_ = false;
        const ZPoly areas[3] = {dot(n_, cross(b_ - p_, c_ - p_)), dot(n_, cross(c_ - p_, a_ - p_)),
                                dot(n_, cross(a_ - p_, b_ - p_))};
        bool all_positive = true;
        for (const ZPoly& g : areas) {
            const int s = signAtRoot(g);
            if (s == 2) return kUndecided;
            if (s < 0) return kNo;
            all_positive &= s > 0;
        }
        // All areas >= 0; > 0 means n != 0, so the point is inside. A zero area with a
        // degenerate triangle is left to the general procedure.
        if (all_positive) return kYes;
        const int s_nn = signAtRoot(dot(n_, n_));
        return s_nn > 0 ? kYes : kUndecided;
    }

  private:
    struct ZPoly {
        std::array<mpz_class, 5> c;
        int n = 0;  // coefficients used (degree + 1)
    };
    using ZVec = std::array<ZPoly, 3>;

    mpz_class integer(double x) const {
        if (x == 0) return 0;
        int e;
        const double mant = std::ldexp(std::frexp(x, &e), 53);
        mpz_class z(static_cast<long>(mant));
        mpz_mul_2exp(z.get_mpz_t(), z.get_mpz_t(), e - 53 - exponent_);
        return z;
    }
    ZVec linear(const Vec3& x0, const Vec3& x1) const {
        ZVec v;
        for (int i = 0; i < 3; ++i) {
            v[i].n = 2;
            v[i].c[0] = integer(x0[i]);
            v[i].c[1] = integer(x1[i]) - v[i].c[0];
        }
        return v;
    }
    static ZPoly sub(const ZPoly& a, const ZPoly& b) {
        ZPoly r;
        r.n = std::max(a.n, b.n);
        for (int k = 0; k < r.n; ++k) r.c[k] = a.c[k] - b.c[k];
        return r;
    }
    static ZPoly add(const ZPoly& a, const ZPoly& b) {
        ZPoly r;
        r.n = std::max(a.n, b.n);
        for (int k = 0; k < r.n; ++k) r.c[k] = a.c[k] + b.c[k];
        return r;
    }
    static ZPoly mul(const ZPoly& a, const ZPoly& b) {
        ZPoly r;
        r.n = a.n + b.n - 1;
        for (int i = 0; i < a.n; ++i)
            for (int j = 0; j < b.n; ++j) r.c[i + j] += a.c[i] * b.c[j];
        return r;
    }
    friend ZVec operator-(const ZVec& a, const ZVec& b) {
        return {sub(a[0], b[0]), sub(a[1], b[1]), sub(a[2], b[2])};
    }
    static ZVec cross(const ZVec& a, const ZVec& b) {
        return {sub(mul(a[1], b[2]), mul(a[2], b[1])), sub(mul(a[2], b[0]), mul(a[0], b[2])),
                sub(mul(a[0], b[1]), mul(a[1], b[0]))};
    }
    static ZPoly dot(const ZVec& a, const ZVec& b) {
        return add(add(mul(a[0], b[0]), mul(a[1], b[1])), mul(a[2], b[2]));
    }
    // sum_i c_i m^i 2^(k (d - i)), d = P.n - 1: 2^(k d) P(m / 2^k).
    static mpz_class homogeneous(const ZPoly& P, const mpz_class& m, unsigned long k) {
        if (P.n == 0) return 0;
        mpz_class v = P.c[P.n - 1], term;
        for (int i = P.n - 2, j = 1; i >= 0; --i, ++j) {
            v *= m;
            mpz_mul_2exp(term.get_mpz_t(), P.c[i].get_mpz_t(), k * j);
            v += term;
        }
        return v;
    }
    // Sign of g at the root of f in (lo, hi) / 2^level, bisecting until g's value at the
    // middle exceeds what g can change over half the interval; 2 when that fails.
    int signAtRoot(const ZPoly& g) {
        if (exact_) return sgn(homogeneous(g, lo_, level_));
        const int d = g.n - 1;
        if (d <= 0) return g.n == 0 ? 0 : sgn(g.c[0]);
        mpz_class slope = 0;  // >= |g'| on [0, 1]
        for (int i = 1; i < g.n; ++i) slope += i * abs(g.c[i]);
        mpz_class bound;
        for (int it = 0; it < 64; ++it) {
            const mpz_class mid = lo_ + hi_;
            const unsigned long k = level_ + 1;
            const mpz_class value = homogeneous(g, mid, k);
            bound = slope * (hi_ - lo_);
            mpz_mul_2exp(bound.get_mpz_t(), bound.get_mpz_t(), k * (d - 1));
            if (abs(value) > bound) return sgn(value);
            const int s_mid = sgn(homogeneous(f_, mid, k));
            lo_ *= 2, hi_ *= 2, level_ = k;
            if (s_mid == 0) {
                lo_ = hi_ = mid;
                exact_ = true;
                return sgn(value);
            }
            if (s_mid == s_hi_)
                hi_ = mid;
            else
                lo_ = mid;
        }
        return 2;
    }

    int exponent_ = 0;
    ZVec p_, a_, b_, c_, n_;
    ZPoly f_;
    int s_hi_ = 0;
    mpz_class lo_, hi_;
    unsigned long level_ = 0;
    bool exact_ = false;
};

// Exact filters first (the boxes, and the Bernstein coefficients of f, all exact), then
// the full decision.
inline bool touches(const contact::VertexFaceMotion& m) {
    for (int i = 0; i < 3; ++i) {
        const double plo = std::min(m.p0[i], m.p1[i]), phi = std::max(m.p0[i], m.p1[i]);
        const double tlo = std::min({m.a0[i], m.b0[i], m.c0[i], m.a1[i], m.b1[i], m.c1[i]});
        const double thi = std::max({m.a0[i], m.b0[i], m.c0[i], m.a1[i], m.b1[i], m.c1[i]});
        if (plo > thi || phi < tlo) return false;
    }
    IntegerOracle fast(m);
    const IntegerOracle::Answer a = fast.decide();
    if (a != IntegerOracle::kUndecided) return a == IntegerOracle::kYes;
    Oracle oracle(m);
    return oracle.touches();
}

}  // namespace tomato::exact
