#include "surface/visibility_correction.h"

#include <algorithm>
#include <cmath>

namespace tomato::surface {

bool segmentMeetsTriangle(const Vec3& a, const Vec3& b, const Vec3& p0, const Vec3& p1,
                          const Vec3& p2, Real& t) {
    // Moller-Trumbore, with a small tolerance on the barycentric coordinates so that a
    // segment through the shared edge of two triangles meets one of them.
    const Vec3 d = b - a, e1 = p1 - p0, e2 = p2 - p0;
    const Vec3 q = d.cross(e2);
    const Real det = e1.dot(q);
    const Real scale = e1.norm() * e2.norm() * d.norm();
    if (!(std::abs(det) > 1e-14 * scale)) return false;  // parallel or degenerate
    const Real inv = 1 / det;
    const Vec3 s = a - p0;
    const Real u = s.dot(q) * inv;
    constexpr Real tol = 1e-9;
    if (u < -tol || u > 1 + tol) return false;
    const Vec3 r = s.cross(e1);
    const Real v = d.dot(r) * inv;
    if (v < -tol || u + v > 1 + tol) return false;
    t = e2.dot(r) * inv;
    return t >= 0 && t <= 1;
}

bool VisibilityCorrection::setMembranes(const std::vector<TriangleView>& membranes, Real cell) {
    hash_.setParticleRadius(cell);
    hash_.beginStep();
    positions_.clear(), tris_.clear(), first_.clear();
    bool any = false;
    for (const TriangleView& m : membranes) {
        if (m.positions == nullptr || m.triangles == nullptr || m.triangles->empty()) continue;
        first_.push_back(
            hash_.triangles().add(*m.positions, *m.positions, *m.triangles, hash_.epsilon()));
        positions_.push_back(m.positions);
        tris_.push_back(m.triangles);
        any = true;
    }
    if (any) hash_.insertTriangles();
    return any;
}

Index VisibilityCorrection::referenceOf(const SampleGrid& grid, Index b, int lx, int ly,
                                        int lz) const {
    const Index own = grid.nearest[std::size_t(grid.flat(b, grid.local(lx, ly, lz)))];
    if (own >= 0) return own;
    const int B = grid.blockSamples();
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const int x = lx + dx, y = ly + dy, z = lz + dz;
                const int ox = x < 0 ? -1 : x >= B, oy = y < 0 ? -1 : y >= B,
                          oz = z < 0 ? -1 : z >= B;
                const Index nb = grid.neighbour(b, ox, oy, oz);
                if (nb < 0 || !grid.evaluated[std::size_t(nb)]) continue;
                const Index r = grid.nearest[std::size_t(
                    grid.flat(nb, grid.local(x - ox * B, y - oy * B, z - oz * B)))];
                if (r >= 0) return r;
            }
    return -1;
}

long long VisibilityCorrection::correctBorder(SampleGrid& grid, const Vec3Array& particles) {
    if (first_.empty()) return 0;
    const Index blocks = grid.blockCount();
    const int B = grid.blockSamples(), side = grid.haloSide();
    std::vector<Index> count(std::size_t(blocks) + 1, 0);
    std::vector<std::vector<Query>> per_block(static_cast<std::size_t>(blocks));
    // A sample belongs to a border cube when some sample of the 3x3x3 around it (they
    // all share a cube with it) lies on the other side of the iso level.
#pragma omp parallel
    {
        std::vector<Real> halo(static_cast<std::size_t>(side * side * side));
#pragma omp for schedule(dynamic, 16)
        for (Index b = 0; b < blocks; ++b) {
            bool any_evaluated = false;
            for (int k = 0; k < 27 && !any_evaluated; ++k) {
                const Index nb = grid.neighbour(b, k % 3 - 1, (k / 3) % 3 - 1, k / 9 - 1);
                any_evaluated = nb >= 0 && grid.evaluated[std::size_t(nb)];
            }
            if (!any_evaluated) continue;
            grid.gatherHalo(b, grid.value, halo.data());
            auto at = [&](int x, int y, int z) {
                return halo[std::size_t((z + 1) * side * side + (y + 1) * side + (x + 1))];
            };
            std::vector<Query>& out = per_block[std::size_t(b)];
            for (int lz = 0; lz < B; ++lz)
                for (int ly = 0; ly < B; ++ly)
                    for (int lx = 0; lx < B; ++lx) {
                        const bool in = at(lx, ly, lz) > 0;
                        bool border = false;
                        for (int dz = -1; dz <= 1 && !border; ++dz)
                            for (int dy = -1; dy <= 1 && !border; ++dy)
                                for (int dx = -1; dx <= 1 && !border; ++dx)
                                    border = (at(lx + dx, ly + dy, lz + dz) > 0) != in;
                        if (!border) continue;
                        const Index r = referenceOf(grid, b, lx, ly, lz);
                        if (r >= 0) out.push_back({grid.flat(b, grid.local(lx, ly, lz)), r});
                    }
        }
    }
    std::vector<Query> queries;
    for (const auto& q : per_block) queries.insert(queries.end(), q.begin(), q.end());
    return run(grid, particles, queries, nullptr);
}

