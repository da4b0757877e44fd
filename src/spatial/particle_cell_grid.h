#pragma once
// The particle layer of the hierarchical hash for fixed-radius neighbour lists (thesis
// sec. 5.3.3.2: particles are inserted in the class of the SPH radius r and find their
// neighbours in the adjacent cells). Particles are counting-sorted into cells of size
// r, in cell order (x fastest, then y, then z), and their positions are copied into
// contiguous per-axis arrays in that order: a cell's 27 neighbours then come as 9
// contiguous runs of memory, which is what makes the search fast on shuffled input
// (the gap between grid-ordered and shuffled input is memory locality).
//
// Where the particles' bounding box holds at most ~8 cells per particle the cells form
// a dense grid (no hash conflicts at all). There each cell is cut along x into S bins
// of size r / S (S = 1..8, about one particle per bin; particles in cell order are then
// also in x order within a row of cells), and a particle tests, in each of its <= 9
// neighbour rows, only the bins that overlap [x - r, x + r] instead of three whole
// cells: about 2.1 r of each row instead of 3 r, a third fewer distance tests.
// Otherwise (particles far apart, e.g. two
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
#include "spatial/radius_kernel.h"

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
    const std::vector<Index>& order() const { return sorted_id_; }

    // Caller indices of the points within `radius` of the box (distance from the point
    // to the closed box). Samples of one marching-cubes cell share this one list (thesis
    // ch. 7). Needs a previous sort()/build() and radius <= the radius given there... any
    // radius works, larger radii only visit more cells. Appends to out.
    void particlesNearBox(const AABB& box, Real radius, std::vector<Index>& out) const;

    Real cellSize() const { return cell_; }
    bool dense() const { return dense_; }
    int xBinsPerCell() const { return int(bins_); }  // dense grid: x bins per cell (1..8)
    std::size_t memoryBytes() const;

  private:
    // One neighbour row of a dense-grid row of cells: its first bin, and where it lies
    // relative to the particle's own row, (dy + 1) + 3 (dz + 1) with dy, dz in -1..1.
    struct DenseRow {
        std::uint64_t base;
        int side;
    };
    // A row of cells of the dense grid (a unit) and its non-empty neighbour rows.
    struct DenseUnit {
        DenseRow rows[9];
        int n_rows = 0;
        Real ylo = 0, yhi = 0, zlo = 0, zhi = 0;  // the row's own (y, z) extent
    };
    void denseUnit(Index zy, DenseUnit& u) const;
    // The runs of sorted particles a particle of unit u tests; returns their count and
    // adds their total length to `candidates`.
    int denseRuns(const DenseUnit& u, Real px, Real py, Real pz, IndexRange* runs,
                  std::size_t& candidates) const;
    Voxel voxelOfSorted(Index p) const;
    Voxel voxelOfPoint(Real x, Real y, Real z) const;
    std::uint64_t bucketOf(const Voxel& v) const;
    int gatherHashed(const Voxel& c, IndexRange* runs) const;
    // The x bin of a coordinate in the dense grid, clamped to the grid.
    VoxelIndex binOf(Real x) const;
    Index unitCount() const;
    // A unit: one row of cells along x (dense grid) or one bucket (hashed cells).
    Index unitStart(Index u) const;  // first sorted particle of unit u
    // Below this many particles the lists are built on one thread.
    static constexpr Index kParallelFrom = 8192;
    // One thread's lists in cell order, before they are copied to the caller's order.
    struct ListBuffer {
        std::unique_ptr<Index[]> data;
        std::size_t capacity = 0, size = 0;
        void reserve(std::size_t needed);
    };
    // Pass 1 of build() for the units [unit_begin, unit_end): each particle's list, in
    // sorted order, into buf; list_start_ and the list lengths (offsets[id + 1]) filled.
    void listsOfUnits(Index unit_begin, Index unit_end, Real radius, RadiusKernel kernel,
                      ListBuffer& buf, Index* offsets);
    // Small sets (n < kParallelFrom, one thread): the lists computed in the caller's
    // order, straight into out (no buffer, no copy pass; all of it is in cache anyway).
    void listsInCallerOrder(Real radius, RadiusKernel kernel, NeighbourLists& out);

    Real cell_ = 0, inverse_cell_ = 0;
    Vec3 origin_ = Vec3::Zero();
    VoxelIndex dims_[3] = {0, 0, 0};
    VoxelIndex bins_ = 1;      // dense grid: x bins per cell (S)
    VoxelIndex row_bins_ = 0;  // dense grid: x bins per row of cells, dims_[0] * bins_
    Real inverse_bin_ = 0;     // bins_ / cell_
    bool dense_ = true;
    std::uint64_t buckets_ = 0;
    Index n_ = 0;

    std::vector<std::uint32_t> keys_;  // per caller index: its bucket
    std::vector<Index> cell_start_;    // buckets_ + 1: the sorted range of each bucket
    std::vector<Real> sx_, sy_, sz_;   // positions in cell order
    std::vector<Index> sorted_id_;     // caller index of each sorted particle
    std::vector<Index> rank_;          // n < kParallelFrom: sorted position of each caller index
    std::vector<ListBuffer> buffers_;  // per thread
    std::vector<Index>
        list_start_;  // per sorted particle: where its list starts in its thread's buffer
    std::vector<Index> first_unit_;  // per thread + 1: its share of the units
    double last_per_particle_ = 0;   // mean list length of the last build (sizes the buffers)
};

}  // namespace tomato::spatial
