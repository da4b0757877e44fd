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
// Lists are built in parallel (OpenMP): each thread takes a contiguous share of the
// cells and writes its particles' lists, in cell order, to its own buffer; a second
// parallel pass copies every list to its place in the caller's order. One distance test
// per candidate, no zero-filled scratch (buffers are sized from the last build's mean
// list length), and lists that do not depend on the number of threads.
//
// Reuse: every buffer is kept between calls; after a warm-up step of the same size no
// allocation happens. Not thread-safe for concurrent build(); queries are const.
#include <cstdint>
#include <memory>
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
    // Calls perCell(begin, end, rows, nRows) for every non-empty cell of units
    // [unitBegin, unitEnd) (a unit: one x-row of the dense grid, or one bucket).
    template <class PerCell>
    void forEachCell(Index unitBegin, Index unitEnd, PerCell&& perCell) const;
    Index unitCount() const;
    Index unitStart(Index u) const;  // first sorted particle of unit u
    // Below this many particles the lists are built on one thread.
    static constexpr Index kParallelFrom = 8192;
    // One thread's lists in cell order, before they are copied to the caller's order.
    struct ListBuffer {
        std::unique_ptr<Index[]> data;
        std::size_t capacity = 0, size = 0;
        void reserve(std::size_t needed);
    };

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
    std::vector<ListBuffer> buffers_;  // per thread
    std::vector<Index> listStart_;     // per sorted particle: where its list starts in its thread's buffer
    std::vector<Index> firstUnit_;     // per thread + 1: its share of the units
    double lastPerParticle_ = 0;       // mean list length of the last build (sizes the buffers)
};

}  // namespace tomato::spatial
