#include "contact/mapped_ccd.h"

#include <algorithm>
#include <cmath>

namespace tomato::contact {

namespace {

Vec3 unitNormalOf(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 n = (b - a).cross(c - a);
    const Real len = n.norm();
    return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

Vec3 lerp(const Vec3& x0, const Vec3& x1, Real t) { return x0 + t * (x1 - x0); }

// The point and the triangle at time t, and the point's projection on the triangle's plane.
struct Probe {
    bool over = false;        // on side s, over a point of the triangle
    bool on_surface = false;  // over a point that is no hole
    Real distance = 0;        // s d: the point's distance to the carrier on side s
    Real clearance = 0;       // s d - h: <= 0 once the point reached the thickened surface
    Real u = 1, v = 0, w = 0;
    Vec3 a, b, c, n_side;
};

Probe probe(const VertexFaceMotion& m, const MappedSurface& surface, Index tri, Real s, Real t,
            Real bary_tolerance, Real distance_tolerance) {
    Probe out;
    out.a = lerp(m.a0, m.a1, t), out.b = lerp(m.b0, m.b1, t), out.c = lerp(m.c0, m.c1, t);
    const Vec3 p = lerp(m.p0, m.p1, t);
    const Vec3 n = unitNormalOf(out.a, out.b, out.c);
    if (n.squaredNorm() == 0) return out;
    out.n_side = s * n;
    const Real d = out.n_side.dot(p - out.a);
    if (d < -distance_tolerance) return out;  // already on the other side
    const Vec3 e1 = out.b - out.a, e2 = out.c - out.a, q = p - out.a;
    const Real d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2);
    const Real den = d11 * d22 - d12 * d12;
    if (!(den > 0)) return out;
    const Real q1 = q.dot(e1), q2 = q.dot(e2);
    const Real v = (d22 * q1 - d12 * q2) / den, w = (d11 * q2 - d12 * q1) / den, u = 1 - v - w;
    if (u < -bary_tolerance || v < -bary_tolerance || w < -bary_tolerance) return out;
    out.u = std::max<Real>(u, 0), out.v = std::max<Real>(v, 0), out.w = std::max<Real>(w, 0);
    const Real sum = out.u + out.v + out.w;
    out.u /= sum, out.v /= sum, out.w /= sum;
    out.over = true;
    out.distance = d;
    const TexCoord st = surface.texCoord(tri, out.u, out.v, out.w);
    if (surface.map().isHole(st)) return out;
    out.on_surface = true;
    out.clearance = d - surface.map().sample(st).height;
    return out;
}

bool reached(const Probe& p) { return p.on_surface && p.clearance <= 0; }

}  // namespace

bool mappedVertexFaceCcd(const VertexFaceMotion& m, const MappedSurface& surface, Index tri,
                         Real eps, MappedHit* hit) {
    const Vec3 n0 = unitNormalOf(m.a0, m.b0, m.c0), n1 = unitNormalOf(m.a1, m.b1, m.c1);
    // 1. The side the point comes from.
    Real s = 1;
    {
        const Vec3 n = n0.squaredNorm() > 0 ? n0 : n1;
        const Real d0 = n.dot(m.p0 - m.a0);
        const Real scale = std::max<Real>(1, m.p0.cwiseAbs().maxCoeff());
        if (std::abs(d0) > 1e-12 * scale) {
            s = d0 > 0 ? 1 : -1;
        } else {
            const Vec3 rel = (m.p1 - m.p0) - ((m.a1 - m.a0) + (m.b1 - m.b0) + (m.c1 - m.c0)) / 3;
            s = n.dot(rel) < 0 ? 1 : -1;
        }
    }
    // 2. The carrier itself.
    VertexFaceHit base{};
    const bool base_hit = vertexFaceCcd(m, eps, &base);
    const Real size = std::max({(m.b0 - m.a0).norm(), (m.c0 - m.a0).norm(), (m.b1 - m.a1).norm(),
                                (m.c1 - m.a1).norm(), Real(1e-300)});
    const Real bary_tolerance = eps, distance_tolerance = 1e-9 * std::max<Real>(1, size);
    const auto finish = [&](Real t, Real u, Real v, Real w) {
        if (!hit) return true;
        hit->t = t, hit->u = u, hit->v = v, hit->w = w, hit->side = s;
        const Vec3 a = lerp(m.a0, m.a1, t), b = lerp(m.b0, m.b1, t), c = lerp(m.c0, m.c1, t);
        Vec3 n = unitNormalOf(a, b, c);
        if (n.squaredNorm() == 0) n = n0.squaredNorm() > 0 ? n0 : n1;
        hit->contact = surface.at(tri, u, v, w, a, b, c, s * n);
        return true;
    };
    const auto baseSolid = [&] {
        return base_hit && !surface.map().isHole(surface.texCoord(tri, base.u, base.v, base.w));
    };
    const Real H = surface.maxHeight(tri);
    if (!(H > 0)) return baseSolid() ? finish(base.t, base.u, base.v, base.w) : false;

    // 3. Where the point enters the slab of thickness H over the triangle.
    Real t_entry = -1;
    VertexFaceMotion lifted = m;
    lifted.a0 += s * H * n0, lifted.b0 += s * H * n0, lifted.c0 += s * H * n0;
    lifted.a1 += s * H * n1, lifted.b1 += s * H * n1, lifted.c1 += s * H * n1;
    VertexFaceHit top{};
    const Probe start = probe(m, surface, tri, s, 0, bary_tolerance, distance_tolerance);
    const bool starts_inside = start.over && start.distance <= H;
    if (starts_inside)
        t_entry = 0;
    else if (vertexFaceCcd(lifted, eps, &top))
        t_entry = top.t;
    else if (base_hit)
        t_entry = 0;  // entering the slab through its rim: search the whole way to the base
    if (t_entry < 0) return false;
    const Real t_end = base_hit ? base.t : 1;
    t_entry = std::min(t_entry, t_end);

    // 4. The first contact with the thickened surface on [t_entry, t_end].
    constexpr int kSamples = 16;
    Probe prev = probe(m, surface, tri, s, t_entry, bary_tolerance, distance_tolerance);
    if (reached(prev)) return finish(t_entry, prev.u, prev.v, prev.w);
    Real t_prev = t_entry;
    for (int k = 1; k <= kSamples; ++k) {
        const Real t_k = t_entry + (t_end - t_entry) * Real(k) / kSamples;
        Probe cur = probe(m, surface, tri, s, t_k, bary_tolerance, distance_tolerance);
        if (reached(cur)) {
            Real lo = t_prev, hi = t_k;
            for (int it = 0; it < 40; ++it) {
                const Real mid = 0.5 * (lo + hi);
                Probe pm = probe(m, surface, tri, s, mid, bary_tolerance, distance_tolerance);
                if (reached(pm))
                    hi = mid, cur = pm;
                else
                    lo = mid;
            }
            return finish(hi, cur.u, cur.v, cur.w);
        }
        t_prev = t_k;
    }
    // The carrier is reached off a hole: a contact there at the latest.
    if (baseSolid()) return finish(base.t, base.u, base.v, base.w);
    return false;
}

}  // namespace tomato::contact
