#include "fluid/mesh_boundary.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace tomato::fluid {
namespace {

std::uint64_t cellKey(std::int64_t x, std::int64_t y, std::int64_t z) {
    constexpr std::int64_t bias = std::int64_t(1) << 20;
    auto c = [&](std::int64_t v) {
        return std::uint64_t(std::clamp<std::int64_t>(v + bias, 0, 2 * bias - 1));
    };
    return c(x) | c(y) << 21 | c(z) << 42;
}

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5).
Vec3 closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const Real d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const Vec3 bp = p - b;
    const Real d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const Real vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
    const Vec3 cp = p - c;
    const Real d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const Real vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
    const Real va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
    const Real denom = 1 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

MeshBoundary::MeshBoundary(const std::vector<Boundary>& boundaries, Real spacing, Real cell)
    : spacing_(spacing), cell_(cell) {
    for (const Boundary& bd : boundaries) {
        if (bd.kind != Boundary::Kind::Mesh) continue;
        const Index nv = Index(bd.vertices.size());
        for (const Vec3i& t : bd.triangles) {
            for (int k = 0; k < 3; ++k)
                if (t[k] < 0 || t[k] >= nv)
                    throw InputError("boundary mesh '" + bd.name + "': triangle vertex index " +
                                     std::to_string(t[k]) + " out of range (mesh has " +
                                     std::to_string(nv) + " vertices)");
            Tri tri{bd.vertices[t[0]], bd.vertices[t[1]], bd.vertices[t[2]], Vec3::Zero(), bd.name};
            const Vec3 n = (tri.b - tri.a).cross(tri.c - tri.a);
            if (n.norm() <= 0) continue;  // degenerate: covers nothing
            tri.n = n.normalized();
            triangles_.push_back(tri);
            // Boundary particles about spacing apart: a grid along the two edges that meet
            // at the corner opposite the longest edge (the legs of a right triangle; a
            // grid sized by the longest edge would put them 1/sqrt(2) spacing apart on
            // each half of a square, twice as many samples), plus the longest edge itself.
            const Vec3 corner[3] = {tri.a, tri.b, tri.c};
            int o = 0;  // the corner opposite the longest edge
            Real longest = 0;
            for (int k = 0; k < 3; ++k) {
                const Real len = (corner[(k + 1) % 3] - corner[(k + 2) % 3]).norm();
                if (len > longest) longest = len, o = k;
            }
            const Vec3 origin = corner[o], e1 = corner[(o + 1) % 3] - origin,
                       e2 = corner[(o + 2) % 3] - origin;
            const int m1 = std::max(1, int(std::ceil(e1.norm() / spacing)));
            const int m2 = std::max(1, int(std::ceil(e2.norm() / spacing)));
            for (int i = 0; i <= m1; ++i)
                for (int j = 0; j <= m2; ++j) {
                    const Real u = Real(i) / m1, w = Real(j) / m2;
                    if (u + w <= 1 + 1e-12) samples_.x.push_back(origin + u * e1 + w * e2);
                }
            const int m3 = std::max(1, int(std::ceil(longest / spacing)));
            for (int k = 1; k < m3; ++k)
                samples_.x.push_back(origin + e1 + (Real(k) / m3) * (e2 - e1));
        }
    }
    // Drop samples shared by neighbouring triangles (edges, vertices).
    auto& xs = samples_.x;
    const Real q = 1 / (0.25 * spacing);
    std::vector<std::pair<std::array<std::int64_t, 3>, Index>> keyed;
    for (Index i = 0; i < Index(xs.size()); ++i)
        keyed.push_back({{std::llround(xs[i].x() * q), std::llround(xs[i].y() * q),
                          std::llround(xs[i].z() * q)},
                         i});
    std::sort(keyed.begin(), keyed.end());
    Vec3Array unique;
    for (std::size_t k = 0; k < keyed.size(); ++k)
        if (k == 0 || keyed[k].first != keyed[k - 1].first) unique.push_back(xs[keyed[k].second]);
    xs = std::move(unique);
    samples_.v.assign(xs.size(), Vec3::Zero());
    samples_.psi.assign(xs.size(), 0);
    buildGrid();
}

