#include "fluid/walls.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tomato::fluid {

WallSet::WallSet(const std::vector<Boundary>& boundaries) {
    for (const Boundary& b : boundaries) {
        if (b.kind == Boundary::Kind::Plane) {
            planes_.push_back({b.point, b.normal.normalized(), b.name});
        } else if (b.kind == Boundary::Kind::Box) {
            AABB box{b.min, b.max};
            if (b.inside) {
                tanks_.push_back({box, b.name});
            } else {
                solids_.push_back({box, b.name});
            }
        }
    }
}

Real WallSet::distanceOutside(const AABB& b, const Vec3& x, Vec3& n) {
    const Vec3 c = x.cwiseMax(b.min).cwiseMin(b.max);
    const Vec3 dv = x - c;
    const Real d = dv.norm();
    if (d > 0) {
        n = dv / d;
        return d;
    }
    // Inside: nearest face.
    Real best = std::numeric_limits<Real>::infinity();
    for (int a = 0; a < 3; ++a) {
        const Real lo = x[a] - b.min[a], hi = b.max[a] - x[a];
        if (lo < best) best = lo, n = -Vec3::Unit(a);
        if (hi < best) best = hi, n = Vec3::Unit(a);
    }
    return -best;
}

bool WallSet::clamp(Vec3& x, Vec3& v, Real dmin) const {
    bool moved = false;
    auto fix = [&](Real d, const Vec3& n) {
        if (d >= dmin) return;
        x += (dmin - d) * n;
        const Real vn = v.dot(n);
        if (vn < 0) v -= vn * n;
        moved = true;
    };
    for (const Plane& p : planes_) fix(p.normal.dot(x - p.point), p.normal);
    for (const Solid& s : solids_) {
        Vec3 n;
        const Real d = distanceOutside(s.box, x, n);
        fix(d, n);
    }
    for (const Solid& t : tanks_)
        for (int a = 0; a < 3; ++a) {
            fix(x[a] - t.box.min[a], Vec3::Unit(a));
            fix(t.box.max[a] - x[a], -Vec3::Unit(a));
        }
    return moved;
}

void WallSet::damp(const Vec3& x, Vec3& v, Real range, Real rate) const {
    auto one = [&](Real d, const Vec3& n) {
        if (d >= range) return;
        const Real w = (1 - std::max<Real>(d, 0) / range);
        const Vec3 vt = v - v.dot(n) * n;
        v -= (1 - 1 / (1 + rate * w * w)) * vt;
    };
    forEachNear(x, range, one);
    for (const Solid& t : tanks_)
        for (int a = 0; a < 3; ++a) {
            one(x[a] - t.box.min[a], Vec3::Unit(a));
            one(t.box.max[a] - x[a], -Vec3::Unit(a));
        }
}

const std::string* WallSet::violated(const Vec3& x) const {
    for (const Plane& p : planes_)
        if (p.normal.dot(x - p.point) < 0) return &p.owner;
    for (const Solid& s : solids_) {
        Vec3 n;
        if (distanceOutside(s.box, x, n) < 0) return &s.owner;
    }
    for (const Solid& t : tanks_)
        if (!t.box.contains(x)) return &t.owner;
    return nullptr;
}

namespace {

// Lattice sum behind k = 1..3 orthogonal walls at distances d[0..k-1]: mirror layers at
// depths s/2, 3s/2, ... behind each wall, lattice offsets a*s along free axes. Returns
// the density sum and the gradient component along the first wall's normal.
Real mirrorSum(int k, const Real* d, Real h, Real s, const std::function<Real(Real)>& W,
               const std::function<Real(Real)>& dW, Real& g0) {
    const int m = int(std::ceil(h / s));
    Real rho = 0;
    g0 = 0;
    // Along each axis: wall axes use layers n >= 0 at z = d + s (n + 1/2); free axes a*s.
    auto coord = [&](int axis, int idx, Real& z) {
        if (axis < k) {
            if (idx < 0) return false;
            z = d[axis] + s * (Real(0.5) + idx);
        } else {
            z = s * idx;
        }
        return std::abs(z) < h;
    };
    for (int i = -m; i <= m; ++i) {
        Real z0;
        if (!coord(0, i, z0)) continue;
        for (int j = -m; j <= m; ++j) {
            Real z1;
            if (!coord(1, j, z1)) continue;
            for (int l = -m; l <= m; ++l) {
                Real z2;
                if (!coord(2, l, z2)) continue;
                const Real r = std::sqrt(z0 * z0 + z1 * z1 + z2 * z2);
                if (r >= h) continue;
                rho += W(r);
                g0 += dW(r) * z0 / r;
            }
        }
    }
    return rho;
}

}  // namespace

