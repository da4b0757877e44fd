#include "contact/cloth_collisions.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "contact/point_triangle.h"
#include "contact/segment_distance.h"
#include "spatial/box_pairs.h"

namespace tomato::contact {

namespace {

// Below this many candidates the CCD pass runs on the calling thread.
constexpr std::size_t kParallelFrom = 2048;

struct UnionFind {
    std::vector<Index> parent;
    explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    Index find(Index i) {
        while (parent[std::size_t(i)] != i) {
            parent[std::size_t(i)] = parent[std::size_t(parent[std::size_t(i)])];
            i = parent[std::size_t(i)];
        }
        return i;
    }
    void unite(Index a, Index b) {
        a = find(a), b = find(b);
        if (a != b) parent[std::size_t(std::max(a, b))] = std::min(a, b);
    }
};

}  // namespace

ClothCollisions::ClothCollisions(std::vector<CollidingCloth> cloths,
                                 const ClothCollisionSettings& settings)
    : cloths_(std::move(cloths)), settings_(settings) {
    buildTopology();
}

void ClothCollisions::buildTopology() {
    Index n = 0;
    Real edge_sum = 0;
    for (std::size_t k = 0; k < cloths_.size(); ++k) {
        const CollidingCloth& c = cloths_[k];
        first_vertex_.push_back(n);
        const Index count = Index(c.inverse_masses->size());
        for (Index i = 0; i < count; ++i) {
            cloth_of_vertex_.push_back(Index(k));
            inverse_mass_.push_back((*c.inverse_masses)[std::size_t(i)]);
        }
        std::vector<std::array<Index, 2>> edges;
        for (const auto& t : *c.triangles) {
            triangles_.push_back({t[0] + n, t[1] + n, t[2] + n});
            cloth_of_triangle_.push_back(Index(k));
            for (int e = 0; e < 3; ++e) {
                const Index a = t[e] + n, b = t[(e + 1) % 3] + n;
                edges.push_back({std::min(a, b), std::max(a, b)});
            }
        }
        std::sort(edges.begin(), edges.end());
        edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
        edges_.insert(edges_.end(), edges.begin(), edges.end());
        max_thickness_ = std::max(max_thickness_, c.thickness);
        n += count;
    }
    (void)edge_sum;
}

Real ClothCollisions::thicknessOf(Index a, Index b) const {
    return 0.5 * (cloths_[std::size_t(cloth_of_vertex_[std::size_t(a)])].thickness +
                  cloths_[std::size_t(cloth_of_vertex_[std::size_t(b)])].thickness);
}

Real ClothCollisions::frictionOf(Index a, Index b) const {
    return std::max(cloths_[std::size_t(cloth_of_vertex_[std::size_t(a)])].friction,
                    cloths_[std::size_t(cloth_of_vertex_[std::size_t(b)])].friction);
}

Real ClothCollisions::drift() const {
    // Distances do not change under a common translation: the drift is measured after
    // taking out the mean displacement since the candidates were found, at the start and
    // at the end of the step (each vertex's drift is linear in time in between).
    const std::size_t n = x0_.size();
    Vec3 mean0 = Vec3::Zero(), mean1 = Vec3::Zero();
    for (std::size_t i = 0; i < n; ++i) mean0 += x0_[i], mean1 += x0_[i] + dx_[i];
    mean0 /= Real(n), mean1 /= Real(n);
    const Vec3 t0 = mean0 - mean_built_, t1 = mean1 - mean_built_;
    Real worst = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 b = x_built_[i];
        worst = std::max(
            {worst, (x0_[i] - b - t0).squaredNorm(), (x0_[i] + dx_[i] - b - t1).squaredNorm()});
    }
    return std::sqrt(worst);
}

void ClothCollisions::ensureCandidates() {
    if (built_ && drift() <= budget_) return;
    buildCandidates();
}

