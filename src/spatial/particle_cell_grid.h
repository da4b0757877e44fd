#pragma once
// The particle layer of the hierarchical hash for fixed-radius neighbour lists (thesis
// sec. 5.3.3.2: particles are inserted in the class of the SPH radius r and find their
// neighbours in the adjacent cells). Particles are counting-sorted into cells of size
// r, in cell order (x fastest, then y, then z), and their positions are copied into
// contiguous per-axis arrays in that order: a cell's 27 neighbours then come as 9
// contiguous runs of memory, which is what makes the search fast on shuffled input
// (PEERS.md: the gap between grid-ordered and shuffled input is memory locality).
//
// Where the particles' bounding box holds at most ~8 cells per particle the cells form
// a dense grid (no hash conflicts at all); otherwise (particles far apart, e.g. two
// clusters at +-1e6) cells are hashed with eq. 5.2 into a prime-sized table and the few
// conflicting cells in a bucket are told apart by their coordinates.
//
// Lists are built in two passes over the cells, both parallel (OpenMP): a count pass
// gives every list's length, hence the offsets; a fill pass writes each list straight
// into its final place. No intermediate copy of the lists: memory is the lists plus ~40
// bytes per particle, and the result is the same for any number of threads. Below 8192
// particles (all in cache, a parallel region would cost more than it saves) one pass on
// one thread writes the lists in cell order and copies them: the same lists.
//
// Reuse: every buffer is kept between calls; after a warm-up step of the same size no
// allocation happens. Not thread-safe for concurrent build(); queries are const.
#include <cstdint>
#include <vector>

#include "core/aabb.h"
#include "core/types.h"
#include "spatial/cell_hash.h"
#include "spatial/neighbour_lists.h"

namespace tomato::spatial {

class ParticleCellGrid {
public:
    // Sorts the points into cells and writes their neighbour lists (caller indexing).
    void build(const Vec3Array& points, Real radius, NeighbourLists& out);
    // Sorts the points only (for point queries without neighbour lists).
    void sort(const Vec3Array& points, Real radius);

    // order()[p] is the caller index of the p-th particle in cell order. An SPH solver
    // that permutes its own arrays by it (new[p] = old[order()[p]]) gets cache-friendly
    // loops, and the next build() of the permuted points is faster still.
    const std::vector<Index>& order() const { return sortedId_; }

    // Caller indices of the points within `radius` of the box (distance from the point
    // to the closed box). Samples of one marching-cubes cell share this one list (thesis
    // ch. 7). Needs a previous sort()/build() and radius <= the radius given there... any
    // radius works, larger radii only visit more cells. Appends to out.
    void particlesNearBox(const AABB& box, Real radius, std::vector<Index>& out) const;

    Real cellSize() const { return cell_; }
    bool dense() const { return dense_; }
    std::size_t memoryBytes() const;

private:
    // A contiguous run [begin, end) of sorted particles to test; in the dense grid the
    // cells x-1..x+1 of one (y, z) row, with its y/z extent for pruning corner rows.
    struct Row {
        Index begin, end;
        bool prune;
        Real ylo, yhi, zlo, zhi;
    };
    Voxel voxelOfSorted(Index p) const;
    Voxel voxelOfPoint(Real x, Real y, Real z) const;
    std::uint64_t bucketOf(const Voxel& v) const;
    int gatherHashed(const Voxel& c, Row* rows) const;
    int gatherDense(VoxelIndex x, VoxelIndex y, VoxelIndex z, Row* rows) const;
    // Calls perCell(begin, end, rows, nRows) for every non-empty cell; an "omp for"
    // inside: call it from within a parallel region (or alone, for one thread).
    template <class PerCell>
    void forEachCell(PerCell&& perCell) const;
    void buildOnePass(Real r2, NeighbourLists& out);
    // Below this many particles the lists are built in one pass on one thread.
    static constexpr Index kOnePassBelow = 8192;

    Real cell_ = 0, inverseCell_ = 0;
    Vec3 origin_ = Vec3::Zero();
    VoxelIndex dims_[3] = {0, 0, 0};
    bool dense_ = true;
    std::uint64_t buckets_ = 0;
    Index n_ = 0;

    std::vector<std::uint32_t> keys_;     // per caller index: its bucket
    std::vector<Index> cellStart_;        // buckets_ + 1: the sorted range of each bucket
    std::vector<Real> sx_, sy_, sz_;      // positions in cell order
    std::vector<Index> sortedId_;         // caller index of each sorted particle
    std::vector<std::vector<Index>> buffers_;  // per thread: one list being written
    std::vector<Index> sortedStart_, scratch_;  // one-pass build: lists in cell order
};

}  // namespace tomato::spatial
