#pragma once
// UniformHash: the thesis' reference structure (sec. 5.4), the spatial hash of Teschner
// et al. 2003 with one cell size for everything: one prime-sized table (eq. 5.2 keys),
// per-cell lists with timestamps. Triangles are inserted in every cell their swept
// box covers, particle and vertex paths are walked cell by cell (Amanatides-Woo), and
// neighbour lists are queried particle by particle in the caller's order. The cell
// size is a parameter the user must tune (fig. 5.6 sweeps it from 2^-3 to 2^3); the
// hierarchical hash needs none.
#include <cstdint>
#include <vector>

#include "core/types.h"
#include "spatial/cell_hash.h"
#include "spatial/neighbour_lists.h"
#include "spatial/prime.h"
#include "spatial/swept_triangles.h"

namespace tomato::spatial {

class UniformHash : public NeighbourSearch {
  public:
    // cell_size 0: neighbour lists use cells of the search radius (Teschner's choice).
    explicit UniformHash(Real cell_size = 0, Real epsilon = 1e-6)
        : cell_(cell_size), epsilon_(epsilon) {}

    void build(const Vec3Array& points, Real radius, NeighbourLists& out) override;
    const char* name() const override { return "uniform"; }

    void beginStep();
    Real epsilon() const { return epsilon_; }
    SweptTriangles& triangles() { return triangles_; }
    // As HierarchicalHash's: an unmoving obstacle keeps its cells from step to step.
    Index addStaticTriangles(const Vec3Array& x, const std::vector<TriangleIndices>& tris) {
        return triangles_.addStatic(x, tris, epsilon_);
    }
    void clearStaticTriangles() { triangles_.clearStatic(); }
    void insertTriangles();
    void collectParticleCandidates(const Vec3Array& x_start, const Vec3Array& x_end,
                                   std::vector<CandidatePair>& out);
    void collectVertexCandidates(const Vec3Array& x_start, const Vec3Array& x_end,
                                 std::vector<CandidatePair>& out);
    // As HierarchicalHash's: a vertex is never paired with a triangle of `mesh` it belongs to.
    void collectVertexCandidates(const Vec3Array& x_start, const Vec3Array& x_end,
                                 const std::vector<TriangleIndices>& mesh, Index first_triangle,
                                 std::vector<CandidatePair>& out);

    Real cellSize() const { return cell_; }
    std::size_t memoryBytes() const;

  private:
    struct Node {
        Index item, next;
    };
    // Same cell layout and the same division-free "mod m" as the hierarchical hash, so
    // that bench hash compares the algorithms, not their implementations.
    // The static triangles' list carries the static epoch (kept across steps), as there.
    struct Cell {
        std::uint32_t triangle_stamp = 0, particle_stamp = 0, static_stamp = 0;
        Index triangle_head = -1, particle_head = -1, static_head = -1;
    };
    void insertRange(Index begin, Index end, bool is_static);
    void collect(const Vec3Array& x_start, const Vec3Array& x_end, bool insert,
                 const PathFilter& filter, std::vector<CandidatePair>& out);

    Real cell_, epsilon_;
    // neighbour lists
    std::vector<std::uint32_t> keys_, visit_stamp_;
    std::vector<Index> bucket_start_, bucket_items_;
    std::uint32_t visit_ = 0;
    // broad phase
    SweptTriangles triangles_;
    std::uint64_t table_size_ = 0;
    std::uint32_t stamp_ = 0;
    bool inserted_ = false;
    Index particle_count_hint_ = 0;
    PrimeModulus modulus_;
    std::vector<Cell> cells_;
    std::vector<std::uint32_t> seen_by_;
    std::vector<Node> triangle_nodes_, particle_nodes_, static_nodes_;
    std::uint32_t static_epoch_ = 0;
    std::uint64_t static_version_ = ~std::uint64_t(0);
    bool static_valid_ = false;
    std::uint32_t query_stamp_ = 0;
};

}  // namespace tomato::spatial
