#pragma once
// Topology and geometry checks of surface meshes, shared by the test_surface_* files.
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "surface/marching_cubes.h"

namespace surface_checks {

using tomato::Index;
using tomato::surface::SurfaceMesh;

struct Topology {
    bool closed = true;             // every edge in exactly two triangles
    bool oriented = true;           // ... traversed once in each direction
    bool degenerate_index = false;  // a triangle naming one vertex twice
    long long vertices = 0, edges = 0, faces = 0;
    long long euler() const { return vertices - edges + faces; }
};

inline Topology topology(const SurfaceMesh& m) {
    Topology t;
    std::map<std::pair<Index, Index>, int> directed;
    std::set<Index> used;
    for (const auto& tri : m.triangles) {
        for (int k = 0; k < 3; ++k) {
            const Index a = tri[std::size_t(k)], b = tri[std::size_t((k + 1) % 3)];
            if (a == b) t.degenerate_index = true;
            ++directed[{a, b}];
            used.insert(a);
        }
    }
    std::set<std::pair<Index, Index>> undirected;
    for (const auto& [e, n] : directed) {
        if (n != 1) t.oriented = false;
        const auto rev = directed.find({e.second, e.first});
        if (rev == directed.end()) t.closed = false;
        undirected.insert({std::min(e.first, e.second), std::max(e.first, e.second)});
    }
    t.vertices = (long long)used.size();
    t.edges = (long long)undirected.size();
    t.faces = (long long)m.triangles.size();
    return t;
}

}  // namespace surface_checks
