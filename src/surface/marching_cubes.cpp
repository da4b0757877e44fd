#include "surface/marching_cubes.h"

#include <algorithm>
#include <cmath>

#include "surface/cube_triangulation.h"

namespace tomato::surface {

namespace {

int cornerOffset(int corner, int axis) { return (corner >> axis) & 1; }

// A block's halo of values and the positions of its samples, -1 .. B+1 on each axis.
struct BlockView {
    const SampleGrid& grid;
    Index b;
    int B, side;
    std::vector<Real> values;
    explicit BlockView(const SampleGrid& g) : grid(g), b(-1), B(g.blockSamples()), side(B + 3) {
        values.resize(std::size_t(side * side * side));
    }
    void load(Index block, const std::vector<Real>& field) {
        b = block;
        grid.gatherHalo(b, field, values.data());
    }
    Real at(int lx, int ly, int lz) const {
        return values[std::size_t((lz + 1) * side * side + (ly + 1) * side + (lx + 1))];
    }
    // Position of the sample at halo coordinates (each in -1 .. B+1).
    Vec3 position(int lx, int ly, int lz) const {
        const int ox = lx < 0 ? -1 : lx >= B, oy = ly < 0 ? -1 : ly >= B,
                  oz = lz < 0 ? -1 : lz >= B;
        const Index nb = (ox | oy | oz) ? grid.neighbour(b, ox, oy, oz) : b;
        if (nb < 0) {
            const spatial::Voxel k = grid.sampleCoord(b, lx, ly, lz);
            return grid.latticePosition(k);
        }
        return grid.position(nb, lx - ox * B, ly - oy * B, lz - oz * B);
    }
    // The vertex on the edge from sample l along `axis`: g interpolated to 0.
    Vec3 edgeVertex(int lx, int ly, int lz, int axis) const {
        const int l2[3] = {lx + (axis == 0), ly + (axis == 1), lz + (axis == 2)};
        const Real ga = at(lx, ly, lz), gb = at(l2[0], l2[1], l2[2]);
        const Real t = ga / (ga - gb);
        const Vec3 pa = position(lx, ly, lz), pb = position(l2[0], l2[1], l2[2]);
        return pa + t * (pb - pa);
    }
};

Vec3 gradientAt(const BlockView& raw, int lx, int ly, int lz, Real voxel) {
    return Vec3(raw.at(lx + 1, ly, lz) - raw.at(lx - 1, ly, lz),
                raw.at(lx, ly + 1, lz) - raw.at(lx, ly - 1, lz),
                raw.at(lx, ly, lz + 1) - raw.at(lx, ly, lz - 1)) /
           (2 * voxel);
}

// Calls visit(lx, ly, lz, triangles) for each cube of block view v that the surface crosses.
template <class Visit>
void forEachCube(const BlockView& v, Visit&& visit) {
    const int B = v.B;
    Real g[8];
    for (int lz = 0; lz < B; ++lz)
        for (int ly = 0; ly < B; ++ly)
            for (int lx = 0; lx < B; ++lx) {
                int config_any = 0, config_all = 1;
                for (int c = 0; c < 8; ++c) {
                    g[c] = v.at(lx + (c & 1), ly + ((c >> 1) & 1), lz + ((c >> 2) & 1));
                    const int inside = g[c] > 0;
                    config_any |= inside;
                    config_all &= inside;
                }
                if (!config_any || config_all) continue;
                visit(lx, ly, lz, cubeTriangles(g));
            }
}

// Vertex `idx` of a cube's triangles (cube_triangulation.h): an edge vertex, or a centroid.
Vec3 cubeVertex(const BlockView& v, int lx, int ly, int lz, const CubeTriangles& t, int idx) {
    if (idx < 12) {
        const int c = kCubeEdgeCorner[idx];
        return v.edgeVertex(lx + cornerOffset(c, 0), ly + cornerOffset(c, 1),
                            lz + cornerOffset(c, 2), kCubeEdgeAxis[idx]);
    }
    const unsigned mask = t.centre_edges[std::size_t(idx - 12)];
    Vec3 sum = Vec3::Zero();
    int n = 0;
    for (int e = 0; e < 12; ++e)
        if (mask & (1u << e)) sum += cubeVertex(v, lx, ly, lz, t, e), ++n;
    return sum / Real(n);
}

// The outward normal at the vertex of the edge from sample l along axis a.
Vec3 edgeNormal(const BlockView& v, const BlockView& raw, int lx, int ly, int lz, int a,
                Real voxel) {
    const int x2 = lx + (a == 0), y2 = ly + (a == 1), z2 = lz + (a == 2);
    const Real ga = v.at(lx, ly, lz), gb = v.at(x2, y2, z2);
    const Real t = ga / (ga - gb);
    // g grows inward: the outward normal is -grad g.
    const Vec3 grad =
        (1 - t) * gradientAt(raw, lx, ly, lz, voxel) + t * gradientAt(raw, x2, y2, z2, voxel);
    Vec3 n = -grad;
    const Real len = n.norm();
    if (len > 0 && std::isfinite(len)) return n / len;
    // A flat field: from the inside sample toward the outside one.
    n = (ga > 0 ? 1 : -1) * (v.position(x2, y2, z2) - v.position(lx, ly, lz));
    const Real l2 = n.norm();
    return l2 > 0 ? Vec3(n / l2) : Vec3(0, 1, 0);  // both samples moved onto one point
}

// The owner block offset and local sample of cube edge e of the cube at l.
struct EdgeRef {
    int ox, oy, oz, lx, ly, lz, axis;
};
EdgeRef edgeRef(int B, int lx, int ly, int lz, int e) {
    const int c = kCubeEdgeCorner[e];
    int x = lx + cornerOffset(c, 0), y = ly + cornerOffset(c, 1), z = lz + cornerOffset(c, 2);
    const int ox = x >= B, oy = y >= B, oz = z >= B;
    return {ox, oy, oz, x - ox * B, y - oy * B, z - oz * B, kCubeEdgeAxis[e]};
}

Real cubeVolumeOfBlock(const BlockView& v, const Vec3& origin) {
    Real vol = 0;
    forEachCube(v, [&](int lx, int ly, int lz, const CubeTriangles& t) {
        for (int i = 0; i < t.count; ++i) {
            Vec3 p[3];
            for (int k = 0; k < 3; ++k)
                p[k] =
                    cubeVertex(v, lx, ly, lz, t, t.edges[std::size_t(i)][std::size_t(k)]) - origin;
            vol += p[0].dot(p[1].cross(p[2])) / 6;
        }
    });
    return vol;
}

// The volume's reference point: any fixed point gives the same closed-mesh volume; one
// near the samples keeps the round-off small.
Vec3 volumeOrigin(const SampleGrid& g) {
    if (g.blockCount() == 0) return Vec3::Zero();
    return g.latticePosition(g.sampleCoord(g.blockCount() / 2, 0, 0, 0));
}

}  // namespace

void MarchingCubes::extract(const SampleGrid& grid, SurfaceMesh& out) {
    const Index blocks = grid.blockCount();
    const int B = grid.blockSamples();
    const std::vector<Real>& normal_field = grid.raw.empty() ? grid.value : grid.raw;
    vertex_base_.assign(std::size_t(blocks) + 1, 0);
    triangle_base_.assign(std::size_t(blocks) + 1, 0);
    lattice_count_.assign(std::size_t(blocks), 0);
    // Pass 1: crossing edges (owned by the block of their lower sample) and triangles.
#pragma omp parallel
    {
        BlockView v(grid);
#pragma omp for schedule(dynamic, 16)
        for (Index b = 0; b < blocks; ++b) {
            v.load(b, grid.value);
            Index edges = 0, tris = 0;
            for (int lz = 0; lz < B; ++lz)
                for (int ly = 0; ly < B; ++ly)
                    for (int lx = 0; lx < B; ++lx) {
                        const bool in = v.at(lx, ly, lz) > 0;
                        edges += (v.at(lx + 1, ly, lz) > 0) != in;
                        edges += (v.at(lx, ly + 1, lz) > 0) != in;
                        edges += (v.at(lx, ly, lz + 1) > 0) != in;
                    }
            Index centres = 0;
            forEachCube(v, [&](int, int, int, const CubeTriangles& t) {
                tris += t.count;
                centres += t.centres;
            });
            lattice_count_[std::size_t(b)] = edges;
            vertex_base_[std::size_t(b) + 1] = edges + centres;
            triangle_base_[std::size_t(b) + 1] = tris;
        }
    }
    for (Index b = 0; b < blocks; ++b) {
        vertex_base_[std::size_t(b) + 1] += vertex_base_[std::size_t(b)];
        triangle_base_[std::size_t(b) + 1] += triangle_base_[std::size_t(b)];
    }
    const Index nv = vertex_base_.back(), nt = triangle_base_.back();
    out.positions.resize(std::size_t(nv));
    out.normals.resize(std::size_t(nv));
    out.triangles.resize(std::size_t(nt));
    vertex_code_.resize(std::size_t(nv));
    // Pass 2: vertices, in (local sample, axis) order within each block.
#pragma omp parallel
    {
        BlockView v(grid), raw(grid);
#pragma omp for schedule(dynamic, 16)
        for (Index b = 0; b < blocks; ++b) {
            if (vertex_base_[std::size_t(b)] == vertex_base_[std::size_t(b) + 1]) continue;
            v.load(b, grid.value);
            raw.load(b, normal_field);
            Index i = vertex_base_[std::size_t(b)];
            for (int lz = 0; lz < B; ++lz)
                for (int ly = 0; ly < B; ++ly)
                    for (int lx = 0; lx < B; ++lx) {
                        const bool in = v.at(lx, ly, lz) > 0;
                        for (int a = 0; a < 3; ++a) {
                            const int x2 = lx + (a == 0), y2 = ly + (a == 1), z2 = lz + (a == 2);
                            if ((v.at(x2, y2, z2) > 0) == in) continue;
                            out.positions[std::size_t(i)] = v.edgeVertex(lx, ly, lz, a);
                            out.normals[std::size_t(i)] =
                                edgeNormal(v, raw, lx, ly, lz, a, grid.voxel());
                            vertex_code_[std::size_t(i)] = grid.local(lx, ly, lz) * 3 + a;
                            ++i;
                        }
                    }
            // Then the loop centroids, cube by cube.
            forEachCube(v, [&](int lx, int ly, int lz, const CubeTriangles& t) {
                for (int c = 0; c < t.centres; ++c) {
                    out.positions[std::size_t(i)] = cubeVertex(v, lx, ly, lz, t, 12 + c);
                    Vec3 n = Vec3::Zero();
                    for (int e = 0; e < 12; ++e)
                        if (t.centre_edges[std::size_t(c)] & (1u << e)) {
                            const int k = kCubeEdgeCorner[e];
                            n +=
                                edgeNormal(v, raw, lx + cornerOffset(k, 0), ly + cornerOffset(k, 1),
                                           lz + cornerOffset(k, 2), kCubeEdgeAxis[e], grid.voxel());
                        }
                    const Real len = n.norm();
                    out.normals[std::size_t(i)] = len > 0 ? Vec3(n / len) : Vec3(0, 1, 0);
                    vertex_code_[std::size_t(i)] = -1;
                    ++i;
                }
            });
        }
    }
    // Pass 3: triangles; a cube edge's vertex is found in its owner block's sorted codes.
#pragma omp parallel
    {
        BlockView v(grid);
#pragma omp for schedule(dynamic, 16)
        for (Index b = 0; b < blocks; ++b) {
            if (triangle_base_[std::size_t(b)] == triangle_base_[std::size_t(b) + 1]) continue;
            v.load(b, grid.value);
            Index i = triangle_base_[std::size_t(b)];
            Index centre = vertex_base_[std::size_t(b)] + lattice_count_[std::size_t(b)];
            forEachCube(v, [&](int lx, int ly, int lz, const CubeTriangles& ct) {
                for (int n = 0; n < ct.count; ++n) {
                    spatial::TriangleIndices t{};
                    for (int k = 0; k < 3; ++k) {
                        const int e = ct.edges[std::size_t(n)][std::size_t(k)];
                        if (e >= 12) {
                            t[std::size_t(k)] = centre + (e - 12);
                            continue;
                        }
                        const EdgeRef r = edgeRef(B, lx, ly, lz, e);
                        const Index owner =
                            (r.ox | r.oy | r.oz) ? grid.neighbour(b, r.ox, r.oy, r.oz) : b;
                        const int code = grid.local(r.lx, r.ly, r.lz) * 3 + r.axis;
                        const auto first = vertex_code_.begin() + vertex_base_[std::size_t(owner)];
                        const auto last = first + lattice_count_[std::size_t(owner)];
                        t[std::size_t(k)] =
                            Index(std::lower_bound(first, last, code) - vertex_code_.begin());
                    }
                    out.triangles[std::size_t(i++)] = t;
                }
                centre += ct.centres;
            });
        }
    }
}

Real MarchingCubes::enclosedVolume(const SampleGrid& grid, const std::vector<Real>& field) {
    std::vector<Index> all(std::size_t(grid.blockCount()));
    for (Index b = 0; b < grid.blockCount(); ++b) all[std::size_t(b)] = b;
    return volumeOfBlocks(grid, field, all);
}

Real MarchingCubes::volumeOfBlocks(const SampleGrid& grid, const std::vector<Real>& field,
                                   const std::vector<Index>& blocks) {
    const Vec3 origin = volumeOrigin(grid);
    std::vector<Real> per_block(blocks.size(), 0);
#pragma omp parallel
    {
        BlockView v(grid);
#pragma omp for schedule(dynamic, 16)
        for (std::size_t i = 0; i < blocks.size(); ++i) {
            v.load(blocks[i], field);
            per_block[i] = cubeVolumeOfBlock(v, origin);
        }
    }
    Real vol = 0;  // summed in block order: the same for any number of threads
    for (Real x : per_block) vol += x;
    return vol;
}

Real meshVolume(const SurfaceMesh& m) {
    if (m.positions.empty()) return 0;
    const Vec3 o = m.positions.front();
    Real v = 0;
    for (const auto& t : m.triangles) {
        const Vec3 a = m.positions[std::size_t(t[0])] - o, b = m.positions[std::size_t(t[1])] - o,
                   c = m.positions[std::size_t(t[2])] - o;
        v += a.dot(b.cross(c)) / 6;
    }
    return v;
}

Real meshArea(const SurfaceMesh& m) {
    Real area = 0;
    for (const auto& t : m.triangles) {
        const Vec3& a = m.positions[std::size_t(t[0])];
        area +=
            (m.positions[std::size_t(t[1])] - a).cross(m.positions[std::size_t(t[2])] - a).norm() /
            2;
    }
    return area;
}

}  // namespace tomato::surface