long long VisibilityCorrection::correctBlocks(SampleGrid& grid, const Vec3Array& particles,
                                              const std::vector<Index>& blocks,
                                              std::vector<std::uint8_t>& liquid_side) {
    if (first_.empty()) return 0;
    const int B = grid.blockSamples();
    std::vector<Query> queries;
    for (Index b : blocks)
        for (int lz = 0; lz < B; ++lz)
            for (int ly = 0; ly < B; ++ly)
                for (int lx = 0; lx < B; ++lx) {
                    const std::int64_t i = grid.flat(b, grid.local(lx, ly, lz));
                    if (grid.moved(i)) continue;
                    const Index r = referenceOf(grid, b, lx, ly, lz);
                    if (r >= 0) queries.push_back({i, r});
                }
    return run(grid, particles, queries, &liquid_side);
}

long long VisibilityCorrection::run(SampleGrid& grid, const Vec3Array& particles,
                                    const std::vector<Query>& queries,
                                    std::vector<std::uint8_t>* liquid_side) {
    const Index n = Index(queries.size());
    if (n == 0) return 0;
    const int B = grid.blockSamples(), B3 = grid.samplesPerBlock();
    from_.resize(std::size_t(n));
    to_.resize(std::size_t(n));
    for (Index q = 0; q < n; ++q) {
        const std::int64_t i = queries[std::size_t(q)].sample;
        const Index b = Index(i / B3);
        const int l = int(i % B3);
        from_[std::size_t(q)] =
            grid.latticePosition(grid.sampleCoord(b, l % B, (l / B) % B, l / (B * B)));
        to_[std::size_t(q)] = particles[std::size_t(queries[std::size_t(q)].reference)];
    }
    pairs_.clear();
    hash_.collectVertexCandidates(from_, to_, pairs_);
    std::sort(pairs_.begin(), pairs_.end(), [](const auto& a, const auto& b) {
        return a.point != b.point ? a.point < b.point : a.triangle < b.triangle;
    });
    // Per query: the nearest triangle to the reference point on the segment, if any.
    std::vector<Real> hit_t(std::size_t(n), 2);
    const Index np = Index(pairs_.size());
#pragma omp parallel for schedule(static)
    for (Index k = 0; k < np; ++k) {
        // Each run of pairs of one point is handled by the thread owning its first pair.
        if (k > 0 && pairs_[std::size_t(k - 1)].point == pairs_[std::size_t(k)].point) continue;
        const Index q = pairs_[std::size_t(k)].point;
        Real best = 2;
        for (Index m = k; m < np && pairs_[std::size_t(m)].point == q; ++m) {
            const Index id = pairs_[std::size_t(m)].triangle;
            std::size_t view =
                std::size_t(std::upper_bound(first_.begin(), first_.end(), id) - first_.begin()) -
                1;
            const auto& tri = (*tris_[view])[std::size_t(id - first_[view])];
            const Vec3Array& x = *positions_[view];
            Real t;
            // From the reference point toward the sample: t = 0 at the reference.
            if (segmentMeetsTriangle(to_[std::size_t(q)], from_[std::size_t(q)],
                                     x[std::size_t(tri[0])], x[std::size_t(tri[1])],
                                     x[std::size_t(tri[2])], t) &&
                t < best)
                best = t;
        }
        hit_t[std::size_t(q)] = best;
    }
    long long moved = 0;
    for (Index q = 0; q < n; ++q) {
        const std::int64_t i = queries[std::size_t(q)].sample;
        const Real t = hit_t[std::size_t(q)];
        if (t <= 1) {
            grid.move(i, to_[std::size_t(q)] + t * (from_[std::size_t(q)] - to_[std::size_t(q)]));
            grid.value[std::size_t(i)] = 0;  // the iso level (Algorithm 4, line 6)
            ++moved;
        } else if (liquid_side) {
            (*liquid_side)[std::size_t(i)] = 1;
        }
    }
    return moved;
}

std::size_t VisibilityCorrection::memoryBytes() const {
    return hash_.memoryBytes() + (from_.capacity() + to_.capacity()) * sizeof(Vec3) +
           pairs_.capacity() * sizeof(spatial::CandidatePair);
}

}  // namespace tomato::surface
