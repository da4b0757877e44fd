#include "scene/membrane_samples.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "fluid/triangle_samples.h"

namespace tomato {

MembraneSamples::MembraneSamples(const Vec3Array& rest,
                                 const std::vector<std::array<Index, 3>>& triangles, Real spacing,
                                 const contact::MappedSurface* map) {
    std::vector<Vec3> weights;
    std::vector<std::pair<std::array<std::int64_t, 3>, std::size_t>> keyed;
    const Real q = 1 / (0.25 * spacing);
    for (std::size_t k = 0; k < triangles.size(); ++k) {
        const auto& t = triangles[k];
        const Vec3 &a = rest[t[0]], &b = rest[t[1]], &c = rest[t[2]];
        const Real area = 0.5 * (b - a).cross(c - a).norm();
        if (area <= 0) continue;  // degenerate: covers nothing
        weights.clear();
        fluid::appendTriangleSampleWeights(a, b, c, spacing, weights);
        for (const Vec3& w : weights) {
            if (map && Index(k) < map->triangleCount() &&
                map->map().sample(map->texCoord(Index(k), w[0], w[1], w[2])).hole)
                continue;  // over a hole: the liquid goes through there
            const Vec3 x = w[0] * a + w[1] * b + w[2] * c;
            keyed.push_back(
                {{std::llround(x.x() * q), std::llround(x.y() * q), std::llround(x.z() * q)},
                 samples_.size()});
            samples_.push_back({t, w, area});
        }
    }
    // One sample where neighbouring triangles both put one (their shared edges and
    // corners), as MeshBoundary does; stable, so the kept one is the first triangle's.
    std::stable_sort(keyed.begin(), keyed.end(),
                     [](const auto& l, const auto& r) { return l.first < r.first; });
    std::vector<Sample> unique;
    for (std::size_t k = 0; k < keyed.size(); ++k)
        if (k == 0 || keyed[k].first != keyed[k - 1].first)
            unique.push_back(samples_[keyed[k].second]);
    samples_ = std::move(unique);
}

void MembraneSamples::appendPositions(const Vec3Array& x, Vec3Array& out) const {
    for (const Sample& s : samples_)
        out.push_back(s.weight[0] * x[s.vertex[0]] + s.weight[1] * x[s.vertex[1]] +
                      s.weight[2] * x[s.vertex[2]]);
}

void MembraneSamples::appendVelocities(const Vec3Array& x0, const Vec3Array& x1, Real h,
                                       Vec3Array& out) const {
    const Real inv = h > 0 ? 1 / h : 0;
    for (const Sample& s : samples_) {
        Vec3 d = Vec3::Zero();
        for (int k = 0; k < 3; ++k) d += s.weight[k] * (x1[s.vertex[k]] - x0[s.vertex[k]]);
        out.push_back(inv * d);
    }
}

void MembraneSamples::appendPsi(const Vec3Array& x, const std::vector<Real>& psi_rest,
                                std::size_t first, std::vector<Real>& out) const {
    for (std::size_t k = 0; k < samples_.size(); ++k) {
        const Sample& s = samples_[k];
        const Vec3 &a = x[s.vertex[0]], &b = x[s.vertex[1]], &c = x[s.vertex[2]];
        out.push_back(psi_rest[first + k] * (0.5 * (b - a).cross(c - a).norm()) / s.rest_area);
    }
}

void MembraneSamples::spreadImpulses(const Vec3Array& impulses, Index first,
                                     Vec3Array& vertex_impulses) const {
    for (std::size_t k = 0; k < samples_.size(); ++k) {
        const Sample& s = samples_[k];
        const Vec3& j = impulses[std::size_t(first) + k];
        for (int c = 0; c < 3; ++c) vertex_impulses[s.vertex[c]] += s.weight[c] * j;
    }
}

}  // namespace tomato
