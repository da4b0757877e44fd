#include "spatial/hierarchical_hash.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/error.h"
#include "spatial/prime.h"
#include "spatial/voxel_traversal.h"

namespace tomato::spatial {

namespace {
template <class T>
std::size_t bytesOf(const std::vector<T>& v) {
    return v.capacity() * sizeof(T);
}

// Eq. 5.1, dim(t) = ceil(ln(max(t)) / ln 2), computed exactly from the bits of the
// double (no ln(), no library call: it runs for every triangle of every step). For a
// normal x = 1.f * 2^k: dim = k when f = 0 (x a power of two), k + 1 otherwise.
int dimOf(Real largest_edge) {
    if (!(largest_edge > 0) || !std::isfinite(largest_edge))
        throw InputError("hierarchical hash: an element box has size " +
                         std::to_string(largest_edge) +
                         " (must be finite and > 0; is epsilon > 0?)");
    if (largest_edge < std::numeric_limits<Real>::min()) {  // subnormal: the slow exact way
        int e = 0;
        const Real f = std::frexp(largest_edge, &e);  // largest_edge = f * 2^e, f in [0.5, 1)
        return f == Real(0.5) ? e - 1 : e;
    }
    std::uint64_t bits = 0;
    std::memcpy(&bits, &largest_edge, sizeof bits);
    const int k = int((bits >> 52) & 0x7ff) - 1023;
    return (bits & ((std::uint64_t(1) << 52) - 1)) == 0 ? k : k + 1;
}
// Capacity for twice the cells asked for when a table must grow: the first step sizes
// the tables for the triangles alone (the particles are counted when they are inserted),
// the second for triangles and particles. Growing within the capacity keeps the pages
// the first step touched instead of faulting in a second, larger table (unused capacity
// is address space only: its pages are never touched).
template <class Cell>
void reserveTable(std::vector<Cell>& cells, std::uint64_t m) {
    if (cells.capacity() < m) {
        cells.clear();
        cells.reserve(2 * m);
    }
}
}  // namespace

void HierarchicalHash::build(const Vec3Array& points, Real radius, NeighbourLists& out) {
    grid_.build(points, radius, out);
}

void HierarchicalHash::beginStep() {
    triangles_.clear();
    inserted_ = false;
    if (++stamp_ == 0) {
        // Timestamp wrapped (after 4e9 steps): clear once so no stale cell reads as live.
        for (ClassTable& t : classes_) std::fill(t.cells.begin(), t.cells.end(), Cell{});
        stamp_ = 1;
        static_valid_ = false;
    }
}

int HierarchicalHash::classOfBox(const AABB& box) const {
    return std::max(dimOf(box.size().maxCoeff()), particle_exponent_);
}

int HierarchicalHash::findClass(int exponent) const {
    for (int c = int(classes_.size()) - 1; c >= 0; --c)
        if (classes_[c].exponent >= exponent) return c;
    return -1;
}

void HierarchicalHash::addClass(int exponent) {
    // Sized by sizeTables() before anything is inserted.
    ClassTable t;
    t.exponent = exponent;
    t.inverse_cell = std::ldexp(Real(1), -exponent);
    static_valid_ = false;  // every key below the new class changes (eq. 5.3)
    auto at = std::find_if(classes_.begin(), classes_.end(),
                           [&](const ClassTable& c) { return c.exponent < exponent; });
    classes_.insert(at, std::move(t));
}

bool HierarchicalHash::sizeTable(int c, std::uint64_t elements) {
    ClassTable& t = classes_[std::size_t(c)];
    if (!t.cells.empty() && elements <= t.modulus.value()) return false;
    const std::uint64_t m = nextPrime(std::max<std::uint64_t>(elements, 61));
    t.modulus = PrimeModulus(m);
    reserveTable(t.cells, m);
    t.cells.assign(m, Cell{});
    t.static_cells.clear();  // re-allocated with the static lists, which are now stale
    static_valid_ = false;   // the keys of this class and of every smaller one change
    return true;
}

void HierarchicalHash::sizeTables() {
    // Every table >= the element count, as the thesis: all triangles and the particles of
    // the last step (collect() grows C^p if more come). (Sized per class by the class's
    // own elements instead, the tables have fewer cells and the linear hash of eq. 5.2
    // more conflicts: the plates scene walks 20-200 % more list entries, depending on
    // m.)
    const std::uint64_t total =
        std::uint64_t(triangles_.count()) + std::uint64_t(particle_count_hint_);
    for (int c = 0; c < int(classes_.size()); ++c) sizeTable(c, total);
    // C^p's own triangles: with the particles they size it in collect().
    const int p = int(classes_.size()) - 1, smallest = classes_.back().exponent;
    particle_class_triangles_ = 0;
    for (Index t = 0; t < triangles_.count(); ++t)
        particle_class_triangles_ +=
            class_of_exponent_[std::size_t(triangle_class_[t] - smallest)] == p;
}

void HierarchicalHash::rekeyParticleClass() {
    // C^p was resized in the middle of a step (more particles than it was sized for):
    // its triangles go into the new table; no class lies below it, so no other key changes.
    const int p = int(classes_.size()) - 1;
    const Index n_static = triangles_.staticCount();
    if (n_static > 0) {
        classes_[std::size_t(p)].static_cells.assign(classes_[std::size_t(p)].cells.size(),
                                                     StaticCell{});
        insertRange(0, n_static, true, p);
    }
    static_valid_ = true;  // the larger classes' static lists did not change
    insertRange(n_static, triangles_.count(), false, p);
}

void HierarchicalHash::setUpClasses() {
    // Pre-processing of sec. 5.3.1: the distinct dims of the elements, C^p, a sentinel.
    classes_.clear();
    static_valid_ = false;
    std::vector<int> exponents;
    if (settings_.particle_radius > 0) exponents.push_back(particle_exponent_);
    for (const AABB& b : triangles_.boxes()) exponents.push_back(classOfBox(b));
    std::sort(exponents.begin(), exponents.end());
    exponents.erase(std::unique(exponents.begin(), exponents.end()), exponents.end());
    if (exponents.empty()) return;
    exponents.push_back(exponents.back() + 1);  // the sentinel
    for (int e : exponents) addClass(e);
}

std::uint64_t HierarchicalHash::keyOf(const Voxel& v, int c) const {
    std::uint64_t key = 0;
    for (int i = 0; i <= c; ++i)
        key = classes_[std::size_t(i)].chain(key, parentVoxel(v, levels(i, c)));
    return key;
}

std::uint64_t HierarchicalHash::ancestorKey(const Voxel& a, int c, bool is_static) {
    // The key of voxel a of class c as the ancestor of an inserted triangle voxel: its
    // cell learns it has a child (a static child flag for a static triangle). Memoised,
    // so each ancestor is marked once per run of voxels sharing it (the memo is reset
    // with every insertRange()).
    KeyMemo& m = insert_memo_[std::size_t(c)];
    const int w = KeyMemo::way(a);
    if (m.voxel[w] == a) return m.key[w];
    const std::uint64_t parent =
        c > 0 ? ancestorKey(parentVoxel(a, levels(c - 1, c)), c - 1, is_static) : 0;
    const std::uint64_t key = classes_[std::size_t(c)].chain(parent, a);
    if (is_static)
        classes_[std::size_t(c)].static_cells[key].child_stamp = static_epoch_;
    else
        classes_[std::size_t(c)].cells[key].child_stamp = stamp_;
    m.voxel[w] = a;
    m.key[w] = key;
    return key;
}

void HierarchicalHash::insertTriangles() {
    const Index n_triangles = triangles_.count();
    if (settings_.particle_radius > 0) {
        const int pe = dimOf(settings_.particle_radius);
        if (classes_.empty() || classes_.back().exponent != pe) {
            particle_exponent_ = pe;
            setUpClasses();
        }
    } else if (classes_.empty()) {
        // No particles: C^p is the smallest triangle class of the first step.
        particle_exponent_ = std::numeric_limits<int>::max();
        for (const AABB& b : triangles_.boxes())
            particle_exponent_ = std::min(particle_exponent_, dimOf(b.size().maxCoeff()));
        if (n_triangles == 0) particle_exponent_ = 0;
        setUpClasses();
    }
    if (!classes_.empty()) particle_exponent_ = classes_.back().exponent;
    if (classes_.empty()) {
        inserted_ = true;
        return;
    }

    // Classify every triangle first: a class added now changes every key (eq. 5.3). The
    // static triangles' classes are known unless they are re-inserted.
    if (triangles_.version() != static_version_) static_valid_ = false;
    const Index n_static = triangles_.staticCount();
    triangle_class_.resize(std::size_t(n_triangles));
    for (Index t = static_valid_ ? n_static : 0; t < n_triangles; ++t) {
        const int d = classOfBox(triangles_.boxes()[t]);
        triangle_class_[t] = d;
        if (d > classes_.front().exponent) {
            // Outgrew the sentinel (sec. 5.3.1): a new largest class and a new sentinel.
            addClass(d);
            addClass(d + 1);
            added_at_run_time_ += 1;
        }
    }
    // Class index of each exponent, so that a triangle finds its table without a search.
    const int smallest = classes_.back().exponent, largest = classes_.front().exponent;
    class_of_exponent_.assign(std::size_t(largest - smallest + 1), -1);
    for (int e = smallest; e <= largest; ++e)
        class_of_exponent_[std::size_t(e - smallest)] = findClass(e);
    sizeTables();
    if (!static_valid_) {
        // A new epoch makes every old static list and flag stale at once.
        if (++static_epoch_ == 0) {
            for (ClassTable& t : classes_)
                std::fill(t.static_cells.begin(), t.static_cells.end(), StaticCell{});
            static_epoch_ = 1;
        }
        for (ClassTable& t : classes_) {
            if (n_static == 0)
                t.static_cells.clear();  // queries then skip the static lists
            else if (t.static_cells.size() != t.cells.size())
                t.static_cells.assign(t.cells.size(), StaticCell{});
        }
        static_nodes_.clear();
        // A box is at most its class's cell size on every axis (eq. 5.1), so it spans at
        // most 2 x 2 x 2 voxels: 8 nodes per triangle is a bound, reserved once.
        if (static_nodes_.capacity() < 8 * std::size_t(n_static))
            static_nodes_.reserve(8 * std::size_t(n_static));
        insertRange(0, n_static, true);
        static_valid_ = true;
        static_version_ = triangles_.version();
    }
    // Headroom so that a count varying from step to step stops reallocating after warm-up.
    // (Reserving the 8-per-triangle bound up front instead measures slower on the cloth
    // scene: fewer page faults, but slower vertex queries afterwards.)
    if (triangle_nodes_.capacity() < triangle_nodes_.size() + triangle_nodes_.size() / 8)
        triangle_nodes_.reserve(2 * triangle_nodes_.size());
    triangle_nodes_.clear();
    insertRange(n_static, n_triangles, false);
    particle_nodes_.clear();
    inserted_ = true;
}

void HierarchicalHash::insertRange(Index begin, Index end, bool is_static, int only_class) {
    // Triangles [begin, end) into their class tables (eq. 5.3 keys), in the per-step lists
    // or, for static triangles, in the lists kept across steps.
    insert_memo_.assign(classes_.size(), KeyMemo{});
    const int smallest = classes_.back().exponent;
    // The parents' keys of the last box inserted in each class: the two triangles of a
    // quad, and neighbouring triangles, mostly have the same parents (eq. 5.3's chain is
    // then not walked again).
    parent_boxes_.assign(classes_.size(), ParentBox{});
    for (Index t = begin; t < end; ++t) {
        const int c = class_of_exponent_[std::size_t(triangle_class_[t] - smallest)];
        if (only_class >= 0 && c != only_class) continue;
        ClassTable& table = classes_[c];
        const AABB& box = triangles_.boxes()[t];
        const Voxel lo = voxelOf(box.min, table.inverse_cell),
                    hi = voxelOf(box.max, table.inverse_cell);
        const int up = c > 0 ? levels(c - 1, c) : 0;
        // The parents of the box's voxels: usually 1 to 8, their keys computed once here.
        const Voxel plo = parentVoxel(lo, up), phi = parentVoxel(hi, up);
        const VoxelIndex nx = phi.x - plo.x + 1, nxy = nx * (phi.y - plo.y + 1);
        const bool few_parents = c > 0 && nxy * (phi.z - plo.z + 1) <= 8;
        ParentBox& pb = parent_boxes_[std::size_t(c)];
        if (few_parents && !(pb.lo == plo && pb.hi == phi)) {
            for (VoxelIndex z = plo.z; z <= phi.z; ++z)
                for (VoxelIndex y = plo.y; y <= phi.y; ++y)
                    for (VoxelIndex x = plo.x; x <= phi.x; ++x)
                        pb.key[(x - plo.x) + nx * (y - plo.y) + nxy * (z - plo.z)] =
                            ancestorKey({x, y, z}, c - 1, is_static);
            pb.lo = plo;
            pb.hi = phi;
        }
        for (VoxelIndex z = lo.z; z <= hi.z; ++z)
            for (VoxelIndex y = lo.y; y <= hi.y; ++y) {
                const VoxelIndex row = nx * ((y >> up) - plo.y) + nxy * ((z >> up) - plo.z) - plo.x;
                for (VoxelIndex x = lo.x; x <= hi.x; ++x) {
                    // Eq. 5.3: the parent's key (which marked every ancestor's child flag)
                    // shifts this voxel's own eq. 5.2 hash.
                    const std::uint64_t parent =
                        few_parents ? pb.key[row + (x >> up)]
                        : c > 0     ? ancestorKey(parentVoxel({x, y, z}, up), c - 1, is_static)
                                    : 0;
                    const std::uint64_t key = table.chain(parent, {x, y, z});
                    if (is_static) {
                        StaticCell& cell = table.static_cells[key];
                        if (cell.stamp != static_epoch_) {
                            cell.stamp = static_epoch_;
                            cell.head = -1;
                        }
                        static_nodes_.push_back({t, cell.head});
                        cell.head = Index(static_nodes_.size()) - 1;
                        continue;
                    }
                    Cell& cell = table.cells[key];
                    if (cell.stamp != stamp_) {
                        cell.stamp = stamp_;
                        cell.triangle_head = cell.particle_head = -1;
                    }
                    triangle_nodes_.push_back({t, cell.triangle_head});
                    cell.triangle_head = Index(triangle_nodes_.size()) - 1;
                }
            }
    }
}

namespace {
// The cell-list walk of a path query, shared by the per-step and the static lists. Raw
// pointers: with vectors the compiler reloads each data pointer per entry (the push_back
// into `out` might alias them). The box test is pathMeetsBox (swept_triangles.h) with the
// axes reordered, z before y: a cloth lies across x and z, so its thin y extent rarely
// rejects and testing it last saves comparisons (the result does not depend on the order).
inline void walkList(const HierarchicalHashNode* nodes, Index k, const AABB* boxes, const Vec3& lo,
                     const Vec3& hi, std::uint32_t* seen_by, std::uint32_t stamp, Index point,
                     const PathFilter& filter, std::vector<CandidatePair>& out) {
    const Real lx = lo.x(), ly = lo.y(), lz = lo.z(), hx = hi.x(), hy = hi.y(), hz = hi.z();
    for (; k >= 0; k = nodes[k].next) {
        const Index tri = nodes[k].item;
        const AABB& b = boxes[tri];
        if (lx <= b.max.x() && b.min.x() <= hx && lz <= b.max.z() && b.min.z() <= hz &&
            ly <= b.max.y() && b.min.y() <= hy && seen_by[tri] != stamp) {
            seen_by[tri] = stamp;
            if (!filter.isOwn(point, tri)) out.push_back({point, tri});
        }
    }
}
}  // namespace

void HierarchicalHash::visitVoxel(const Voxel& v, Index point, const PathFilter& filter,
                                  QueryScratch& q, std::vector<CandidatePair>& out) const {
    // Classes from the largest to C^p (fig. 5.4); a cell whose child flag is off has no
    // triangle below it, so the smaller classes are skipped.
    const int p = int(classes_.size()) - 1;
    const AABB* boxes = triangles_.boxes().data();
    std::uint32_t* seen_by = q.seen_by.data();
    std::uint64_t key = 0;
    int c = 0;
    for (; c <= p; ++c) {
        const Voxel a = parentVoxel(v, levels(c, p));
        KeyMemo& m = q.memo[std::size_t(c)];
        const int w = KeyMemo::way(a);
        const ClassTable& table = classes_[std::size_t(c)];
        if (m.voxel[w] == a) {
            key = m.key[w];
        } else {
            key = table.chain(key, a);
            m.voxel[w] = a;
            m.key[w] = key;
        }
        const Cell& cell = table.cells[key];
        // Box test first (in walkList): most triangles of a larger cell are far from a
        // short path, and a rejected one needs no "already paired" mark.
        if (cell.stamp == stamp_)
            walkList(triangle_nodes_.data(), cell.triangle_head, boxes, q.lo, q.hi, seen_by,
                     q.stamp, point, filter, out);
        bool child = cell.child_stamp == stamp_;
        if (!table.static_cells.empty()) {
            const StaticCell& sc = table.static_cells[key];
            if (sc.stamp == static_epoch_)
                walkList(static_nodes_.data(), sc.head, boxes, q.lo, q.hi, seen_by, q.stamp, point,
                         filter, out);
            child = child || sc.child_stamp == static_epoch_;
        }
        if (c < p && !child) break;
    }
    q.depth = std::min(c, p);
    q.depth_key = key;
}

void HierarchicalHash::queryRange(const Vec3Array& x_start, const Vec3Array& x_end, Index begin,
                                  Index end, bool insert, const PathFilter& filter, QueryScratch& q,
                                  std::vector<CandidatePair>& out) {
    const int p = int(classes_.size()) - 1;  // C^p, the smallest class
    const Real cell = std::ldexp(Real(1), classes_[p].exponent);
    for (Index i = begin; i < end; ++i) {
        if (++q.stamp == 0) {
            std::fill(q.seen_by.begin(), q.seen_by.end(), 0);
            q.stamp = 1;
        }
        q.lo = x_start[i].cwiseMin(x_end[i]);
        q.hi = x_start[i].cwiseMax(x_end[i]);
        Voxel last;
        traverseVoxels(x_start[i], x_end[i], cell, [&](const Voxel& v) {
            last = v;
            visitVoxel(v, i, filter, q, out);
        });
        if (insert) {
            // The last voxel visited is the end voxel, voxelOf(x_end[i]) (voxel_traversal.h),
            // and its eq. 5.3 key is known down to the class where the visit stopped: only
            // the smaller classes' terms remain to add.
            std::uint64_t key = q.depth_key;
            for (int c = q.depth + 1; c <= p; ++c)
                key = classes_[std::size_t(c)].chain(key, parentVoxel(last, levels(c, p)));
            end_key_[i] = std::uint32_t(key);
        }
    }
}

void HierarchicalHash::collect(const Vec3Array& x_start, const Vec3Array& x_end, bool insert,
                               const PathFilter& filter, std::vector<CandidatePair>& out) {
    if (x_start.size() != x_end.size())
        throw InputError("hierarchical hash: start and end positions differ in size (" +
                         std::to_string(x_start.size()) + " vs " + std::to_string(x_end.size()) +
                         ")");
    if (!inserted_) insertTriangles();
    if (classes_.empty()) return;
    const Index n = Index(x_start.size());
    if (insert && end_key_.size() < std::size_t(n))
        end_key_.resize(std::size_t(n) + std::size_t(n) / 8);
    if (insert) {
        // More particles than C^p was sized for (the first step, or a growing fluid).
        const int p = int(classes_.size()) - 1;
        if (sizeTable(p, particle_class_triangles_ + std::uint64_t(n))) rekeyParticleClass();
    }
    // Below a few thousand points a parallel region costs more than it saves (and far
    // more on a loaded machine, where a descheduled thread stalls the whole region).
    const int threads = n >= kParallelFrom ? omp_get_max_threads() : 1;
    if (scratch_.size() < std::size_t(threads)) scratch_.resize(std::size_t(threads));
    for (int t = 0; t < threads; ++t) {
        QueryScratch& q = scratch_[std::size_t(t)];
        q.memo.assign(classes_.size(), KeyMemo{});  // classes may have changed
        if (q.seen_by.size() < std::size_t(triangles_.count()))
            q.seen_by.resize(std::size_t(triangles_.count()), 0);
    }
    if (threads == 1) {
        queryRange(x_start, x_end, 0, n, insert, filter, scratch_[0], out);
    } else {
        int used = 1;
#pragma omp parallel num_threads(threads)
        {
            const int t = omp_get_thread_num(), nt = omp_get_num_threads();
            if (t == 0) used = nt;
            QueryScratch& q = scratch_[std::size_t(t)];
            q.pairs.clear();
            // Contiguous ranges, concatenated in order below: the same sequence of pairs
            // as one thread would give.
            queryRange(x_start, x_end, Index(std::int64_t(n) * t / nt),
                       Index(std::int64_t(n) * (t + 1) / nt), insert, filter, q, q.pairs);
        }
        for (int t = 0; t < used; ++t)
            out.insert(out.end(), scratch_[t].pairs.begin(), scratch_[t].pairs.end());
    }
    if (insert) {
        // Linked in order, so a cell's list does not depend on the number of threads.
        // Headroom so that a count varying from step to step stops reallocating.
        if (particle_nodes_.capacity() < std::size_t(n))
            particle_nodes_.reserve(std::size_t(n) + std::size_t(n) / 8);
        ClassTable& t = classes_.back();
        for (Index i = 0; i < n; ++i) {
            Cell& cell = t.cells[end_key_[i]];
            if (cell.stamp != stamp_) {
                cell.stamp = stamp_;
                cell.triangle_head = cell.particle_head = -1;
            }
            particle_nodes_.push_back({i, cell.particle_head});
            cell.particle_head = Index(particle_nodes_.size() - 1);
        }
        particle_count_hint_ = std::max(particle_count_hint_, n);
    }
}

void HierarchicalHash::collectParticleCandidates(const Vec3Array& x_start, const Vec3Array& x_end,
                                                 std::vector<CandidatePair>& out) {
    collect(x_start, x_end, true, PathFilter{}, out);
}

void HierarchicalHash::collectVertexCandidates(const Vec3Array& x_start, const Vec3Array& x_end,
                                               std::vector<CandidatePair>& out) {
    collect(x_start, x_end, false, PathFilter{}, out);
}

void HierarchicalHash::collectVertexCandidates(const Vec3Array& x_start, const Vec3Array& x_end,
                                               const std::vector<TriangleIndices>& mesh,
                                               Index first_triangle,
                                               std::vector<CandidatePair>& out) {
    collect(x_start, x_end, false, PathFilter{&mesh, first_triangle}, out);
}

std::vector<int> HierarchicalHash::classExponents() const {
    std::vector<int> e;
    for (const ClassTable& t : classes_) e.push_back(t.exponent);
    return e;
}

std::size_t HierarchicalHash::memoryBytes() const {
    std::size_t bytes =
        triangles_.memoryBytes() + bytesOf(triangle_class_) + bytesOf(class_of_exponent_) +
        bytesOf(parent_boxes_) + bytesOf(triangle_nodes_) + bytesOf(static_nodes_) +
        bytesOf(particle_nodes_) + bytesOf(insert_memo_) + bytesOf(end_key_) + grid_.memoryBytes();
    for (const QueryScratch& q : scratch_)
        bytes += bytesOf(q.memo) + bytesOf(q.seen_by) + bytesOf(q.pairs);
    for (const ClassTable& t : classes_) bytes += bytesOf(t.cells) + bytesOf(t.static_cells);
    return bytes;
}

std::vector<std::uint64_t> HierarchicalHash::tableSizes() const {
    std::vector<std::uint64_t> m;
    for (const ClassTable& t : classes_) m.push_back(t.modulus.value());
    return m;
}

}  // namespace tomato::spatial
