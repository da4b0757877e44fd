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
                for (int a = 0; a < 3; ++a) {
                    Vec3 n = Vec3::Zero();
                    n[a] = 1;
                    planes_.push_back({b.min, n, b.name});
                    planes_.push_back({b.max, -n, b.name});
                }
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
    return moved;
}

const std::string* WallSet::violated(const Vec3& x) const {
    for (const Plane& p : planes_)
        if (p.normal.dot(x - p.point) < 0) return &p.owner;
    for (const Solid& s : solids_) {
        Vec3 n;
        if (distanceOutside(s.box, x, n) < 0) return &s.owner;
    }
    return nullptr;
}

WallField::WallField(const WallSet* walls, Real h, Real spacing, Real mass,
                     const std::function<Real(Real)>& W, const std::function<Real(Real)>& dW)
    : walls_(walls), h_(h) {
    constexpr int kSamples = 256;
    inv_step_ = kSamples / h;
    rho_.assign(kSamples + 1, 0);
    grad_.assign(kSamples + 1, 0);
    const int lateral = int(std::ceil(h / spacing));
    for (int t = 0; t <= kSamples; ++t) {
        const Real d = h * t / kSamples;
        Real rho = 0, g = 0;
        // Mirror layers at depths s/2, 3s/2, ... behind the wall: a particle at d = s/2
        // then sees exactly the full lattice a block emitter creates.
        for (int layer = 0;; ++layer) {
            const Real z = d + spacing * (Real(0.5) + layer);
            if (z >= h) break;
            for (int a = -lateral; a <= lateral; ++a)
                for (int b = -lateral; b <= lateral; ++b) {
                    const Real r = std::sqrt(z * z + spacing * spacing * Real(a * a + b * b));
                    if (r >= h) continue;
                    rho += W(r);
                    g += dW(r) * z / r;  // component along the wall normal
                }
        }
        rho_[t] = mass * rho;
        grad_[t] = mass * g;  // <= 0: the gradient points into the wall
    }
}

void WallField::add(const Vec3& x, Real& rho, Vec3& grad) const {
    if (empty()) return;
    walls_->forEachNear(x, h_, [&](Real d, const Vec3& n) {
        const Real u = std::max<Real>(d, 0) * inv_step_;
        const std::size_t i = std::min<std::size_t>(std::size_t(u), rho_.size() - 2);
        const Real f = std::min<Real>(u - Real(i), 1);
        rho += (1 - f) * rho_[i] + f * rho_[i + 1];
        grad += ((1 - f) * grad_[i] + f * grad_[i + 1]) * n;
    });
}

}  // namespace tomato::fluid