void ClothCollisions::buildCandidates() {
    const std::size_t n = x0_.size();
    // The budget: the margin (0.4 of the mean edge, at least two thicknesses; elements of
    // a flat sheet that share no vertex are at least 0.7 of an edge apart) or
    // this step's own relative motion, whichever is larger, so that the step's paths fit.
    if (margin_ == 0) {
        Real sum = 0;
        for (const auto& e : edges_)
            sum += (x0_[std::size_t(e[0])] - x0_[std::size_t(e[1])]).norm();
        margin_ =
            std::max(0.4 * sum / Real(std::max<std::size_t>(edges_.size(), 1)), 2 * max_thickness_);
    }
    Vec3 mean_dx = Vec3::Zero();
    for (std::size_t i = 0; i < n; ++i) mean_dx += dx_[i];
    mean_dx /= Real(n);
    Real motion = 0;
    for (std::size_t i = 0; i < n; ++i) motion = std::max(motion, (dx_[i] - mean_dx).norm());
    budget_ = std::max(0.5 * margin_, 1.5 * motion);
    reach_ = 2 * budget_ + max_thickness_;
    x_built_ = x0_;
    mean_built_ = Vec3::Zero();
    for (const Vec3& x : x0_) mean_built_ += x;
    mean_built_ /= Real(n);
    built_ = true;
    ++builds_;

    const Real half = 0.5 * reach_;
    std::vector<AABB> vertex_boxes(n), triangle_boxes(triangles_.size()), edge_boxes(edges_.size());
    for (std::size_t i = 0; i < n; ++i) {
        vertex_boxes[i].expand(x0_[i]);
        vertex_boxes[i].inflate(half);
    }
    Real cell = 0;
    for (std::size_t k = 0; k < triangles_.size(); ++k) {
        for (Index v : triangles_[k]) triangle_boxes[k].expand(x0_[std::size_t(v)]);
        triangle_boxes[k].inflate(half);
        cell = std::max(cell, triangle_boxes[k].size().maxCoeff());
    }
    for (std::size_t k = 0; k < edges_.size(); ++k) {
        for (Index v : edges_[k]) edge_boxes[k].expand(x0_[std::size_t(v)]);
        edge_boxes[k].inflate(half);
    }
    cell = std::max(cell, reach_);

    std::vector<std::pair<Index, Index>> pairs;
    spatial::overlappingBoxPairs(vertex_boxes, &triangle_boxes, cell, pairs);
    vf_.clear();
    for (const auto& [v, t] : pairs) {
        const auto& tri = triangles_[std::size_t(t)];
        if (tri[0] == v || tri[1] == v || tri[2] == v) continue;
        const Index cv = cloth_of_vertex_[std::size_t(v)], ct = cloth_of_triangle_[std::size_t(t)];
        if (cv == ct && !cloths_[std::size_t(cv)].self_contact) continue;
        const Real d2 =
            squaredDistanceToTriangle(x0_[std::size_t(v)], x0_[std::size_t(tri[0])],
                                      x0_[std::size_t(tri[1])], x0_[std::size_t(tri[2])]);
        if (d2 <= reach_ * reach_) vf_.push_back({v, t});
    }
    spatial::overlappingBoxPairs(edge_boxes, nullptr, cell, pairs);
    ee_.clear();
    for (const auto& [a, b] : pairs) {
        const auto &e = edges_[std::size_t(a)], &f = edges_[std::size_t(b)];
        if (e[0] == f[0] || e[0] == f[1] || e[1] == f[0] || e[1] == f[1]) continue;
        const Index ca = cloth_of_vertex_[std::size_t(e[0])],
                    cb = cloth_of_vertex_[std::size_t(f[0])];
        if (ca == cb && !cloths_[std::size_t(ca)].self_contact) continue;
        const SegmentPoints sp =
            closestSegmentPoints(x0_[std::size_t(e[0])], x0_[std::size_t(e[1])],
                                 x0_[std::size_t(f[0])], x0_[std::size_t(f[1])]);
        if (sp.squaredDistance() <= reach_ * reach_) ee_.push_back({a, b});
    }
    // In index order: the response then applies the hits in an order that does not depend
    // on where the candidates were found (nor on how many extra pairs the list holds).
    std::sort(vf_.begin(), vf_.end(), [](const VertexFace& x, const VertexFace& y) {
        return x.vertex != y.vertex ? x.vertex < y.vertex : x.triangle < y.triangle;
    });
    std::sort(ee_.begin(), ee_.end(), [](const EdgePair& x, const EdgePair& y) {
        return x.first != y.first ? x.first < y.first : x.second < y.second;
    });
}