void MeshBoundary::buildGrid() {
    grid_.clear();
    const Real inv = 1 / cell_;
    for (int t = 0; t < int(triangles_.size()); ++t) {
        const Tri& tr = triangles_[t];
        const Vec3 lo = tr.a.cwiseMin(tr.b).cwiseMin(tr.c), hi = tr.a.cwiseMax(tr.b).cwiseMax(tr.c);
        for (std::int64_t z = std::int64_t(std::floor(lo.z() * inv));
             z <= std::int64_t(std::floor(hi.z() * inv)); ++z)
            for (std::int64_t y = std::int64_t(std::floor(lo.y() * inv));
                 y <= std::int64_t(std::floor(hi.y() * inv)); ++y)
                for (std::int64_t x = std::int64_t(std::floor(lo.x() * inv));
                     x <= std::int64_t(std::floor(hi.x() * inv)); ++x)
                    grid_.push_back({cellKey(x, y, z), t});
    }
    std::sort(grid_.begin(), grid_.end());
}

template <class F>
void MeshBoundary::forEachCandidate(const Vec3& lo, const Vec3& hi, F&& f) const {
    const Real inv = 1 / cell_;
    for (std::int64_t z = std::int64_t(std::floor(lo.z() * inv));
         z <= std::int64_t(std::floor(hi.z() * inv)); ++z)
        for (std::int64_t y = std::int64_t(std::floor(lo.y() * inv));
             y <= std::int64_t(std::floor(hi.y() * inv)); ++y)
            for (std::int64_t x = std::int64_t(std::floor(lo.x() * inv));
                 x <= std::int64_t(std::floor(hi.x() * inv)); ++x) {
                const std::uint64_t key = cellKey(x, y, z);
                auto it = std::lower_bound(grid_.begin(), grid_.end(), std::make_pair(key, -1));
                for (; it != grid_.end() && it->first == key; ++it) f(triangles_[it->second]);
            }
}

bool MeshBoundary::sweep(const Vec3& a, Vec3& b, Vec3& v) const {
    if (triangles_.empty()) return false;
    const Real margin = 0.05 * spacing_;
    const Vec3 dir = b - a;
    Real best = 2;
    Vec3 best_n = Vec3::Zero();
    forEachCandidate(a.cwiseMin(b), a.cwiseMax(b), [&](const Tri& t) {
        // Möller-Trumbore, extended by margin along the segment.
        const Vec3 e1 = t.b - t.a, e2 = t.c - t.a;
        const Vec3 pv = dir.cross(e2);
        const Real det = e1.dot(pv);
        if (std::abs(det) < 1e-30) return;
        const Real inv = 1 / det;
        const Vec3 tv = a - t.a;
        const Real u = tv.dot(pv) * inv;
        if (u < 0 || u > 1) return;
        const Vec3 qv = tv.cross(e1);
        const Real w = dir.dot(qv) * inv;
        if (w < 0 || u + w > 1) return;
        const Real s = e2.dot(qv) * inv;
        if (s < 0 || s > 1) return;
        if (s < best) best = s, best_n = t.n.dot(a - t.a) >= 0 ? t.n : Vec3(-t.n);
    });
    if (best > 1) return false;
    b = a + best * dir + margin * best_n;
    const Real vn = v.dot(best_n);
    if (vn < 0) v -= vn * best_n;
    return true;
}

Real MeshBoundary::distance(const Vec3& x, Real range) const {
    Real best = range;
    forEachCandidate(x.array() - range, x.array() + range, [&](const Tri& t) {
        best = std::min(best, (closestOnTriangle(x, t.a, t.b, t.c) - x).norm());
    });
    return best;
}

}  // namespace tomato::fluid
