#include "cloth/force_model.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "cloth/air_friction.h"
#include "cloth/damping_force.h"
#include "cloth/parallel.h"
#include "cloth/spring_force.h"
#include "core/error.h"

namespace tomato::cloth {

ForceModel::ForceModel(std::vector<Spring> springs, std::vector<Real> masses,
                       std::vector<char> pinned, const Material& material)
    : springs_(std::move(springs)),
      masses_(std::move(masses)),
      pinned_(std::move(pinned)),
      material_(material) {
    const std::size_t n = masses_.size();
    if (pinned_.empty()) pinned_.assign(n, 0);
    if (pinned_.size() != n) throw InputError("pinned mask size does not match the vertex count");
    inv_masses_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (!(masses_[i] > 0) || !std::isfinite(masses_[i]))
            throw InputError("cloth vertex " + std::to_string(i) + " has mass " +
                             std::to_string(masses_[i]) + ", must be > 0");
        inv_masses_[i] = pinned_[i] ? 0 : 1 / masses_[i];
        if (!pinned_[i])
            free_mass_ += masses_[i], free_count_ += 1, free_inv_mass_ += inv_masses_[i];
    }
    external_.assign(n, Vec3::Zero());
    // Vertex -> incident springs (counting sort keeps spring order inside each vertex).
    incident_offsets_.assign(n + 1, 0);
    for (const Spring& s : springs_) {
        if (s.i < 0 || s.j < 0 || std::size_t(s.i) >= n || std::size_t(s.j) >= n || s.i == s.j)
            throw InputError("spring joins invalid vertices " + std::to_string(s.i) + ", " +
                             std::to_string(s.j));
        ++incident_offsets_[s.i + 1], ++incident_offsets_[s.j + 1];
    }
    for (std::size_t i = 0; i < n; ++i) incident_offsets_[i + 1] += incident_offsets_[i];
    incident_.resize(incident_offsets_[n]);
    std::vector<Index> fill(incident_offsets_.begin(), incident_offsets_.end() - 1);
    for (Index s = 0; s < Index(springs_.size()); ++s) {
        incident_[fill[springs_[s].i]++] = 2 * s;
        incident_[fill[springs_[s].j]++] = 2 * s + 1;
    }
    spring_force_.resize(springs_.size());
    packed_.reserve(springs_.size());
    incident_stiffness_.assign(n, 0);
    for (const Spring& sp : springs_) {
        packed_.push_back({sp.i, sp.j, sp.stiffness, sp.rest});
        incident_stiffness_[sp.i] += sp.stiffness, incident_stiffness_[sp.j] += sp.stiffness;
    }
}

bool ForceModel::scatterProjectedFast(const Vec3Array& x, const Vec3Array& v, Vec3Array& f) const {
    // Eq. 9.7 + eq. 9.10 fused, as the plain textbook loop: one length and one division per
    // spring for both terms, and the spring energy on the way (one multiply-add). No
    // branch for degenerate springs: the smallest l - 1e-12 L is tracked instead (a minsd),
    // and when a spring has collapsed (or l is NaN) the caller redoes the pass with
    // scatterProjected. For non-degenerate springs both compute the same operations in
    // the same order, and so does the generic spring_total path: bitwise equal.
    // (Measured on this machine: the degenerate-spring branches, the registers trick for
    // the run's first vertex and four energy partial sums cost ~20 % of the loop; a
    // chunked packet-sqrt variant was slower still, the gathers dominate.)
    const Real d = material_.damping;
    Real energy = 0, margin = std::numeric_limits<Real>::max();
    for (const PackedSpring& s : packed_) {
        const Vec3 r = x[s.j] - x[s.i];
        const Real l = r.norm();
        const Real stretch = l - s.rest;
        margin = std::min(margin, l - 1e-12 * s.rest);  // > 0: the spring has a direction
        const Real inv_l = 1 / l;
        const Real c = (s.stiffness * stretch + d * (v[s.j] - v[s.i]).dot(r) * inv_l) * inv_l;
        energy += s.stiffness * stretch * stretch;
        const Vec3 fs = c * r;
        f[s.i] += fs;
        f[s.j] -= fs;
    }
    if (!(margin > 0)) return false;
    if (record_armed_)
        record_armed_ = false, recorded_x_ = x.data(), recorded_energy_ = 0.5 * energy;
    return true;
}

void ForceModel::scatterProjected(const Vec3Array& x, const Vec3Array& v, Vec3Array& f) const {
    // The careful version of scatterProjectedFast, for passes with a collapsed spring.
    const Real d = material_.damping;
    Real energy = 0;
    for (const PackedSpring& s : packed_) {
        const Vec3 r = x[s.j] - x[s.i];
        const Real l = r.norm();
        const Real stretch = l - s.rest;
        energy += s.stiffness * stretch * stretch;
        Real c;
        if (l != 0) [[likely]] {
            const Real inv_l = 1 / l;
            const Real spring = springHasDirection(l, s.rest) ? s.stiffness * stretch : 0;
            c = (spring + d * (v[s.j] - v[s.i]).dot(r) * inv_l) * inv_l;
        } else {
            c = s.rest == 0 ? s.stiffness : 0;  // f = k r (= 0) for a zero-length spring
        }
        const Vec3 fs = c * r;
        f[s.i] += fs;
        f[s.j] -= fs;
    }
    if (record_armed_)
        record_armed_ = false, recorded_x_ = x.data(), recorded_energy_ = 0.5 * energy;
}

void ForceModel::setDragForce(Index vertex, const Vec3& target, Real stiffness) {
    if (vertex < 0 || vertex >= vertexCount())
        throw InputError("drag force on vertex " + std::to_string(vertex) + " outside the cloth");
    for (DragForce& d : drags_)
        if (d.vertex == vertex) {
            d.target = target, d.stiffness = stiffness;
            return;
        }
    drags_.push_back({vertex, target, stiffness});
}