bool ClothCollisions::applyImpulse(const Index* v, const Real* alpha, int n, const Vec3& delta) {
    Real denom = 0;
    for (int k = 0; k < n; ++k) denom += alpha[k] * alpha[k] * inverse_mass_[std::size_t(v[k])];
    if (!(denom > 0)) return false;
    const Vec3 j = delta / denom;
    for (int k = 0; k < n; ++k)
        dx_[std::size_t(v[k])] += alpha[k] * inverse_mass_[std::size_t(v[k])] * j;
    return true;
}

bool ClothCollisions::respondAlong(const Index* v, const Real* alpha, int n, const Vec3& normal,
                                   Real target, Real friction) {
    Vec3 rel = Vec3::Zero();
    for (int k = 0; k < n; ++k) rel += alpha[k] * dx_[std::size_t(v[k])];
    const Real rel_n = rel.dot(normal);
    if (rel_n >= target) return false;
    const Real dn = target - rel_n;
    // Coulomb friction (Bridson 2002, sec. 7.2): the tangential relative motion loses up
    // to mu times the normal change, never reversing.
    const Vec3 rel_t = rel - rel_n * normal;
    const Real vt = rel_t.norm();
    Vec3 delta = dn * normal;
    if (vt > 0 && friction > 0) delta -= std::min<Real>(1, friction * dn / vt) * rel_t;
    if (!applyImpulse(v, alpha, n, delta)) return false;
    countContact(v, n);
    return true;
}

void ClothCollisions::countContact(const Index* v, int n) {
    ++step_contacts_;
    Index seen[4];
    int m = 0;
    for (int k = 0; k < n; ++k) {
        const Index c = cloth_of_vertex_[std::size_t(v[k])];
        if (std::find(seen, seen + m, c) == seen + m) seen[m++] = c, ++(*contacts_)[std::size_t(c)];
    }
}

void ClothCollisions::repulse() {
    // Pairs closer than the thickness at the start are pushed to end the step a thickness
    // apart (Bridson 2002, sec. 7.1, as a displacement over the step).
    for (const VertexFace& c : vf_) {
        const auto& t = triangles_[std::size_t(c.triangle)];
        const Vec3 p = startOf(c.vertex);
        const TrianglePoint q =
            closestPointOnTriangle(p, startOf(t[0]), startOf(t[1]), startOf(t[2]));
        const Real thickness = thicknessOf(c.vertex, t[0]);
        const Vec3 gap = p - q.point;
        const Real d = gap.norm();
        if (!(d < thickness) || d == 0) continue;
        const Index v[4] = {c.vertex, t[0], t[1], t[2]};
        const Real alpha[4] = {1, -q.u, -q.v, -q.w};
        respondAlong(v, alpha, 4, gap / d, thickness - d, frictionOf(c.vertex, t[0]));
    }
    for (const EdgePair& c : ee_) {
        const auto &e = edges_[std::size_t(c.first)], &f = edges_[std::size_t(c.second)];
        const SegmentPoints sp =
            closestSegmentPoints(startOf(e[0]), startOf(e[1]), startOf(f[0]), startOf(f[1]));
        const Real thickness = thicknessOf(e[0], f[0]);
        const Vec3 gap = sp.on_first - sp.on_second;
        const Real d = gap.norm();
        if (!(d < thickness) || d == 0) continue;
        const Index v[4] = {e[0], e[1], f[0], f[1]};
        const Real alpha[4] = {1 - sp.s, sp.s, -(1 - sp.u), -sp.u};
        respondAlong(v, alpha, 4, gap / d, thickness - d, frictionOf(e[0], f[0]));
    }
}

