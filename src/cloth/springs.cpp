#include "cloth/springs.h"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

namespace tomato::cloth {

namespace {

std::uint64_t pairKey(Index a, Index b) {
    if (a > b) std::swap(a, b);
    return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

Spring makeSpring(const ClothMesh& m, Index i, Index j, Real k, SpringKind kind) {
    return Spring{i, j, (m.rest[j] - m.rest[i]).norm(), k, kind};
}

std::vector<Spring> gridSprings(const ClothMesh& m, const Material& mat) {
    const int nx = m.grid_nx, ny = m.grid_ny;
    std::vector<Spring> s;
    s.reserve(6 * std::size_t(nx) * ny);
    // Emitted in vertex order so that consecutive springs touch nearby memory.
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const Index a = i + nx * j;
            if (i + 1 < nx)
                s.push_back(makeSpring(m, a, a + 1, mat.stretch, SpringKind::Structural));
            if (j + 1 < ny)
                s.push_back(makeSpring(m, a, a + nx, mat.stretch, SpringKind::Structural));
            if (i + 1 < nx && j + 1 < ny) {
                s.push_back(makeSpring(m, a, a + nx + 1, mat.shear, SpringKind::Shear));
                s.push_back(makeSpring(m, a + 1, a + nx, mat.shear, SpringKind::Shear));
            }
            if (i + 2 < nx) s.push_back(makeSpring(m, a, a + 2, mat.bend, SpringKind::Bend));
            if (j + 2 < ny) s.push_back(makeSpring(m, a, a + 2 * nx, mat.bend, SpringKind::Bend));
        }
    return s;
}

std::vector<Spring> meshSprings(const ClothMesh& m, const Material& mat) {
    std::vector<Spring> s;
    std::unordered_set<std::uint64_t> edges;
    // Edge -> first opposite vertex seen (for the bend spring across interior edges).
    std::unordered_map<std::uint64_t, Index> opposite;
    std::vector<std::pair<Index, Index>> bends;
    for (const auto& t : m.triangles)
        for (int e = 0; e < 3; ++e) {
            const Index a = t[e], b = t[(e + 1) % 3], c = t[(e + 2) % 3];
            const auto key = pairKey(a, b);
            if (edges.insert(key).second)
                s.push_back(makeSpring(m, a, b, mat.stretch, SpringKind::Structural));
            auto [it, fresh] = opposite.emplace(key, c);
            if (!fresh && it->second != c) bends.emplace_back(it->second, c);
        }
    std::unordered_set<std::uint64_t> seen;
    for (auto [a, b] : bends) {
        const auto key = pairKey(a, b);
        if (edges.count(key) || !seen.insert(key).second) continue;
        s.push_back(makeSpring(m, a, b, mat.bend, SpringKind::Bend));
    }
    return s;
}

}  // namespace

std::vector<Spring> buildSprings(const ClothMesh& mesh, const Material& material) {
    validate(mesh);
    return mesh.isGrid() ? gridSprings(mesh, material) : meshSprings(mesh, material);
}

}  // namespace tomato::cloth
