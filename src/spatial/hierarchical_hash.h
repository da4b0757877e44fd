#pragma once
// HierarchicalHash: the acceleration structure of thesis ch. 5 (sec. 5.3), one structure
// for the three queries of a step: SPH neighbour lists, broad-phase candidate pairs
// (particle|vertex, triangle) for continuous collision detection, and point queries for
// the surface extraction of ch. 7.
//
// Classes (sec. 5.3.1). Each element's class is the power of two 2^dim(t) with
// dim(t) = ceil(log2(largest edge of its box)) (eq. 5.1). The classes are the distinct
// dims found at the first step, the particle class C^p = dim(r), and one sentinel class
// twice as large as the largest (so a triangle that grows a little needs no new table).
// A triangle that outgrows the sentinel at run time adds a class (counted in
// classesAddedAtRunTime()). C^p must be the smallest class (sec. 5.3.3.2): triangles
// smaller than r are stored in C^p.
//
// Tables (sec. 5.3.2). One table per class, of m_c cells with m_c a prime >= the element
// count (triangles, plus the particles of the last step). C^p, which receives the
// particles, grows in the middle of a step when more particles come than it was sized
// for (the first step, a growing fluid): only its own triangles are then re-inserted,
// not every table re-sized the step after. So each class has its own modulus, and a
// voxel v of class c is stored at key h^c(v) = (h^{c'}(parent of v in the next larger
// class c') + h~^c(v)) mod m_c, which with one m for all classes is eq. 5.3's sum over
// the ancestors (h~ of eq. 5.2): cells of different parents are shifted apart, which
// lowers conflicts. Each cell has a triangle list, a particle list and a child-presence
// flag ("a triangle is stored below this cell"), which lets a query stop descending
// early. Lists and flags carry the step's timestamp: a stale cell reads as empty, so
// nothing is cleared or reallocated between steps.
//
// A step, in this order:
//   beginStep();                                    new timestamp, no triangle
//   [addStaticTriangles(x, tris);]                  once per unmoving obstacle
//   triangles().add(x_start, x_end, tris, epsilon()); per mesh: swept prism boxes
//   insertTriangles();                              classify (eq. 5.1) and insert
//   collectParticleCandidates(p0, p1, pairs);       paths traversed, particles inserted
//   collectVertexCandidates(v0, v1, mesh, first, pairs);  vertices checked, not inserted
//   build(p1, r, lists);                            SPH neighbour lists (any time)
// Particle and vertex paths are walked voxel by voxel in class C^p (Amanatides-Woo,
// voxel_traversal.h); at each voxel the classes are visited from the largest to C^p.
//
// Neighbour lists (build): particles are sorted into cells of size r in cell order
// (particle_cell_grid.h); order() gives that order so the SPH solver can reorder its
// own arrays. Lists are returned in the caller's indexing.
//
// Cost (sec. 5.3.2 in practice): "mod m" is a multiply by a precomputed reciprocal
// (prime.h), not a division; the keys of a voxel's ancestors are memoised per class
// (neighbouring voxels share them), and the parent keys of the last triangle box of each
// class are kept for the next triangle; a query stops at the first class whose cell has
// no child flag; a triangle met in a cell becomes a pair only if the path's box overlaps
// its swept box, and a vertex is never paired with its own triangles (PathFilter). Path queries run
// in parallel (OpenMP) over contiguous ranges of points, each range's pairs appended in order: the
// pairs come out in the same sequence for any number of threads. Neighbour lists are built in
// parallel too (particle_cell_grid.h).
//
// A caller may touch nothing inside; all inputs are passed per call. Not thread-safe:
// one call at a time (each call uses the OpenMP threads itself).
#include <cstdint>
#include <limits>
#include <vector>

#include "core/aabb.h"
#include "core/types.h"
#include "spatial/cell_hash.h"
#include "spatial/neighbour_lists.h"
#include "spatial/particle_cell_grid.h"
#include "spatial/prime.h"
#include "spatial/swept_triangles.h"

namespace tomato::spatial {

// One entry of a cell list: an element id and the next entry (-1 ends the list).
struct HierarchicalHashNode {
    Index item, next;
};

class HierarchicalHash : public NeighbourSearch {
  public:
    struct Settings {
        Real particle_radius = 0;  // SPH radius r, defines C^p = dim(r); 0: no particles
        Real epsilon = 1e-6;       // enlargement of every swept triangle box (sec. 5.3.3.1)
    };
    HierarchicalHash() = default;
    explicit HierarchicalHash(const Settings& settings) : settings_(settings) {}