long long ClothCollisions::detect() {
    ensureCandidates();
    vf_hit_.assign(vf_.size(), VertexFaceHit{-1, 1, 0, 0});
    ee_hit_.assign(ee_.size(), EdgeEdgeHit{-1, 0, 0});
    const long long nvf = static_cast<long long>(vf_.size());
    const long long nee = static_cast<long long>(ee_.size());
    long long hits = 0;
#pragma omp parallel for schedule(static) reduction(+ : hits) if (vf_.size() >= kParallelFrom)
    for (long long k = 0; k < nvf; ++k) {
        const VertexFace& c = vf_[std::size_t(k)];
        const auto& t = triangles_[std::size_t(c.triangle)];
        const VertexFaceMotion m{startOf(c.vertex), startOf(t[0]), startOf(t[1]), startOf(t[2]),
                                 endOf(c.vertex),   endOf(t[0]),   endOf(t[1]),   endOf(t[2])};
        VertexFaceHit hit;
        if (vertexFaceCcd(m, settings_.ccd, &hit)) vf_hit_[std::size_t(k)] = hit, ++hits;
    }
#pragma omp parallel for schedule(static) reduction(+ : hits) if (ee_.size() >= kParallelFrom)
    for (long long k = 0; k < nee; ++k) {
        const EdgePair& c = ee_[std::size_t(k)];
        const auto &e = edges_[std::size_t(c.first)], &f = edges_[std::size_t(c.second)];
        const EdgeEdgeMotion m{startOf(e[0]), startOf(e[1]), startOf(f[0]), startOf(f[1]),
                               endOf(e[0]),   endOf(e[1]),   endOf(f[0]),   endOf(f[1])};
        EdgeEdgeHit hit;
        if (edgeEdgeCcd(m, settings_.ccd, &hit)) ee_hit_[std::size_t(k)] = hit, ++hits;
    }
    return hits;
}

void ClothCollisions::respond() {
    // The normal at the time of contact, oriented towards the side the pair started on;
    // the pair is made to end the step half a thickness apart along it (inelastic).
    auto along = [&](const Index* v, const Real* alpha, Vec3 normal, const Vec3& fallback, Real t) {
        Vec3 start_gap = Vec3::Zero(), rel = Vec3::Zero();
        for (int k = 0; k < 4; ++k)
            start_gap += alpha[k] * startOf(v[k]), rel += alpha[k] * dx_[std::size_t(v[k])];
        if (!(normal.norm() > 0)) normal = fallback;
        if (!(normal.norm() > 0)) normal = -rel;  // no geometry to go by: undo the approach
        if (!(normal.norm() > 0)) return;
        normal.normalize();
        Real s0 = start_gap.dot(normal);
        if (s0 < 0 || (s0 == 0 && rel.dot(normal) > 0)) normal = -normal, s0 = -s0;
        const Real thickness = thicknessOf(v[0], v[2]);
        (void)t;
        respondAlong(v, alpha, 4, normal, std::min(0.5 * thickness - s0, thickness),
                     frictionOf(v[0], v[2]));
    };
    for (std::size_t k = 0; k < vf_.size(); ++k) {
        const VertexFaceHit& h = vf_hit_[k];
        if (h.t < 0) continue;
        const VertexFace& c = vf_[k];
        const auto& tri = triangles_[std::size_t(c.triangle)];
        const Index v[4] = {c.vertex, tri[0], tri[1], tri[2]};
        const Real alpha[4] = {1, -h.u, -h.v, -h.w};
        auto at = [&](Index i) -> Vec3 { return startOf(i) + h.t * dx_[std::size_t(i)]; };
        const Vec3 normal = (at(tri[1]) - at(tri[0])).cross(at(tri[2]) - at(tri[0]));
        const Vec3 fallback =
            at(c.vertex) - (h.u * at(tri[0]) + h.v * at(tri[1]) + h.w * at(tri[2]));
        along(v, alpha, normal, fallback, h.t);
    }
    for (std::size_t k = 0; k < ee_.size(); ++k) {
        const EdgeEdgeHit& h = ee_hit_[k];
        if (h.t < 0) continue;
        const EdgePair& c = ee_[k];
        const auto &e = edges_[std::size_t(c.first)], &f = edges_[std::size_t(c.second)];
        const Index v[4] = {e[0], e[1], f[0], f[1]};
        const Real alpha[4] = {1 - h.s, h.s, -(1 - h.u), -h.u};
        auto at = [&](Index i) -> Vec3 { return startOf(i) + h.t * dx_[std::size_t(i)]; };
        const Vec3 normal = (at(e[1]) - at(e[0])).cross(at(f[1]) - at(f[0]));
        Vec3 fallback = Vec3::Zero();
        for (int j = 0; j < 4; ++j) fallback += alpha[j] * startOf(v[j]);
        along(v, alpha, normal, fallback, h.t);
    }
}

