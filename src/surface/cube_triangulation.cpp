#include "surface/cube_triangulation.h"

#include <vector>

namespace tomato::surface {

namespace {

int edgeOf(int a, int b) {  // the cube edge joining corners a and b (one bit apart)
    const int diff = a ^ b;
    const int axis = diff == 1 ? 0 : diff == 2 ? 1 : 2;
    const int lo = a & b;
    for (int e = 0; e < 12; ++e)
        if (kCubeEdgeAxis[e] == axis && kCubeEdgeCorner[e] == lo) return e;
    return -1;
}

// Face f = 2 * axis + side: its corners counter-clockwise seen from outside the cube.
struct Face {
    int corner[4];
};

std::array<Face, 6> makeFaces() {
    std::array<Face, 6> faces{};
    for (int a = 0; a < 3; ++a)
        for (int s = 0; s < 2; ++s) {
            const int u = (a + 1) % 3, w = (a + 2) % 3;  // e_u x e_w = e_a
            auto c = [&](int bu, int bw) { return (s << a) | (bu << u) | (bw << w); };
            Face& f = faces[std::size_t(2 * a + s)];
            if (s == 1) {  // outward normal +e_a: (0,0) (1,0) (1,1) (0,1) in (u, w)
                f.corner[0] = c(0, 0), f.corner[1] = c(1, 0), f.corner[2] = c(1, 1),
                f.corner[3] = c(0, 1);
            } else {  // outward normal -e_a: the reverse order
                f.corner[0] = c(0, 0), f.corner[1] = c(0, 1), f.corner[2] = c(1, 1),
                f.corner[3] = c(1, 0);
            }
        }
    return faces;
}

const std::array<Face, 6> kFaces = makeFaces();

bool ambiguous(int config, const Face& f) {
    const bool a = (config >> f.corner[0]) & 1, b = (config >> f.corner[1]) & 1,
               c = (config >> f.corner[2]) & 1, d = (config >> f.corner[3]) & 1;
    return a == c && b == d && a != b;
}

bool edgeOnFace(int e, int axis, int side) {
    return kCubeEdgeAxis[e] != axis && ((kCubeEdgeCorner[e] >> axis) & 1) == side;
}

bool shareFace(int a, int b) {
    for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side)
            if (edgeOnFace(a, axis, side) && edgeOnFace(b, axis, side)) return true;
    return false;
}

// Triangles of one contour loop (counter-clockwise from outside) with no inner edge
// between two vertices on a common cube face: such an edge would also be made by the
// cube on the other side of that face (where an ambiguous face puts both of its segments
// in one loop), and four triangles would then share it. Every loop of a cube has such a
// triangulation (dynamic programming over the loop's sub-polygons; the table is checked
// by test_surface_marching_cubes).
void triangulateLoop(const std::vector<int>& loop, CubeTriangles& out) {
    const int k = int(loop.size());
    auto chord = [&](int i, int j) {
        return j == i + 1 || (i == 0 && j == k - 1) ||
               !shareFace(loop[std::size_t(i)], loop[std::size_t(j)]);
    };
    // split[i][j]: a vertex m between i and j such that (i, m, j) starts a valid
    // triangulation of the sub-polygon i..j; -1: none; -2: not computed.
    std::vector<std::vector<int>> split(std::size_t(k), std::vector<int>(std::size_t(k), -2));
    auto solve = [&](auto&& self, int i, int j) -> bool {
        if (j == i + 1) return true;
        int& m_out = split[std::size_t(i)][std::size_t(j)];
        if (m_out != -2) return m_out >= 0;
        m_out = -1;
        for (int m = i + 1; m < j; ++m)
            if (chord(i, m) && chord(m, j) && self(self, i, m) && self(self, m, j)) {
                m_out = m;
                return true;
            }
        return false;
    };
    bool ok = solve(solve, 0, k - 1);
    auto emit = [&](auto&& self, int i, int j) -> void {
        if (j == i + 1) return;
        const int m = split[std::size_t(i)][std::size_t(j)];
        out.edges[std::size_t(out.count++)] = {std::int8_t(loop[std::size_t(i)]),
                                               std::int8_t(loop[std::size_t(m)]),
                                               std::int8_t(loop[std::size_t(j)])};
        self(self, i, m);
        self(self, m, j);
    };
    if (ok) {
        emit(emit, 0, k - 1);
        return;
    }
    // A fan around the loop's centroid: its inner edges end at a vertex of this cube only.
    const int c = out.centres++;
    std::uint16_t mask = 0;
    for (int e : loop) mask = std::uint16_t(mask | (1u << e));
    out.centre_edges[std::size_t(c)] = mask;
    for (int i = 0; i < k; ++i)
        out.edges[std::size_t(out.count++)] = {std::int8_t(loop[std::size_t(i)]),
                                               std::int8_t(loop[std::size_t((i + 1) % k)]),
                                               std::int8_t(12 + c)};
}

// Walking a face's border counter-clockwise from outside, a crossing from an outside to
// an inside corner is an entry, the reverse an exit. Each contour segment runs from an
// entry to an exit, which orients every loop so that its fan faces outward. On an
// ambiguous face, `joined` (inside corners connected) pairs each entry with the exit
// before it, otherwise with the exit after it.
CubeTriangles triangulate(int config, int joined_faces) {
    int next[12];
    for (int& n : next) n = -1;
    for (int fi = 0; fi < 6; ++fi) {
        const Face& f = kFaces[std::size_t(fi)];
        int edge[4], n = 0;
        bool entry[4];
        for (int m = 0; m < 4; ++m) {
            const int a = f.corner[m], b = f.corner[(m + 1) % 4];
            const bool ia = (config >> a) & 1, ib = (config >> b) & 1;
            if (ia == ib) continue;
            edge[n] = edgeOf(a, b);
            entry[n] = ib;
            ++n;
        }
        const bool joined = (joined_faces >> fi) & 1;
        for (int p = 0; p < n; ++p) {
            if (!entry[p]) continue;
            const int q = (n == 4 && joined) ? (p + n - 1) % n : (p + 1) % n;
            next[edge[p]] = edge[q];
        }
    }
    CubeTriangles out;
    bool used[12] = {};
    for (int start = 0; start < 12; ++start) {
        if (next[start] < 0 || used[start]) continue;
        std::vector<int> loop;
        for (int e = start; !used[e]; e = next[e]) {
            used[e] = true;
            loop.push_back(e);
        }
        triangulateLoop(loop, out);
    }
    return out;
}

struct Table {
    std::vector<CubeTriangles> entries;  // [config * 64 + joined faces]
    Table() : entries(256 * 64) {
        for (int config = 0; config < 256; ++config)
            for (int joined = 0; joined < 64; ++joined) {
                bool relevant = true;  // bits of unambiguous faces must be 0
                for (int fi = 0; fi < 6; ++fi)
                    if (((joined >> fi) & 1) && !ambiguous(config, kFaces[std::size_t(fi)]))
                        relevant = false;
                if (relevant)
                    entries[std::size_t(config * 64 + joined)] = triangulate(config, joined);
            }
    }
};

}  // namespace

const CubeTriangles& cubeTriangles(const Real g[8]) {
    static const Table table;
    int config = 0;
    for (int n = 0; n < 8; ++n)
        if (g[n] > 0) config |= 1 << n;
    int joined = 0;
    for (int fi = 0; fi < 6; ++fi) {
        const Face& f = kFaces[std::size_t(fi)];
        if (!ambiguous(config, f)) continue;
        const Real a = g[f.corner[0]], b = g[f.corner[1]], c = g[f.corner[2]], d = g[f.corner[3]];
        // Saddle value of the bilinear interpolant: (ac - bd) / (a + c - b - d). The
        // denominator is > 0 when a, c are the inside pair (g > 0 >= b, d) and < 0 when
        // b, d are, so only the numerator's sign is needed.
        const Real saddle_num = a * c - b * d;
        const bool saddle_inside = a > 0 ? saddle_num > 0 : saddle_num < 0;
        if (saddle_inside) joined |= 1 << fi;
    }
    return table.entries[std::size_t(config * 64 + joined)];
}

}  // namespace tomato::surface
