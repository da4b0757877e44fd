#include "contact/leak_check.h"

#include <algorithm>
#include <cmath>

#include "core/aabb.h"

namespace tomato::contact {

namespace {

Real orient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p) {
    return (b - a).cross(c - a).dot(p - a);
}

std::uint64_t cellKey(std::int64_t x, std::int64_t y, std::int64_t z) {
    // Three 21-bit fields: coordinates wrap, which only merges far cells (tested anyway).
    const auto f = [](std::int64_t v) { return std::uint64_t(v) & ((std::uint64_t(1) << 21) - 1); };
    return f(x) | (f(y) << 21) | (f(z) << 42);
}

constexpr std::int64_t kMostCellsPerTriangle = 4096;

}  // namespace

bool pathCrossesTriangle(const Vec3& p0, const Vec3& p1, const Vec3& a0, const Vec3& b0,
                         const Vec3& c0, const Vec3& a1, const Vec3& b1, const Vec3& c1,
                         Vec3* where) {
    const auto at = [&](Real t, Vec3& p, Vec3& a, Vec3& b, Vec3& c) {
        p = p0 + t * (p1 - p0), a = a0 + t * (a1 - a0), b = b0 + t * (b1 - b0),
        c = c0 + t * (c1 - c0);
        return orient(a, b, c, p);
    };
    Vec3 p, a, b, c;
    const Real f0 = orient(a0, b0, c0, p0), f1 = orient(a1, b1, c1, p1);
    if (!((f0 > 0 && f1 < 0) || (f0 < 0 && f1 > 0))) return false;
    // Every sign change of the volume on a grid of times, each narrowed by bisection to
    // where the point passes the plane; a passage inside the triangle is a crossing.
    constexpr int kSamples = 32;
    Real t_lo = 0, f_lo = f0;
    for (int k = 1; k <= kSamples; ++k) {
        const Real t_hi = Real(k) / kSamples;
        const Real f_hi = k == kSamples ? f1 : at(t_hi, p, a, b, c);
        if ((f_lo > 0) != (f_hi > 0)) {
            Real lo = t_lo, hi = t_hi, fl = f_lo;
            for (int it = 0; it < 50; ++it) {
                const Real mid = 0.5 * (lo + hi);
                const Real fm = at(mid, p, a, b, c);
                if ((fm > 0) == (fl > 0))
                    lo = mid, fl = fm;
                else
                    hi = mid;
            }
            at(0.5 * (lo + hi), p, a, b, c);
            // Barycentric coordinates of p projected on the triangle's plane.
            const Vec3 e1 = b - a, e2 = c - a, d = p - a;
            const Real d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2);
            const Real d1 = d.dot(e1), d2 = d.dot(e2);
            const Real den = d11 * d22 - d12 * d12;
            if (den > 0) {
                const Real v = (d22 * d1 - d12 * d2) / den, w = (d11 * d2 - d12 * d1) / den;
                constexpr Real tol = 1e-9;
                if (v >= -tol && w >= -tol && v + w <= 1 + tol) {
                    if (where) *where = Vec3(1 - v - w, v, w);
                    return true;
                }
            }
        }
        t_lo = t_hi, f_lo = f_hi;
    }
    return false;
}

