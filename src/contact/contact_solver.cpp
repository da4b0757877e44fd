#include "contact/contact_solver.h"

#include <algorithm>
#include <cmath>

#include "contact/ccd.h"
#include "contact/coulomb_impulse.h"
#include "contact/mapped_ccd.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace tomato::contact {

namespace {

struct TrianglePoints {
    Vec3 a0, b0, c0, a1, b1, c1;
};

TrianglePoints pointsOf(const Membrane& m, Index tri) {
    const auto& t = (*m.triangles)[std::size_t(tri)];
    const Vec3Array& x0 = *m.x_start;
    const Vec3Array& x1 = *m.x_end;
    return {x0[t[0]], x0[t[1]], x0[t[2]], x1[t[0]], x1[t[1]], x1[t[2]]};
}

Vec3 unitNormal(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 n = (b - a).cross(c - a);
    const Real len = n.norm();
    return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

}  // namespace

void ContactSolver::setMembranes(std::vector<Membrane> membranes) {
    membranes_ = std::move(membranes);
    ranges_.clear();
    for (std::size_t k = 0; k < membranes_.size(); ++k)
        ranges_.push_back({membranes_[k].first_triangle, int(k)});
    std::sort(ranges_.begin(), ranges_.end());
}

std::pair<int, Index> ContactSolver::locate(Index g) const {
    auto it = std::upper_bound(ranges_.begin(), ranges_.end(), std::pair<Index, int>{g, 1 << 30});
    if (it == ranges_.begin()) return {-1, 0};
    --it;
    const Membrane& m = membranes_[std::size_t(it->second)];
    const Index local = g - it->first;
    if (local >= Index(m.triangles->size())) return {-1, 0};
    return {it->second, local};
}

void ContactSolver::earliestHits(const Vec3& a, const Vec3& b, std::size_t begin, std::size_t end,
                                 const std::vector<Hit>& skip, std::vector<Hit>& out) const {
    out.clear();
    Real t_min = 2;
    for (std::size_t k = begin; k < end; ++k) {
        const auto [mi, tri] = locate(sorted_[k].triangle);
        if (mi < 0) continue;
        bool skipped = false;
        for (const Hit& s : skip) skipped |= (s.membrane == mi && s.triangle == tri);
        if (skipped) continue;
        const Membrane& mb = membranes_[std::size_t(mi)];
        const TrianglePoints tp = pointsOf(mb, tri);
        VertexFaceMotion motion{a, tp.a0, tp.b0, tp.c0, b, tp.a1, tp.b1, tp.c1};
        Hit found;
        found.membrane = mi, found.triangle = tri;
        if (mb.surface) {
            MappedHit mh;
            if (!mappedVertexFaceCcd(motion, *mb.surface, tri, settings_.epsilon, &mh)) continue;
            found.t = mh.t, found.u = mh.u, found.v = mh.v, found.w = mh.w;
            found.mapped = true, found.side = mh.side, found.map = mh.contact;
        } else {
            VertexFaceHit vf{};
            if (!vertexFaceCcd(motion, settings_.epsilon, &vf)) continue;
            found.t = vf.t, found.u = vf.u, found.v = vf.v, found.w = vf.w;
        }
        const Hit& hit = found;
        if (hit.t < t_min - settings_.same_time) {
            // A clearly earlier hit: the ones kept so far come later than it.
            std::erase_if(out, [&](const Hit& h) { return h.t > hit.t + settings_.same_time; });
            t_min = hit.t;
        } else if (hit.t > t_min + settings_.same_time) {
            continue;
        }
        t_min = std::min(t_min, hit.t);
        out.push_back(found);
    }
}

void ContactSolver::respond(const std::vector<Hit>& hits, const Vec3& a, Vec3& x, Vec3& v,
                            Real mass, Real h, Real offset, std::vector<VertexImpulse>& out) const {
    // The earliest of the simultaneous hits places the particle.
    std::size_t primary = 0;
    for (std::size_t j = 1; j < hits.size(); ++j)
        if (hits[j].t < hits[primary].t) primary = j;
    const Real k = Real(hits.size());
    const Vec3 path = x - a;
    Vec3 n_t = Vec3::Zero(), n_end = Vec3::Zero(), v_tri = Vec3::Zero();
    Vec3 n_first = Vec3::Zero(), n_first_end = Vec3::Zero();
    Real inv_tri = 0;
    Real mu_s = 0, mu_d = 0, restitution = 0;
    for (std::size_t j = 0; j < hits.size(); ++j) {
        const Hit& hit = hits[j];
        const Membrane& m = membranes_[std::size_t(hit.membrane)];
        const TrianglePoints tp = pointsOf(m, hit.triangle);
        const Real t = hit.t;
        const Vec3 at = tp.a0 + t * (tp.a1 - tp.a0), bt = tp.b0 + t * (tp.b1 - tp.b0),
                   ct = tp.c0 + t * (tp.c1 - tp.c0);
        const Vec3 nt = unitNormal(at, bt, ct);
        // The triangle point's velocity over the step (linear motion, sec. 6.2.2).
        const Vec3 vp =
            (hit.u * (tp.a1 - tp.a0) + hit.v * (tp.b1 - tp.b0) + hit.w * (tp.c1 - tp.c0)) / h;
        // The side the particle came from: where it was at t, or, when it started on the
        // plane (resting contact), the side its relative motion comes from.
        const Vec3 n0 = unitNormal(tp.a0, tp.b0, tp.c0);
        const Real d0 = n0.dot(a - tp.a0);
        const Real scale = std::max<Real>(1, a.cwiseAbs().maxCoeff());
        Real side = d0 > 0 ? 1 : -1;
        if (std::abs(d0) <= 1e-12 * scale) side = nt.dot(path / h - vp) < 0 ? 1 : -1;
        if (hit.mapped) side = hit.side;
        // On a map, the thickened surface's normal (sec. 6.4.1), already on the side.
        const Vec3 n_hit = hit.mapped ? hit.map.normal : Vec3(side * nt);
        n_t += n_hit;
        const Vec3 ne = side * unitNormal(tp.a1, tp.b1, tp.c1);
        n_end += ne;
        if (j == primary) n_first = n_hit, n_first_end = ne;
        v_tri += vp / k;
        if (m.inverse_masses) {
            const auto& tri = (*m.triangles)[std::size_t(hit.triangle)];
            const std::vector<Real>& im = *m.inverse_masses;
            const std::vector<int>& load = load_[std::size_t(hit.membrane)];
            const auto share = [&](Index q) { return im[q] * Real(std::max(1, load[q])); };
            inv_tri += (hit.u * hit.u * share(tri[0]) + hit.v * hit.v * share(tri[1]) +
                        hit.w * hit.w * share(tri[2])) /
                       (k * k);
        }
        // Eq. 6.13's f_n and f_t from the map scale the restitution and the friction cone.
        const Real fn = hit.mapped ? hit.map.normal_scale : 1;
        const Real ft = hit.mapped ? hit.map.tangential_scale : 1;
        mu_s = std::max(mu_s, ft * m.static_friction);
        mu_d = std::max(mu_d, ft * m.dynamic_friction);
        restitution = std::max(restitution, fn * settings_.restitution);
    }
    // Fig. 6.3: the averaged normal of the triangles met on a shared edge or vertex; if
    // they cancel (a fold met from both sides) the first triangle's own.
    Vec3 n = n_t.norm() > 1e-9 ? Vec3(n_t.normalized()) : n_first;
    if (n.squaredNorm() == 0) n = path.norm() > 0 ? Vec3(-path.normalized()) : Vec3(0, 1, 0);
    Vec3 n1 = n_end.norm() > 1e-9 ? Vec3(n_end.normalized()) : n_first_end;
    if (n1.squaredNorm() == 0) n1 = n;

    // Eq. 6.12 along the normal, with the normal impulse keeping `restitution` of the
    // approach speed, and eq. 6.13's tangential friction as a Coulomb cone.
    const Real inv_p = mass > 0 ? 1 / mass : 0;
    const Real inv_sum = inv_p + inv_tri;
    const Vec3 impulse = coulombImpulse(v - v_tri, n, inv_sum, restitution, mu_s, mu_d);
    v += inv_p * impulse;
    for (const Hit& hit : hits)
        if (membranes_[std::size_t(hit.membrane)].impulses)
            out.push_back({hit.membrane, hit.triangle, hit.u, hit.v, hit.w, -impulse / k});

    // Sec. 6.2.2: the particle stays on the triangle, frozen at its position at t + h, on
    // the side it came from; on a map, on the thickened surface there (sec. 6.4.1).
    const Hit& p = hits[primary];
    const TrianglePoints tp = pointsOf(membranes_[std::size_t(p.membrane)], p.triangle);
    x = p.u * tp.a1 + p.v * tp.b1 + p.w * tp.c1 + offset * n1;
    if (p.mapped) x += p.map.lift * n_first_end;
}

long long ContactSolver::resolve(const ParticlePaths& p,
                                 const std::vector<spatial::CandidatePair>& pairs, Real h) {
    unresolved_ = 0;
    if (pairs.empty() || membranes_.empty() || !(h > 0)) return 0;
    const Index n = Index(p.x_start->size());
    sorted_ = pairs;
    if (!std::is_sorted(sorted_.begin(), sorted_.end(),
                        [](const auto& l, const auto& r) { return l.point < r.point; }))
        std::stable_sort(sorted_.begin(), sorted_.end(),
                         [](const auto& l, const auto& r) { return l.point < r.point; });
    std::vector<std::size_t> first(std::size_t(n) + 1, 0);
    for (const spatial::CandidatePair& c : sorted_)
        if (c.point >= 0 && c.point < n) ++first[std::size_t(c.point) + 1];
    for (Index i = 0; i < n; ++i) first[std::size_t(i) + 1] += first[std::size_t(i)];

    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    thread_impulses_.resize(std::size_t(threads));
    for (auto& t : thread_impulses_) t.clear();
    long long contacts = 0, unresolved = 0;
    const Real offset = p.offset >= 0 ? p.offset : settings_.offset;
    const Vec3Array& x0 = *p.x_start;
    Vec3Array& x1 = *p.x_end;
    Vec3Array& v1 = *p.v;
    // First hits of every particle with candidates (kept for the response), then the load
    // of each vertex: how many particles hit a triangle around it in this step. Each
    // particle then meets the triangle point with the vertex masses divided by their load
    // (mass splitting): k particles landing together on a triangle share its mass and end
    // with the velocity of one inelastic collision of all of them, instead of each pushing
    // the whole triangle (which would pass it k times the momentum the first one does).
    active_.clear();
    for (Index i = 0; i < n; ++i)
        if (first[std::size_t(i) + 1] > first[std::size_t(i)]) active_.push_back(i);
    const Index n_active = Index(active_.size());
    first_hits_.assign(std::size_t(n_active), {});
#pragma omp parallel num_threads(threads)
    {
        std::vector<Hit> none;
#pragma omp for schedule(static)
        for (Index k = 0; k < n_active; ++k) {
            const Index i = active_[std::size_t(k)];
            earliestHits(x0[i], x1[i], first[std::size_t(i)], first[std::size_t(i) + 1], none,
                         first_hits_[std::size_t(k)]);
        }
    }
    load_.resize(membranes_.size());
    for (std::size_t m = 0; m < membranes_.size(); ++m)
        load_[m].assign(membranes_[m].inverse_masses ? membranes_[m].inverse_masses->size() : 0, 0);
    for (const std::vector<Hit>& hits : first_hits_)
        for (const Hit& hit : hits) {
            std::vector<int>& load = load_[std::size_t(hit.membrane)];
            if (load.empty()) continue;
            const auto& tri =
                (*membranes_[std::size_t(hit.membrane)].triangles)[std::size_t(hit.triangle)];
            for (Index q : tri) ++load[q];
        }
        // Contiguous blocks of particles per thread (schedule static), each thread's impulses in
        // particle order: concatenated in thread order they are in particle order.
#pragma omp parallel num_threads(threads) reduction(+ : contacts, unresolved)
    {
        int tid = 0;
#ifdef _OPENMP
        tid = omp_get_thread_num();
#endif
        std::vector<VertexImpulse>& out = thread_impulses_[std::size_t(tid)];
        std::vector<Hit> hits, done;
#pragma omp for schedule(static)
        for (Index k = 0; k < n_active; ++k) {
            const Index i = active_[std::size_t(k)];
            const std::size_t b = first[std::size_t(i)], e = first[std::size_t(i) + 1];
            done.clear();
            hits = first_hits_[std::size_t(k)];
            for (int pass = 0;; ++pass) {
                if (pass > 0) earliestHits(x0[i], x1[i], b, e, done, hits);
                if (hits.empty()) break;
                if (pass == settings_.passes) {
                    x1[i] = x0[i];  // still blocked: stays where it was at t
                    ++unresolved;
                    break;
                }
                respond(hits, x0[i], x1[i], v1[i], p.mass, h, offset, out);
                ++contacts;
                done.insert(done.end(), hits.begin(), hits.end());
            }
        }
    }
    for (const auto& list : thread_impulses_)
        for (const VertexImpulse& q : list) {
            const Membrane& m = membranes_[std::size_t(q.membrane)];
            const auto& tri = (*m.triangles)[std::size_t(q.triangle)];
            Vec3Array& buf = *m.impulses;
            buf[tri[0]] += q.u * q.impulse;
            buf[tri[1]] += q.v * q.impulse;
            buf[tri[2]] += q.w * q.impulse;
        }
    unresolved_ = unresolved;
    return contacts;
}

}  // namespace tomato::contact
