#include "surface/field_evaluation.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tomato::surface {

long long evaluateSharedLists(SampleGrid& grid, const spatial::HierarchicalHash& hash,
                              const Vec3Array& particles, const FieldParameters& field) {
    const Index blocks = grid.blockCount();
    const int B = grid.blockSamples(), B3 = grid.samplesPerBlock();
    const Real v = grid.voxel(), inv_v = 1 / v, h = field.support, h2 = h * h, inv_h2 = 1 / h2;
    long long evaluated = 0;
#pragma omp parallel reduction(+ : evaluated)
    {
        std::vector<Index> list;
        std::vector<FieldSums> sums(static_cast<std::size_t>(B3));
#pragma omp for schedule(dynamic, 8)
        for (Index b = 0; b < blocks; ++b) {
            const spatial::Voxel k0 = grid.sampleCoord(b, 0, 0, 0);
            AABB box;
            box.min = grid.latticePosition(k0);
            box.max = grid.latticePosition({k0.x + B - 1, k0.y + B - 1, k0.z + B - 1});
            list.clear();
            hash.particlesNearBox(box, h, list);
            if (list.empty()) continue;
            std::fill(sums.begin(), sums.end(), FieldSums{});
            const std::int64_t base[3] = {k0.x, k0.y, k0.z};
            // The samples' coordinates, as latticePosition gives them, and per particle
            // the squared distance along each axis: d2 = (dx^2 + dy^2) + dz^2 is then the
            // naive evaluation's (p - x).squaredNorm() to the bit.
            Real axis[3][64], d2_axis[3][64];
            for (int a = 0; a < 3; ++a)
                for (int l = 0; l < B; ++l) axis[a][l] = Real(base[a] + l) * v;
            for (Index j : list) {
                const Vec3& p = particles[std::size_t(j)];
                int lo[3], hi[3];
                bool empty = false;
                for (int a = 0; a < 3; ++a) {
                    // One sample more on each side than h reaches: the distance test decides.
                    const std::int64_t l = std::int64_t(std::floor((p[a] - h) * inv_v)) - base[a];
                    const std::int64_t u = std::int64_t(std::ceil((p[a] + h) * inv_v)) - base[a];
                    lo[a] = int(std::max<std::int64_t>(l, 0));
                    hi[a] = int(std::min<std::int64_t>(u, B - 1));
                    empty |= lo[a] > hi[a];
                }
                if (empty) continue;
                for (int a = 0; a < 3; ++a)
                    for (int l = lo[a]; l <= hi[a]; ++l) {
                        const Real d = p[a] - axis[a][l];
                        d2_axis[a][l] = d * d;
                    }
                for (int lz = lo[2]; lz <= hi[2]; ++lz) {
                    const Real dz2 = d2_axis[2][lz];
                    if (dz2 >= h2) continue;
                    for (int ly = lo[1]; ly <= hi[1]; ++ly) {
                        const Real dy2 = d2_axis[1][ly];
                        if (dy2 + dz2 >= h2) continue;
                        FieldSums* row = sums.data() + grid.local(0, ly, lz);
                        for (int lx = lo[0]; lx <= hi[0]; ++lx) {
                            const Real d2 = d2_axis[0][lx] + dy2 + dz2;
                            if (d2 < h2) row[lx].add(field, inv_h2, d2, p, j);
                        }
                    }
                }
            }
            for (int lz = 0; lz < B; ++lz)
                for (int ly = 0; ly < B; ++ly)
                    for (int lx = 0; lx < B; ++lx) {
                        const int l = grid.local(lx, ly, lz);
                        const Vec3 x =
                            grid.latticePosition({base[0] + lx, base[1] + ly, base[2] + lz});
                        const FieldSums& s = sums[std::size_t(l)];
                        grid.value[std::size_t(grid.flat(b, l))] = s.value(field, x);
                        grid.nearest[std::size_t(grid.flat(b, l))] = s.nearest;
                    }
            grid.evaluated[std::size_t(b)] = 1;
            evaluated += B3;
        }
    }
    return evaluated;
}

long long evaluateNaive(SampleGrid& grid, const spatial::HierarchicalHash& hash,
                        const Vec3Array& particles, const FieldParameters& field) {
    const Index blocks = grid.blockCount();
    const int B = grid.blockSamples(), B3 = grid.samplesPerBlock();
    long long evaluated = 0;
#pragma omp parallel reduction(+ : evaluated)
    {
        std::vector<Index> list;
#pragma omp for schedule(dynamic, 8)
        for (Index b = 0; b < blocks; ++b) {
            for (int lz = 0; lz < B; ++lz)
                for (int ly = 0; ly < B; ++ly)
                    for (int lx = 0; lx < B; ++lx) {
                        const Vec3 x = grid.latticePosition(grid.sampleCoord(b, lx, ly, lz));
                        AABB point;
                        point.expand(x);
                        list.clear();
                        hash.particlesNearBox(point, field.support, list);
                        const FieldSums s = fieldSums(field, x, particles, list);
                        const std::int64_t i = grid.flat(b, grid.local(lx, ly, lz));
                        grid.value[std::size_t(i)] = s.value(field, x);
                        grid.nearest[std::size_t(i)] = s.nearest;
                    }
            grid.evaluated[std::size_t(b)] = 1;
            evaluated += B3;
        }
    }
    return evaluated;
}

}  // namespace tomato::surface