    // --- neighbour lists (NeighbourSearch) ---
    void build(const Vec3Array& points, Real radius, NeighbourLists& out) override;
    const char* name() const override { return "hierarchical"; }
    // Caller index of the p-th particle in the structure's (cell) order, from the last build().
    const std::vector<Index>& order() const { return grid_.order(); }
    // Sorts the points into the particle cells without neighbour lists (the surface
    // extraction's queries, ch. 7); particlesNearBox then answers for these points.
    void sortParticles(const Vec3Array& points, Real radius) { grid_.sort(points, radius); }
    // Caller indices of the particles of the last build() within `radius` of the box.
    void particlesNearBox(const AABB& box, Real radius, std::vector<Index>& out) const {
        grid_.particlesNearBox(box, radius, out);
    }

    // --- broad phase ---
    void setParticleRadius(Real r) { settings_.particle_radius = r; }
    Real epsilon() const { return settings_.epsilon; }
    void beginStep();
    SweptTriangles& triangles() { return triangles_; }
    const SweptTriangles& triangles() const { return triangles_; }
    // An unmoving obstacle (x: its vertex positions), added once, before the step's moving
    // triangles: it keeps its ids and its cells from step to step (not re-inserted while
    // the static set, the tables and the classes are unchanged). Returns its first id.
    Index addStaticTriangles(const Vec3Array& x, const std::vector<TriangleIndices>& tris) {
        return triangles_.addStatic(x, tris, settings_.epsilon);
    }
    void clearStaticTriangles() { triangles_.clearStatic(); }
    // Classifies (eq. 5.1) and inserts every triangle added since beginStep().
    void insertTriangles();
    // Particles: path x_start[i] -> x_end[i] checked against all triangles, and particle
    // i inserted in its C^p cell at x_end. Appends (i, triangle) pairs, each pair once.
    void collectParticleCandidates(const Vec3Array& x_start, const Vec3Array& x_end,
                                   std::vector<CandidatePair>& out);
    // Cloth vertices: checked like particles, not inserted (sec. 5.3.3.2). `mesh` is the
    // vertices' triangles as passed to triangles().add(), which returned `first_triangle`:
    // a vertex is never paired with a triangle it belongs to.
    void collectVertexCandidates(const Vec3Array& x_start, const Vec3Array& x_end,
                                 const std::vector<TriangleIndices>& mesh, Index first_triangle,
                                 std::vector<CandidatePair>& out);
    // The same without a mesh: every triangle the path meets, its own included.
    void collectVertexCandidates(const Vec3Array& x_start, const Vec3Array& x_end,
                                 std::vector<CandidatePair>& out);
    // Particles inserted this step in the C^p cell containing p (conflicting cells of the
    // same table cell included: the caller tests distances).
    template <class Visit>
    void forEachParticleInCell(const Vec3& p, Visit&& visit) const;

    // --- introspection (tests, benchmarks, docs) ---
    std::vector<int> classExponents() const;  // largest first; the last is C^p
    int particleClassExponent() const { return particle_exponent_; }
    int classesAddedAtRunTime() const { return added_at_run_time_; }
    // Cells of each class table, largest class first (as classExponents()).
    std::vector<std::uint64_t> tableSizes() const;
    std::size_t memoryBytes() const;