long long LeakCheck::count(const Vec3Array& x_start, const Vec3Array& x_end,
                           const std::vector<Membrane>& membranes) {
    tris_.clear();
    cells_.clear();
    leaked_.clear();
    large_.clear();
    std::vector<AABB> boxes;
    for (std::size_t m = 0; m < membranes.size(); ++m) {
        const Membrane& mb = membranes[m];
        for (Index t = 0; t < Index(mb.triangles->size()); ++t) {
            const auto& tri = (*mb.triangles)[std::size_t(t)];
            AABB box;
            for (int k = 0; k < 3; ++k) {
                box.expand((*mb.x_start)[tri[std::size_t(k)]]);
                box.expand((*mb.x_end)[tri[std::size_t(k)]]);
            }
            tris_.push_back({int(m), t});
            boxes.push_back(box);
        }
    }
    if (tris_.empty() || x_start.empty()) return 0;
    // Cell size: the median swept-box extent, so a typical triangle spans a few cells.
    std::vector<Real> extents;
    extents.reserve(boxes.size());
    for (const AABB& b : boxes) extents.push_back((b.max - b.min).maxCoeff());
    std::nth_element(extents.begin(), extents.begin() + extents.size() / 2, extents.end());
    const Real cell = std::max<Real>(extents[extents.size() / 2], 1e-6);
    const Real inv = 1 / cell;
    const auto lo = [&](Real v) { return std::int64_t(std::floor(v * inv)); };
    for (Index k = 0; k < Index(boxes.size()); ++k) {
        const AABB& b = boxes[std::size_t(k)];
        const std::int64_t x0 = lo(b.min.x()), y0 = lo(b.min.y()), z0 = lo(b.min.z());
        const std::int64_t x1 = lo(b.max.x()), y1 = lo(b.max.y()), z1 = lo(b.max.z());
        if ((x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1) > kMostCellsPerTriangle) {
            large_.push_back(k);
            continue;
        }
        for (std::int64_t x = x0; x <= x1; ++x)
            for (std::int64_t y = y0; y <= y1; ++y)
                for (std::int64_t z = z0; z <= z1; ++z) cells_.push_back({cellKey(x, y, z), k});
    }
    std::sort(cells_.begin(), cells_.end());
    const auto crosses = [&](Index i, Index k) {
        const Tri& t = tris_[std::size_t(k)];
        const Membrane& mb = membranes[std::size_t(t.membrane)];
        const auto& tri = (*mb.triangles)[std::size_t(t.triangle)];
        const Vec3Array &s = *mb.x_start, &e = *mb.x_end;
        Vec3 at;
        if (!pathCrossesTriangle(x_start[i], x_end[i], s[tri[0]], s[tri[1]], s[tri[2]], e[tri[0]],
                                 e[tri[1]], e[tri[2]], &at))
            return false;
        if (!mb.surface) return true;
        const Vec3 w = at.cwiseMax(0) / at.cwiseMax(0).sum();
        return !mb.surface->map().isHoleNear(mb.surface->texCoord(t.triangle, w[0], w[1], w[2]),
                                             1e-6);
    };
    long long leaks = 0;
    const Index n = Index(x_start.size());
    leak_flag_.assign(std::size_t(n), 0);
#pragma omp parallel for schedule(static) reduction(+ : leaks)
    for (Index i = 0; i < n; ++i) {
        const Vec3 pmin = x_start[i].cwiseMin(x_end[i]), pmax = x_start[i].cwiseMax(x_end[i]);
        bool leak = false;
        for (Index k : large_)
            if (crosses(i, k)) leak = true;
        const std::int64_t x0 = lo(pmin.x()), y0 = lo(pmin.y()), z0 = lo(pmin.z());
        const std::int64_t x1 = lo(pmax.x()), y1 = lo(pmax.y()), z1 = lo(pmax.z());
        // A path longer than a few cells (a particle thrown far) is tested against all.
        if ((x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1) > 64) {
            for (Index k = 0; k < Index(tris_.size()) && !leak; ++k) leak = crosses(i, k);
        } else {
            for (std::int64_t x = x0; x <= x1 && !leak; ++x)
                for (std::int64_t y = y0; y <= y1 && !leak; ++y)
                    for (std::int64_t z = z0; z <= z1 && !leak; ++z) {
                        const std::uint64_t key = cellKey(x, y, z);
                        auto it = std::lower_bound(cells_.begin(), cells_.end(),
                                                   std::pair<std::uint64_t, Index>{key, -1});
                        for (; it != cells_.end() && it->first == key && !leak; ++it)
                            leak = crosses(i, it->second);
                    }
        }
        leaks += leak ? 1 : 0;
        leak_flag_[std::size_t(i)] = leak;
    }
    if (leaks > 0)
        for (Index i = 0; i < n; ++i)
            if (leak_flag_[std::size_t(i)]) leaked_.push_back(i);
    return leaks;
}

}  // namespace tomato::contact