WallField::WallField(const WallSet* walls, Real h, Real spacing, Real mass,
                     const std::function<Real(Real)>& W, const std::function<Real(Real)>& dW)
    : walls_(walls), h_(h) {
    constexpr int kSamples = 256;
    inv_step_ = kSamples / h;
    rho_.assign(kSamples + 1, 0);
    grad_.assign(kSamples + 1, 0);
    for (int t = 0; t <= kSamples; ++t) {
        const Real d[1] = {h * t / kSamples};
        Real g;
        rho_[t] = mass * mirrorSum(1, d, h, spacing, W, dW, g);
        grad_[t] = mass * g;  // <= 0: the gradient points into the wall
    }
    n2_ = 48, n3_ = 20;
    rho2_.assign((n2_ + 1) * (n2_ + 1), 0), grad2_.assign(rho2_.size(), 0);
    for (int a = 0; a <= n2_; ++a)
        for (int b = 0; b <= n2_; ++b) {
            const Real d[2] = {h * a / n2_, h * b / n2_};
            Real g;
            rho2_[a * (n2_ + 1) + b] = mass * mirrorSum(2, d, h, spacing, W, dW, g);
            grad2_[a * (n2_ + 1) + b] = mass * g;
        }
    rho3_.assign((n3_ + 1) * (n3_ + 1) * (n3_ + 1), 0), grad3_.assign(rho3_.size(), 0);
    for (int a = 0; a <= n3_; ++a)
        for (int b = 0; b <= n3_; ++b)
            for (int e = 0; e <= n3_; ++e) {
                const Real d[3] = {h * a / n3_, h * b / n3_, h * e / n3_};
                Real g;
                const std::size_t k = (std::size_t(a) * (n3_ + 1) + b) * (n3_ + 1) + e;
                rho3_[k] = mass * mirrorSum(3, d, h, spacing, W, dW, g);
                grad3_[k] = mass * g;
            }
}

Real WallField::half(Real d, Real& g) const {
    const Real u = std::max<Real>(d, 0) * inv_step_;
    const std::size_t i = std::min<std::size_t>(std::size_t(u), rho_.size() - 2);
    const Real f = std::min<Real>(u - Real(i), 1);
    g = (1 - f) * grad_[i] + f * grad_[i + 1];
    return (1 - f) * rho_[i] + f * rho_[i + 1];
}

namespace {
// Cell index and fraction of d on a grid of n intervals over [0, h].
inline void cellOf(Real d, Real h, int n, int& i, Real& f) {
    const Real u = std::clamp<Real>(d / h, 0, 1) * n;
    i = std::min(int(u), n - 1);
    f = u - i;
}
}  // namespace

Real WallField::quarter(Real d1, Real d2, Real& g1, Real& g2) const {
    int i, j;
    Real fi, fj;
    cellOf(d1, h_, n2_, i, fi);
    cellOf(d2, h_, n2_, j, fj);
    const int w = n2_ + 1;
    auto lerp2 = [&](const std::vector<Real>& t, int a, Real fa, int b, Real fb) {
        return (1 - fa) * ((1 - fb) * t[a * w + b] + fb * t[a * w + b + 1]) +
               fa * ((1 - fb) * t[(a + 1) * w + b] + fb * t[(a + 1) * w + b + 1]);
    };
    g1 = lerp2(grad2_, i, fi, j, fj);
    g2 = lerp2(grad2_, j, fj, i, fi);  // symmetric table: swap the roles
    return lerp2(rho2_, i, fi, j, fj);
}

Real WallField::octant(const Real d[3], Real g[3]) const {
    int c[3];
    Real f[3];
    for (int a = 0; a < 3; ++a) cellOf(d[a], h_, n3_, c[a], f[a]);
    const int w = n3_ + 1;
    auto lerp3 = [&](const std::vector<Real>& t, int x, int y, int z) {
        Real r = 0;
        for (int dx = 0; dx < 2; ++dx)
            for (int dy = 0; dy < 2; ++dy)
                for (int dz = 0; dz < 2; ++dz) {
                    const Real wgt =
                        (dx ? f[x] : 1 - f[x]) * (dy ? f[y] : 1 - f[y]) * (dz ? f[z] : 1 - f[z]);
                    r += wgt * t[(std::size_t(c[x] + dx) * w + (c[y] + dy)) * w + (c[z] + dz)];
                }
        return r;
    };
    g[0] = lerp3(grad3_, 0, 1, 2);
    g[1] = lerp3(grad3_, 1, 0, 2);
    g[2] = lerp3(grad3_, 2, 0, 1);
    return lerp3(rho3_, 0, 1, 2);
}

void WallField::add(const Vec3& x, Real& rho, Vec3& grad) const {
    if (empty()) return;
    walls_->forEachNear(x, h_, [&](Real d, const Vec3& n) {
        Real g;
        rho += half(d, g);
        grad += g * n;
    });
    // Tanks: the solid is the union of the half-spaces behind the near faces; count
    // each edge and corner once by inclusion-exclusion.
    walls_->forEachTank(x, h_, [&](const Real* d, const int* sign, Real range) {
        int near[3], k = 0;
        for (int a = 0; a < 3; ++a)
            if (d[a] < range) near[k++] = a;
        Real g[3] = {0, 0, 0};  // along each axis' inward normal
        for (int p = 0; p < k; ++p) {
            Real gp;
            rho += half(d[near[p]], gp);
            g[near[p]] += gp;
        }
        for (int p = 0; p < k; ++p)
            for (int q = p + 1; q < k; ++q) {
                Real g1, g2;
                rho -= quarter(d[near[p]], d[near[q]], g1, g2);
                g[near[p]] -= g1, g[near[q]] -= g2;
            }
        if (k == 3) {
            Real g3[3];
            rho += octant(d, g3);
            for (int a = 0; a < 3; ++a) g[a] += g3[a];
        }
        for (int a = 0; a < 3; ++a) grad[a] += g[a] * sign[a];
    });
}

}  // namespace tomato::fluid