int ClothCollisions::impactZones() {
    // Rigid impact zones (Bridson 2002 sec. 7.4, Harmon et al. 2008): vertices of
    // unresolved pairs are merged, each zone then moves rigidly; repeated until no hit
    // joins two different zones (a hit inside one zone cannot be a crossing: the zone's
    // motion x -> x_c + t v_c + (I + t [w]x) (x - x_c) is invertible at every t).
    const std::size_t n = x0_.size();
    UnionFind zones(n);
    std::vector<char> in_zone(n, 0);
    auto hitVertices = [&](auto&& visit) {
        for (std::size_t k = 0; k < vf_.size(); ++k) {
            if (vf_hit_[k].t < 0) continue;
            const auto& t = triangles_[std::size_t(vf_[k].triangle)];
            const Index v[4] = {vf_[k].vertex, t[0], t[1], t[2]};
            visit(v);
        }
        for (std::size_t k = 0; k < ee_.size(); ++k) {
            if (ee_hit_[k].t < 0) continue;
            const auto &e = edges_[std::size_t(ee_[k].first)],
                       &f = edges_[std::size_t(ee_[k].second)];
            const Index v[4] = {e[0], e[1], f[0], f[1]};
            visit(v);
        }
    };
    int made = 0;
    for (int round = 0;; ++round) {
        bool merged = false;
        hitVertices([&](const Index* v) {
            bool same = true;
            for (int k = 0; k < 4; ++k)
                same &= in_zone[std::size_t(v[k])] && zones.find(v[k]) == zones.find(v[0]);
            if (same) return;  // inside one rigid zone: a false positive of the CCD
            merged = true;
            for (int k = 0; k < 4; ++k) in_zone[std::size_t(v[k])] = 1, zones.unite(v[0], v[k]);
        });
        if (!merged) break;
        // Group the vertices by zone, in vertex order.
        std::map<Index, std::vector<Index>> members;
        for (std::size_t i = 0; i < n; ++i)
            if (in_zone[i]) members[zones.find(Index(i))].push_back(Index(i));
        made = int(members.size());
        for (const auto& [root, vs] : members) {
            bool pinned = false;
            for (Index i : vs) pinned |= inverse_mass_[std::size_t(i)] == 0;
            if (pinned) {  // held by a pin: the zone stays where it started
                for (Index i : vs) dx_[std::size_t(i)] = Vec3::Zero();
                continue;
            }
            Real mass = 0;
            Vec3 xc = Vec3::Zero(), vc = Vec3::Zero();
            for (Index i : vs) {
                const Real m = 1 / inverse_mass_[std::size_t(i)];
                mass += m, xc += m * startOf(i), vc += m * dx_[std::size_t(i)];
            }
            xc /= mass, vc /= mass;
            Vec3 angular = Vec3::Zero();
            Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
            for (Index i : vs) {
                const Real m = 1 / inverse_mass_[std::size_t(i)];
                const Vec3 r = startOf(i) - xc;
                angular += m * r.cross(dx_[std::size_t(i)] - vc);
                inertia += m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
            }
            // A collinear zone has a singular inertia: the pseudo-inverse keeps what spin
            // it can have.
            const Vec3 omega = inertia.completeOrthogonalDecomposition().solve(angular);
            for (Index i : vs) dx_[std::size_t(i)] = vc + omega.cross(startOf(i) - xc);
        }
        settings_.ccd.max_intervals = std::max(settings_.ccd.max_intervals, 256);
        if (detect() == 0) break;
        (void)round;
    }
    return made;
}