  private:
    // One cell of a class table, 16 bytes (a query touches one cache line per class):
    // its triangle and particle lists, valid when `stamp` is the current step's, and its
    // child flag, set when `child_stamp` is. Every fresh page of a table costs a page fault
    // (about 14 us on this VM, the price of a whole step of the cloth scene's queries), so
    // the cell is kept small.
    struct Cell {
        std::uint32_t stamp = 0, child_stamp = 0;
        Index triangle_head = -1, particle_head = -1;
    };
    // The static triangles' list and child flag of a cell, valid while they carry the
    // static epoch (across steps, until the static set or the tables change). In their
    // own array, allocated only when there are static triangles.
    struct StaticCell {
        std::uint32_t stamp = 0, child_stamp = 0;
        Index head = -1;
    };
    struct ClassTable {
        int exponent = 0;
        Real inverse_cell = 1;
        PrimeModulus modulus;
        std::vector<Cell> cells;
        std::vector<StaticCell> static_cells;  // empty without static triangles
        // This class's key of a voxel whose parent (next larger class) has key
        // `parent_key`: (parent_key + h~(v)) mod m_c in one reduction (the parent's key may
        // exceed m_c; the 64-bit sum wraps the same way for every caller).
        std::uint64_t chain(std::uint64_t parent_key, const Voxel& v) const {
            return modulus.reduce(parent_key + hashVoxelRaw(v));
        }
    };
    using Node = HierarchicalHashNode;
    // Recently met voxels of one class and their eq. 5.3 keys, direct-mapped by the
    // parities of the voxel's coordinates: the 2x2x2 neighbours of a box or of a path
    // never evict each other, and they share most of their ancestors, whose keys are then
    // reused instead of recomputed.
    struct KeyMemo {
        static constexpr int kWays = 8;
        Voxel voxel[kWays];
        std::uint64_t key[kWays];
        KeyMemo() {
            for (Voxel& v : voxel) v = {kNoVoxel, kNoVoxel, kNoVoxel};
        }
        static int way(const Voxel& v) {
            return int((v.x & 1) | ((v.y & 1) << 1) | ((v.z & 1) << 2));
        }
    };
    static constexpr VoxelIndex kNoVoxel = std::numeric_limits<VoxelIndex>::min();
    // The parent voxels of the last triangle box inserted in a class and their keys.
    struct ParentBox {
        Voxel lo{kNoVoxel, kNoVoxel, kNoVoxel}, hi{kNoVoxel, kNoVoxel, kNoVoxel};
        std::uint64_t key[8] = {};
    };
    // What one thread needs to answer path queries.
    struct QueryScratch {
        std::vector<KeyMemo> memo;           // per class
        std::vector<std::uint32_t> seen_by;  // per triangle: last query point that collected it
        std::uint32_t stamp = 0;
        Vec3 lo, hi;  // the current point's path box
        // The last visited voxel's deepest class reached (the child flags stopped the
        // descent there, or C^p) and its eq. 5.3 key.
        int depth = 0;
        std::uint64_t depth_key = 0;
        std::vector<CandidatePair> pairs;  // this thread's share of the output
    };
    int classOfBox(const AABB& box) const;
    void setUpClasses();
    void addClass(int exponent);
    void sizeTables();  // per-class sizes for this step's elements
    bool sizeTable(int class_index, std::uint64_t elements);  // true: resized (keys changed)
    void rekeyParticleClass();          // C^p resized: its triangles re-inserted
    int findClass(int exponent) const;  // index of the smallest class >= exponent, -1 if none
    void collect(const Vec3Array& x_start, const Vec3Array& x_end, bool insert,
                 const PathFilter& filter, std::vector<CandidatePair>& out);
    void queryRange(const Vec3Array& x_start, const Vec3Array& x_end, Index begin, Index end,
                    bool insert, const PathFilter& filter, QueryScratch& q,
                    std::vector<CandidatePair>& out);
    void visitVoxel(const Voxel& v, Index point, const PathFilter& filter, QueryScratch& q,
                    std::vector<CandidatePair>& out) const;
    std::uint64_t keyOf(const Voxel& v, int class_index) const;  // eq. 5.3
    std::uint64_t ancestorKey(const Voxel& a, int class_index, bool is_static);
    // only_class >= 0: only the triangles of that class.
    void insertRange(Index begin, Index end, bool is_static, int only_class = -1);
    static constexpr Index kParallelFrom = 4096;  // fewer points: path queries on one thread
    int levels(int from, int to) const { return classes_[from].exponent - classes_[to].exponent; }

    Settings settings_;
    SweptTriangles triangles_;
    std::vector<ClassTable> classes_;  // largest exponent first, C^p last
    int particle_exponent_ = 0;
    int added_at_run_time_ = 0;
    std::uint64_t particle_class_triangles_ = 0;  // triangles in C^p this step (sizeTables)
    std::uint32_t stamp_ = 0;
    bool inserted_ = false;
    Index particle_count_hint_ = 0;
    std::vector<int> triangle_class_;
    std::vector<int> class_of_exponent_;   // exponent - smallest -> class index
    std::vector<ParentBox> parent_boxes_;  // per class
    std::vector<Node> triangle_nodes_, particle_nodes_;
    std::vector<Node> static_nodes_;  // lists of the static triangles (kept across steps)
    std::uint32_t static_epoch_ = 0;  // stamp of the static lists and flags
    std::uint64_t static_version_ = ~std::uint64_t(0);  // triangles_.version() they were built from
    bool static_valid_ = false;                         // false: re-insert the static triangles
    std::vector<KeyMemo> insert_memo_;    // ancestors of the triangle voxels being inserted
    std::vector<QueryScratch> scratch_;   // per thread
    std::vector<std::uint32_t> end_key_;  // per particle: its C^p cell at the end of the step
    ParticleCellGrid grid_;
};

template <class Visit>
void HierarchicalHash::forEachParticleInCell(const Vec3& p, Visit&& visit) const {
    if (classes_.empty()) return;
    const int c = int(classes_.size()) - 1;
    const ClassTable& t = classes_[c];
    const std::uint64_t key = keyOf(voxelOf(p, t.inverse_cell), c);
    if (t.cells[key].stamp != stamp_) return;
    for (Index n = t.cells[key].particle_head; n >= 0; n = particle_nodes_[n].next)
        visit(particle_nodes_[n].item);
}

}  // namespace tomato::spatial
