#pragma once
// The scalar fields whose iso-surface is the liquid's surface (thesis sec. 7.2).
// Both are written as g(x), positive inside the liquid, with the iso level at 0:
//  - Thesis (eq. 7.1, after Clavet et al.): phi(x) = sum_j (1 - (r_j/h)^2)^(1/2) over the
//    particles j within h, and g = phi - alpha. phi has a bump at every particle, so flat
//    liquid looks dimpled.
//  - ZhuBridson (Zhu & Bridson 2005, "Animating sand as a fluid", sec. 3.1): the distance
//    to a sphere of radius r_p around the kernel-weighted mean x_bar of the neighbours,
//    g = r_p - |x - x_bar|, weights k(r/h) = (1 - (r/h)^2)^3. Flat where the particles
//    are a flat layer, which is what a liquid at rest looks like.
// alpha and r_p are set so that a flat layer of particles on a cubic lattice of spacing s
// has its surface half a spacing above the top layer (calibrateField): the liquid then
// encloses its own volume, s^3 per particle, wherever it is flat.
//
// A sample with no particle within h is outside: g = outsideValue().
#include <cmath>
#include <limits>

#include "core/types.h"

namespace tomato::surface {

enum class FieldKind { Thesis, ZhuBridson };

struct FieldParameters {
    FieldKind kind = FieldKind::ZhuBridson;
    Real support = 0;          // h: kernel support (the SPH radius)
    Real iso = 0;              // Thesis: alpha
    Real particle_radius = 0;  // ZhuBridson: r_p
    Real outsideValue() const { return kind == FieldKind::Thesis ? -iso : -support; }
};

// alpha (Thesis) or r_p (ZhuBridson) for particles of spacing s (see above).
FieldParameters calibrateField(FieldKind kind, Real support, Real spacing);

// Running sums of one sample over its neighbours, in the order they are met (the same
// order gives the same value bit for bit, wherever the neighbours came from).
struct FieldSums {
    Real sum = 0;                 // Thesis: sum of the eq. 7.1 terms; ZhuBridson: sum of weights
    Real wx = 0, wy = 0, wz = 0;  // ZhuBridson: weighted positions
    Real nearest_d2 = std::numeric_limits<Real>::infinity();
    Index nearest = -1;  // the sample's reference point (sec. 7.3): its nearest particle

    // Particle j at squared distance d2 (< h^2) and position p.
    void add(const FieldParameters& f, Real inv_h2, Real d2, const Vec3& p, Index j) {
        const Real q = 1 - d2 * inv_h2;
        if (f.kind == FieldKind::Thesis) {
            sum += std::sqrt(q);
        } else {
            const Real w = q * q * q;
            sum += w;
            wx += w * p.x(), wy += w * p.y(), wz += w * p.z();
        }
        if (d2 < nearest_d2) nearest_d2 = d2, nearest = j;
    }
    Real value(const FieldParameters& f, const Vec3& x) const {
        if (nearest < 0) return f.outsideValue();
        if (f.kind == FieldKind::Thesis) return sum - f.iso;
        const Real inv = 1 / sum;
        const Vec3 mean(wx * inv, wy * inv, wz * inv);
        return f.particle_radius - (x - mean).norm();
    }
};

// g at x from the particles `neighbours` (indices into x_particles), in that order.
template <class Indices>
FieldSums fieldSums(const FieldParameters& f, const Vec3& x, const Vec3Array& x_particles,
                    const Indices& neighbours) {
    FieldSums s;
    const Real h2 = f.support * f.support, inv_h2 = 1 / h2;
    for (Index j : neighbours) {
        const Real d2 = (x_particles[std::size_t(j)] - x).squaredNorm();
        if (d2 < h2) s.add(f, inv_h2, d2, x_particles[std::size_t(j)], j);
    }
    return s;
}

}  // namespace tomato::surface
