#include "contact/cloth_obstacle_contact.h"

#include <algorithm>
#include <cmath>

#include "contact/ccd.h"
#include "contact/contact_mesh.h"
#include "contact/coulomb_impulse.h"
#include "contact/point_triangle.h"

namespace tomato::contact {

namespace {

// A predicted position counts as inside the thickened surface only below this share of
// the offset: a vertex the response has just put on the surface (at the offset, within
// rounding) is not met again by the next pass, while a resting vertex pushed into the
// surface by one step of gravity (g h^2, some 1e-2 of a millimetre offset) is.
constexpr Real kInside = 1 - 1e-9;

Real lengthScale(const Vec3& p) { return std::max<Real>(1, p.cwiseAbs().maxCoeff()); }

}  // namespace

void ClothObstacleContact::setObstacles(std::vector<ObstacleSurface> obstacles) {
    obstacles_ = std::move(obstacles);
    ranges_.clear();
    for (std::size_t k = 0; k < obstacles_.size(); ++k) {
        ObstacleSurface& o = obstacles_[k];
        if (o.kind == ObstacleKind::Plane && o.normal.norm() > 0) o.normal.normalize();
        if (o.kind == ObstacleKind::Mesh && o.triangles && o.first_triangle >= 0)
            ranges_.push_back({o.first_triangle, int(k)});
        if (o.kind == ObstacleKind::Mesh && o.vertices) {
            AABB b;
            for (const Vec3& p : *o.vertices) b.expand(p);
            o.min = b.min, o.max = b.max;  // the mesh's box, for reach()
        }
    }
    std::sort(ranges_.begin(), ranges_.end());
}

SurfaceResponse ClothObstacleContact::responseAt(const ObstacleHit& hit, Real thickness,
                                                 const Vec3& n_side) const {
    // The obstacle's `friction S D` and the cloth's thickness, the same everywhere on an
    // unmapped obstacle.
    const ObstacleSurface& o = obstacles_[std::size_t(hit.obstacle)];
    SurfaceResponse r{o.static_friction, o.dynamic_friction, thickness};
    if (!o.map || hit.triangle < 0 || hit.triangle >= o.map->triangleCount()) return r;
    // Sec. 6.4: the map at the hit's barycentric weights (eq. 6.13's f_t on the cone).
    const auto& t = (*o.triangles)[std::size_t(hit.triangle)];
    const Vec3Array& vx = *o.vertices;
    const MapContact m =
        o.map->at(hit.triangle, hit.u, hit.v, hit.w, vx[t[0]], vx[t[1]], vx[t[2]], n_side);
    r.hole = m.hole;
    r.static_friction *= m.tangential_scale;
    r.dynamic_friction *= m.tangential_scale;
    r.offset += m.lift;
    if (m.normal.squaredNorm() > 0) r.normal = m.normal;
    return r;
}

AABB ClothObstacleContact::reach(int k, Real margin) const {
    const ObstacleSurface& o = obstacles_[std::size_t(k)];
    AABB b;
    switch (o.kind) {
        case ObstacleKind::Mesh:
            b.min = o.min, b.max = o.max;
            margin += o.max_lift;
            break;
        case ObstacleKind::Box:
            if (o.inside) return b;
            b.min = o.min, b.max = o.max;
            break;
        case ObstacleKind::Sphere:
            b.min = o.center - Vec3::Constant(o.radius),
            b.max = o.center + Vec3::Constant(o.radius);
            break;
        case ObstacleKind::Plane:
            return b;
    }
    if (!b.empty()) b.inflate(margin);
    return b;
}

bool ClothObstacleContact::mayMeet(int k, const AABB& box, Real margin) const {
    if (box.empty()) return false;
    const ObstacleSurface& o = obstacles_[std::size_t(k)];
    if (o.kind == ObstacleKind::Plane) {
        // The lowest corner of the box along the normal.
        Real low = 0;
        for (int a = 0; a < 3; ++a)
            low += o.normal[a] * (o.normal[a] > 0 ? box.min[a] : box.max[a]);
        return low - o.normal.dot(o.point) < margin;
    }
    if (o.kind == ObstacleKind::Box && o.inside) {
        // Meets the walls unless the box lies inside the walls moved in by the margin, or
        // wholly outside the tank (a vertex that starts outside is not held by it).
        AABB tank;
        tank.min = o.min, tank.max = o.max;
        if (!tank.overlaps(box)) return false;
        const Vec3 lo = o.min + Vec3::Constant(margin), hi = o.max - Vec3::Constant(margin);
        return !((box.min.array() > lo.array()).all() && (box.max.array() < hi.array()).all());
    }
    return reach(k, margin).overlaps(box);
}

std::pair<int, Index> ClothObstacleContact::locate(Index g) const {
    auto it = std::upper_bound(ranges_.begin(), ranges_.end(), std::pair<Index, int>{g, 1 << 30});
    if (it == ranges_.begin()) return {-1, 0};
    --it;
    const ObstacleSurface& o = obstacles_[std::size_t(it->second)];
    const Index local = g - it->first;
    if (local >= Index(o.triangles->size())) return {-1, 0};
    return {it->second, local};
}

void ClothObstacleContact::consider(Constraint& best, const Constraint& c) const {
    // The earliest crossing of an obstacle's own surface first; else the deepest end
    // inside a thickened surface.
    if (!c.found) return;
    if (!best.found) {
        best = c;
        return;
    }
    if (c.crossing != best.crossing) {
        if (c.crossing) best = c;
        return;
    }
    if (c.crossing ? c.t < best.t : c.depth > best.depth) best = c;
}

void ClothObstacleContact::analytic(int k, const Vec3& x0, const Vec3& x1, Real thickness,
                                    Constraint& best) const {
    const ObstacleSurface& o = obstacles_[std::size_t(k)];
    Constraint c;
    c.hit.obstacle = k;
    const Vec3 d = x1 - x0;
    switch (o.kind) {
        case ObstacleKind::Plane: {
            const Real d0 = o.normal.dot(x0 - o.point), d1 = o.normal.dot(x1 - o.point);
            c.hit.point = x1 - d1 * o.normal;
            c.response = responseAt(c.hit, thickness);
            if (!(d1 < c.response.offset * kInside)) return;
            c.n = o.normal;
            c.crossing = d1 < 0;
            c.t = d0 > 0 && d1 < 0 ? d0 / (d0 - d1) : 0;
            break;
        }
        case ObstacleKind::Sphere: {
            const Vec3 r0 = x0 - o.center, r1 = x1 - o.center;
            const Real outer = o.radius + thickness;
            const Real dd = d.squaredNorm();
            const Real s = dd > 0 ? std::clamp(-r0.dot(d) / dd, Real(0), Real(1)) : Real(0);
            const Real closest = (r0 + s * d).norm(), end = r1.norm();
            c.crossing = closest < o.radius;  // the path meets the sphere itself
            if (!c.crossing && !(end < outer * kInside)) return;
            Vec3 radial;
            if (!c.crossing && end > 0) {
                radial = r1 / end;  // ends in the layer: the closest point of the sphere
                c.t = 0;
            } else {
                // Crossed (or tunnelled through) the sphere: the normal where the path
                // entered the layer, on the side it came from.
                const Real b = r0.dot(d), cc = r0.squaredNorm() - outer * outer;
                Real t = 0;
                if (cc > 0 && dd > 0)
                    t = std::max<Real>(0,
                                       (-b - std::sqrt(std::max<Real>(0, b * b - dd * cc))) / dd);
                const Vec3 e = r0 + t * d;
                radial = e.norm() > 0 ? Vec3(e.normalized()) : Vec3(0, 1, 0);
                c.t = t;
            }
            c.n = radial;
            c.hit.point = o.center + o.radius * radial;
            c.response = responseAt(c.hit, thickness);
            break;
        }
        case ObstacleKind::Box: {
            if (o.inside) {
                // The walls of a tank, each moved in by the offset: the largest violation.
                // A vertex that starts outside the tank is not held by it (the side it
                // came from).
                if (!((x0.array() >= o.min.array()).all() && (x0.array() <= o.max.array()).all()))
                    return;
                c.response = responseAt(c.hit, thickness);
                const Real off = c.response.offset;
                // Inside a wall's layer when nearer than the offset (within kInside).
                const Real threshold = off * (1 - kInside);
                Real worst = threshold;
                for (int a = 0; a < 3; ++a) {
                    const Real lo = o.min[a] + off - x1[a], hi = x1[a] - (o.max[a] - off);
                    if (lo > worst) {
                        worst = lo, c.n = Vec3::Unit(a);
                        c.hit.point = x1, c.hit.point[a] = o.min[a];
                    }
                    if (hi > worst) {
                        worst = hi, c.n = -Vec3::Unit(a);
                        c.hit.point = x1, c.hit.point[a] = o.max[a];
                    }
                }
                if (worst == threshold) return;
                c.crossing = worst > off;
                c.t = 0;
                c.response = responseAt(c.hit, thickness);
                break;
            }
            // Slab test of the path against the closed box.
            Real t_in = 0, t_out = 1;
            int axis = -1;
            bool meets = true;
            for (int a = 0; a < 3 && meets; ++a) {
                if (d[a] == 0) {
                    meets = x0[a] >= o.min[a] && x0[a] <= o.max[a];
                    continue;
                }
                Real t1 = (o.min[a] - x0[a]) / d[a], t2 = (o.max[a] - x0[a]) / d[a];
                if (t1 > t2) std::swap(t1, t2);
                if (t1 > t_in) t_in = t1, axis = a;
                t_out = std::min(t_out, t2);
                meets = t_in <= t_out;
            }
            if (meets) {
                c.crossing = true;
                c.t = t_in;
                if (axis >= 0) {
                    // Entered through the face of `axis`, from the side it came from.
                    c.n = d[axis] > 0 ? Vec3(-Vec3::Unit(axis)) : Vec3(Vec3::Unit(axis));
                    c.hit.point = x0 + t_in * d;
                    c.hit.point[axis] = d[axis] > 0 ? o.min[axis] : o.max[axis];
                } else {
                    // Started inside the box: out through the face nearest the end.
                    Real nearest = std::numeric_limits<Real>::infinity();
                    for (int a = 0; a < 3; ++a) {
                        if (x1[a] - o.min[a] < nearest)
                            nearest = x1[a] - o.min[a], c.n = -Vec3::Unit(a), c.hit.point = x1,
                            c.hit.point[a] = o.min[a];
                        if (o.max[a] - x1[a] < nearest)
                            nearest = o.max[a] - x1[a], c.n = Vec3::Unit(a), c.hit.point = x1,
                            c.hit.point[a] = o.max[a];
                    }
                }
                c.response = responseAt(c.hit, thickness);
                break;
            }
            // Outside the box all along: the end's distance to the box, within the offset.
            const Vec3 q = x1.cwiseMax(o.min).cwiseMin(o.max);
            const Real dist = (x1 - q).norm();
            c.hit.point = q;
            c.response = responseAt(c.hit, thickness);
            if (!(dist < c.response.offset * kInside) || !(dist > 0)) return;
            c.n = (x1 - q) / dist;
            break;
        }
        case ObstacleKind::Mesh:
            return;
    }
    c.found = true;
    c.level = c.n.dot(c.hit.point) + c.response.offset;
    c.depth = c.level - c.n.dot(x1);
    consider(best, c);
}

void ClothObstacleContact::meshTriangle(int k, Index tri, const Vec3& x0, const Vec3& x1,
                                        Real thickness, Constraint& best) const {
    const ObstacleSurface& o = obstacles_[std::size_t(k)];
    const auto& t = (*o.triangles)[std::size_t(tri)];
    const Vec3Array& vx = *o.vertices;
    const Vec3 &a = vx[t[0]], &b = vx[t[1]], &cc = vx[t[2]];
    const Vec3 nf = triangleNormal(a, b, cc);
    // The side the vertex comes from: where it was at t, or, starting on the plane, the
    // side its motion comes from.
    const Real d0 = nf.dot(x0 - a);
    Real side = d0 > 0 ? 1 : -1;
    if (std::abs(d0) <= 1e-12 * lengthScale(x0)) side = nf.dot(x1 - x0) < 0 ? 1 : -1;
    Constraint c;
    c.hit.obstacle = k;
    c.hit.triangle = tri;
    VertexFaceHit hit;
    if (vertexFaceCcd({x0, a, b, cc, x1, a, b, cc}, settings_.epsilon, &hit)) {
        // Crossed the triangle itself.
        c.crossing = true;
        c.t = hit.t;
        c.hit.u = hit.u, c.hit.v = hit.v, c.hit.w = hit.w;
        c.hit.point = hit.u * a + hit.v * b + hit.w * cc;
        c.n = side * nf;
        c.response = responseAt(c.hit, thickness, c.n);
        if (c.response.hole) return;  // through a hole of the map
        if (c.response.normal.squaredNorm() > 0) c.n = c.response.normal;
    } else {
        // The end within the offset of the triangle: pushed out along the direction from
        // its closest point (a rounded edge or corner), on the side it is on.
        const TrianglePoint q = closestPointOnTriangle(x1, a, b, cc);
        c.hit.u = q.u, c.hit.v = q.v, c.hit.w = q.w;
        c.hit.point = q.point;
        const Real dist = (x1 - q.point).norm();
        const Vec3 n_end = nf.dot(x1 - q.point) != 0
                               ? Vec3((nf.dot(x1 - q.point) > 0 ? 1 : -1) * nf)
                               : Vec3(side * nf);
        c.response = responseAt(c.hit, thickness, n_end);
        if (c.response.hole) return;
        if (!(dist < c.response.offset * kInside)) return;
        c.n = dist > 1e-12 * lengthScale(x1) ? Vec3((x1 - q.point) / dist) : Vec3(side * nf);
        // On a map, inside the triangle: the lifted surface's normal there (sec. 6.4.1);
        // at an edge or a corner the rounded layer's direction stays.
        const Real inner = 1e-9;
        if (c.response.normal.squaredNorm() > 0 && q.u > inner && q.v > inner && q.w > inner)
            c.n = c.response.normal;
    }
    if (c.n.squaredNorm() == 0) return;  // a degenerate triangle
    c.found = true;
    c.level = c.n.dot(c.hit.point) + c.response.offset;
    c.depth = c.level - c.n.dot(x1);
    consider(best, c);
}

long long ClothObstacleContact::resolve(const VertexPaths& p, const std::vector<int>& active,
                                        const std::vector<spatial::CandidatePair>& pairs, Real h,
                                        std::vector<VertexCorrection>& out) {
    unresolved_ = 0;
    if (obstacles_.empty() || !(h > 0)) return 0;
    const Index n = Index(p.x_start->size());
    // The candidates of each vertex, contiguous.
    sorted_ = pairs;
    std::stable_sort(sorted_.begin(), sorted_.end(),
                     [](const auto& l, const auto& r) { return l.point < r.point; });
    first_.assign(std::size_t(n) + 1, 0);
    for (const spatial::CandidatePair& c : sorted_)
        if (c.point >= 0 && c.point < n) ++first_[std::size_t(c.point) + 1];
    for (Index i = 0; i < n; ++i) first_[std::size_t(i) + 1] += first_[std::size_t(i)];
    std::vector<int> analytic_obstacles;
    for (int k : active)
        if (obstacles_[std::size_t(k)].kind != ObstacleKind::Mesh) analytic_obstacles.push_back(k);
    const Vec3Array& xs = *p.x_start;
    const Vec3Array& xe = *p.x_end;
    const Vec3Array& ve = *p.v;
    const std::vector<Real>& inv_m = *p.inverse_masses;
    const Real thickness = p.thickness;
    // The vertices that may meet something: candidates of a mesh, or a path near an
    // analytic shape (pinned vertices are never corrected).
    candidates_.clear();
    for (Index i = 0; i < n; ++i) {
        if (inv_m[std::size_t(i)] == 0) continue;
        bool near = first_[std::size_t(i) + 1] > first_[std::size_t(i)];
        if (!near) {
            AABB path;
            path.expand(xs[std::size_t(i)]), path.expand(xe[std::size_t(i)]);
            for (int k : analytic_obstacles) near = near || mayMeet(k, path, thickness);
        }
        if (near) candidates_.push_back(i);
    }
    const Index m = Index(candidates_.size());
    if (scratch_.size() < std::size_t(m)) scratch_.resize(std::size_t(m));
    corrected_.assign(std::size_t(m), 0);
    long long contacts = 0, unresolved = 0;
    // Below a few thousand vertices in reach a parallel region costs more than it saves
    // (far more on a loaded machine, where one descheduled thread stalls the region: at
    // 1000 vertices, ten times the stage's time on one thread).
#pragma omp parallel for schedule(static) reduction(+ : contacts, unresolved) if (m >= 4096)
    for (Index j = 0; j < m; ++j) {
        const Index i = candidates_[std::size_t(j)];
        const std::size_t b = first_[std::size_t(i)], e = first_[std::size_t(i) + 1];
        const Vec3 x0 = xs[std::size_t(i)];
        Vec3 x1 = xe[std::size_t(i)], v1 = ve[std::size_t(i)];
        bool changed = false;
        for (int pass = 0;; ++pass) {
            AABB path;
            path.expand(x0), path.expand(x1);
            Constraint best;
            for (int k : analytic_obstacles)
                if (mayMeet(k, path, thickness)) analytic(k, x0, x1, thickness, best);
            for (std::size_t q = b; q < e; ++q) {
                const auto [k, tri] = locate(sorted_[q].triangle);
                if (k >= 0) meshTriangle(k, tri, x0, x1, thickness, best);
            }
            if (!best.found) break;
            changed = true;
            if (pass == settings_.passes) {
                // Still blocked after every pass: stays where it was at t, at rest.
                x1 = x0, v1 = Vec3::Zero();
                ++unresolved;
                break;
            }
            ++contacts;
            // Eq. 6.13 against a static obstacle: the velocity loses its normal approach
            // (restitution 0) and its slip within the Coulomb cone (the impulse per unit
            // mass: the obstacle is immovable).
            const Vec3& nn = best.n;
            const Vec3 dv = coulombImpulse(v1, nn, 1, 0, best.response.static_friction,
                                           best.response.dynamic_friction);
            if (dv.squaredNorm() > 0) {
                v1 += dv;
                // The tangential displacement over the step follows the corrected
                // tangential velocity: a vertex that sticks keeps its place.
                const Vec3 shift = x0 + h * v1 - x1;
                x1 += shift - shift.dot(nn) * nn;
            }
            // On the thickened surface, on the side it came from.
            const Real gap = best.level - nn.dot(x1);
            if (gap > 0) x1 += gap * nn;
        }
        if (changed) {
            corrected_[std::size_t(j)] = 1;
            scratch_[std::size_t(j)] = {i, x1, v1};
        }
    }
    for (Index j = 0; j < m; ++j)
        if (corrected_[std::size_t(j)]) out.push_back(scratch_[std::size_t(j)]);
    unresolved_ = unresolved;
    return contacts;
}

}  // namespace tomato::contact