ClothCollisionStats ClothCollisions::solve(const std::vector<const Vec3Array*>& start,
                                           const std::vector<Vec3Array*>& predicted, Real h,
                                           std::vector<Vec3Array>& velocity_change,
                                           std::vector<long long>& contacts_per_cloth) {
    ClothCollisionStats stats;
    const std::size_t n = inverse_mass_.size();
    x0_.resize(n), dx_.resize(n);
    for (std::size_t k = 0; k < cloths_.size(); ++k)
        for (std::size_t i = 0; i < start[k]->size(); ++i) {
            const std::size_t g = std::size_t(first_vertex_[k]) + i;
            x0_[g] = (*start[k])[i];
            dx_[g] = (*predicted[k])[i] - x0_[g];
        }
    dx_predicted_ = dx_;
    contacts_ = &contacts_per_cloth;
    step_contacts_ = 0;
    const long long builds_before = builds_;
    ensureCandidates();
    repulse();
    // `clean`: the last CCD pass saw the final paths and found nothing.
    long long hits = 0;
    bool clean = false;
    for (int pass = 0; pass < settings_.impulse_passes && !clean; ++pass) {
        hits = detect();
        clean = hits == 0;
        if (!clean) respond();
    }
    if (!clean) hits = detect();
    if (hits > 0) {
        stats.unresolved = hits;
        // The unresolved pairs are contacts too, resolved by the zones.
        for (std::size_t k = 0; k < vf_.size(); ++k)
            if (vf_hit_[k].t >= 0) {
                const auto& t = triangles_[std::size_t(vf_[k].triangle)];
                const Index v[4] = {vf_[k].vertex, t[0], t[1], t[2]};
                countContact(v, 4);
            }
        for (std::size_t k = 0; k < ee_.size(); ++k)
            if (ee_hit_[k].t >= 0) {
                const auto &e = edges_[std::size_t(ee_[k].first)],
                           &f = edges_[std::size_t(ee_[k].second)];
                const Index v[4] = {e[0], e[1], f[0], f[1]};
                countContact(v, 4);
            }
        stats.zones = impactZones();
    }
    stats.rebuilt = builds_ != builds_before;
    stats.candidates = static_cast<long long>(vf_.size() + ee_.size());
    stats.contacts = step_contacts_;
    velocity_change.resize(cloths_.size());
    for (std::size_t k = 0; k < cloths_.size(); ++k) {
        velocity_change[k].assign(start[k]->size(), Vec3::Zero());
        for (std::size_t i = 0; i < start[k]->size(); ++i) {
            const std::size_t g = std::size_t(first_vertex_[k]) + i;
            if (inverse_mass_[g] == 0 || dx_[g] == dx_predicted_[g]) continue;
            (*predicted[k])[i] = x0_[g] + dx_[g];
            velocity_change[k][i] = (dx_[g] - dx_predicted_[g]) / h;
        }
    }
    contacts_ = nullptr;
    return stats;
}

}  // namespace tomato::contact