void ForceModel::accumulate(const Vec3Array& x, const Vec3Array& v, Vec3Array& f,
                            bool vertex_terms) const {
    const Index n = vertexCount();
    f.resize(n);
    const DampingModel dm = material_.damping_model;
    const Real d = material_.damping;
    const bool spring_damping = dm == DampingModel::Spring || dm == DampingModel::Projected;
    // Per-vertex terms first: gravity, point damping (eq. 9.9), air friction, external buffer.
    const Real point_d = (vertex_terms && dm == DampingModel::Point) ? d : 0;
    const Real air = vertex_terms ? material_.air_friction : 0;
    const Vec3 g = vertex_terms ? gravity_ : Vec3::Zero();
    const bool use_external = vertex_terms && external_used_;  // else all zero: skip the read
    const auto vertex_force = [&](Index i) {
        Vec3 fi = masses_[i] * g;
        if (use_external) fi += external_[i];
        if (point_d != 0) fi -= point_d * v[i];
        if (air != 0) fi += airFriction(air, v[i], material_.wind);
        return fi;
    };
    const auto spring_total = [&](const Spring& s) -> Vec3 {
        if (dm != DampingModel::Projected) {
            Vec3 fs = springForce(x[s.i], x[s.j], s.stiffness, s.rest);
            if (spring_damping) fs += dampingForce(dm, d, x[s.i], x[s.j], v[s.i], v[s.j]);
            return fs;
        }
        // Eq. 9.7 + eq. 9.10 fused: one length and one division for both terms (the hot
        // loop of every explicit step). Same values as springForce + dampingForce.
        const Vec3 r = x[s.j] - x[s.i];
        const Real l = r.norm();
        if (l == 0) return s.rest == 0 ? Vec3(s.stiffness * r) : Vec3::Zero();
        const Real inv_l = 1 / l;
        const Real spring = springHasDirection(l, s.rest) ? s.stiffness * (l - s.rest) : 0;
        const Real damp = d * (v[s.j] - v[s.i]).dot(r) * inv_l;
        return ((spring + damp) * inv_l) * r;
    };
    const Index ns = static_cast<Index>(springs_.size());
    if (omp_get_max_threads() == 1) {
        for (Index i = 0; i < n; ++i) f[i] = vertex_force(i);
        if (dm == DampingModel::Projected) {
            // Both record the spring energy when armed.
            if (!scatterProjectedFast(x, v, f)) {
                for (Index i = 0; i < n; ++i) f[i] = vertex_force(i);
                scatterProjected(x, v, f);
            }
        } else {
            for (Index s = 0; s < ns; ++s) {
                const Spring& sp = springs_[s];
                const Vec3 fs = spring_total(sp);
                f[sp.i] += fs;
                f[sp.j] -= fs;
            }
        }
    } else {
#pragma omp parallel if (n >= kParallelMinimum)
        {
#pragma omp for schedule(static)
            for (Index s = 0; s < ns; ++s) spring_force_[s] = spring_total(springs_[s]);
#pragma omp for schedule(static)
            for (Index i = 0; i < n; ++i) {
                Vec3 fi = vertex_force(i);
                for (Index e = incident_offsets_[i]; e < incident_offsets_[i + 1]; ++e) {
                    const Index code = incident_[e];
                    if (code & 1)
                        fi -= spring_force_[code >> 1];
                    else
                        fi += spring_force_[code >> 1];
                }
                f[i] = fi;
            }
        }
    }
    record_armed_ = false;  // only the first pass of a step may record
    if (vertex_terms)
        for (const DragForce& dr : drags_)
            f[dr.vertex] += dr.stiffness * (dr.target - x[dr.vertex]);
}

void ForceModel::computeForces(const Vec3Array& x, const Vec3Array& v, Vec3Array& f) const {
    accumulate(x, v, f, true);
}

void ForceModel::computeInternalForces(const Vec3Array& x, const Vec3Array& v, Vec3Array& f) const {
    accumulate(x, v, f, false);
}

void ForceModel::computeAccelerations(const Vec3Array& x, const Vec3Array& v, Vec3Array& a) const {
    computeForces(x, v, a);
    const Index n = vertexCount();
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
    for (Index i = 0; i < n; ++i) a[i] *= inv_masses_[i];
}

Real ForceModel::kineticEnergy(const Vec3Array& v) const {
    Real e = 0;
    for (Index i = 0; i < vertexCount(); ++i) e += 0.5 * masses_[i] * v[i].squaredNorm();
    return e;
}

Real ForceModel::springEnergy(const Vec3Array& x) const {
    const Real* xp = x.data()->data();
    Real e = 0;
    for (const PackedSpring& s : packed_) {
        const Index a = 3 * s.i, b = 3 * s.j;
        const Real rx = xp[b] - xp[a], ry = xp[b + 1] - xp[a + 1], rz = xp[b + 2] - xp[a + 2];
        const Real stretch = std::sqrt(rx * rx + ry * ry + rz * rz) - s.rest;
        e += s.stiffness * stretch * stretch;
    }
    return 0.5 * e;
}

Real ForceModel::gravityEnergy(const Vec3Array& x) const {
    Real e = 0;
    for (Index i = 0; i < vertexCount(); ++i) e -= masses_[i] * gravity_.dot(x[i]);
    return e;
}

Real ForceModel::dragEnergy(const Vec3Array& x) const {
    Real e = 0;
    for (const DragForce& d : drags_)
        e += 0.5 * d.stiffness * (d.target - x[d.vertex]).squaredNorm();
    return e;
}

}  // namespace tomato::cloth
