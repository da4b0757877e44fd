#include "spatial/particle_cell_grid.h"

#include <omp.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "core/error.h"
#include "spatial/prime.h"
#include "spatial/radius_kernel.h"

namespace tomato::spatial {

namespace {
template <class T>
std::size_t bytesOf(const std::vector<T>& v) {
    return v.capacity() * sizeof(T);
}
// Asks for transparent huge pages on a large, not yet touched buffer: its first touch
// then costs one page fault per 2 MB instead of one per 4 KB. Page faults dominate the
// first build of a million particles (hundreds of MB of fresh lists), on virtual
// machines most of all. Only advice: where the kernel declines, nothing changes.
void adviseHugePages(void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
    if (bytes < 4 * kHuge) return;
    const std::uintptr_t begin = (std::uintptr_t(data) + kHuge - 1) & ~(kHuge - 1);
    const std::uintptr_t end = (std::uintptr_t(data) + bytes) & ~(kHuge - 1);
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
    (void)data;
    (void)bytes;
#endif
}
// Grow with headroom so that lists that vary a little from step to step stop
// reallocating after the warm-up.
template <class T>
void resizeWithHeadroom(std::vector<T>& v, std::size_t n) {
    if (n > v.capacity()) {
        v.reserve(n + n / 4 + 16);
        adviseHugePages(v.data(), v.capacity() * sizeof(T));
    }
    v.resize(n);
}
}  // namespace

std::size_t ParticleCellGrid::memoryBytes() const {
    std::size_t bytes = bytesOf(keys_) + bytesOf(cell_start_) + bytesOf(sx_) + bytesOf(sy_) +
                        bytesOf(sz_) + bytesOf(sorted_id_);
    bytes += bytesOf(list_start_) + bytesOf(first_unit_) + bytesOf(rank_);
    for (const ListBuffer& b : buffers_) bytes += b.capacity * sizeof(Index);
    return bytes;
}

Voxel ParticleCellGrid::voxelOfPoint(Real x, Real y, Real z) const {
    Voxel v{voxelCoordinate(x - origin_.x(), inverse_cell_),
            voxelCoordinate(y - origin_.y(), inverse_cell_),
            voxelCoordinate(z - origin_.z(), inverse_cell_)};
    if (dense_) {
        // The last cell is closed: rounding may put the box maximum one cell out.
        v.x = std::clamp<VoxelIndex>(v.x, 0, dims_[0] - 1);
        v.y = std::clamp<VoxelIndex>(v.y, 0, dims_[1] - 1);
        v.z = std::clamp<VoxelIndex>(v.z, 0, dims_[2] - 1);
    }
    return v;
}

VoxelIndex ParticleCellGrid::binOf(Real x) const {
    // Monotone in x (a rounded subtraction and product, then a clamp): a point at or
    // right of x is never in a bin left of binOf(x). Below the origin: bin 0.
    // The clamp to [0, row_bins_ - 0.5] is done on the double (also monotone), so the
    // truncation gives a valid bin without a second clamp.
    return VoxelIndex(
        std::min(std::max((x - origin_.x()) * inverse_bin_, Real(0)), Real(row_bins_) - Real(0.5)));
}

Voxel ParticleCellGrid::voxelOfSorted(Index p) const {
    return voxelOfPoint(sx_[p], sy_[p], sz_[p]);
}

std::uint64_t ParticleCellGrid::bucketOf(const Voxel& v) const {
    if (dense_) return std::uint64_t(v.x + dims_[0] * (v.y + dims_[1] * v.z));
    return hashVoxel(v, buckets_);
}

void ParticleCellGrid::sort(const Vec3Array& points, Real radius) {
    if (!(radius > 0) || !std::isfinite(radius))
        throw InputError("neighbour search: radius must be finite and > 0, got " +
                         std::to_string(radius));
    n_ = Index(points.size());
    AABB box;
    Real max_abs = 0;
    for (const Vec3& p : points) {
        if (!p.allFinite()) throw InputError("neighbour search: a particle position is not finite");
        box.expand(p);
        max_abs = std::max(max_abs, p.cwiseAbs().maxCoeff());
    }
    // A cell slightly larger than r, by more than the rounding of (x - origin) / cell,
    // so that two points within r never fall two cells apart.
    cell_ = radius * (1 + 1e-9) + 32 * DBL_EPSILON * (max_abs + radius);
    inverse_cell_ = 1 / cell_;
    origin_ = n_ > 0 ? box.min : Vec3::Zero();
    Real cells = 1;
    for (int a = 0; a < 3; ++a) {
        const Real extent = n_ > 0 ? box.max[a] - box.min[a] : 0;
        const Real d = std::floor(extent * inverse_cell_) + 1;
        cells *= d;
        dims_[a] = d < kMaxVoxelCoordinate ? VoxelIndex(d) : VoxelIndex(kMaxVoxelCoordinate);
    }
    dense_ = cells <= Real(8) * n_ + 4096;
    // About one particle per x bin, at most 8 bins per cell (the bins are only worth
    // their index arithmetic where a cell holds several particles).
    bins_ = 1;
    if (dense_)
        while (bins_ < 8 && Real(2 * bins_) * cells <= Real(n_)) bins_ *= 2;
    row_bins_ = dims_[0] * bins_;
    inverse_bin_ = inverse_cell_ * Real(bins_);  // a power of two: exact
    buckets_ =
        dense_ ? std::uint64_t(cells) * std::uint64_t(bins_) : nextPrime(2 * std::uint64_t(n_) + 1);

    resizeWithHeadroom(keys_, n_);
    resizeWithHeadroom(cell_start_, buckets_ + 1);
    std::fill(cell_start_.begin(), cell_start_.end(), 0);
    if (dense_) {
        // Every coordinate is >= the origin (the box minimum), so truncation is floor.
        const Real oy = origin_.y(), oz = origin_.z();
        for (Index i = 0; i < n_; ++i) {
            const Vec3& p = points[i];
            const VoxelIndex y = std::min(VoxelIndex((p.y() - oy) * inverse_cell_), dims_[1] - 1);
            const VoxelIndex z = std::min(VoxelIndex((p.z() - oz) * inverse_cell_), dims_[2] - 1);
            const std::uint64_t k = std::uint64_t(binOf(p.x()) + row_bins_ * (y + dims_[1] * z));
            keys_[i] = std::uint32_t(k);
            ++cell_start_[k + 1];
        }
    } else {
        for (Index i = 0; i < n_; ++i) {
            const Vec3& p = points[i];
            const std::uint64_t k = bucketOf(voxelOfPoint(p.x(), p.y(), p.z()));
            keys_[i] = std::uint32_t(k);
            ++cell_start_[k + 1];
        }
    }
    for (std::uint64_t k = 0; k < buckets_; ++k) cell_start_[k + 1] += cell_start_[k];
    resizeWithHeadroom(sx_, n_);
    resizeWithHeadroom(sy_, n_);
    resizeWithHeadroom(sz_, n_);
    resizeWithHeadroom(sorted_id_, n_);
    // Counting sort: cell_start_[k] walks to the end of bucket k, then is shifted back.
    const bool small = n_ < kParallelFrom;
    if (small) resizeWithHeadroom(rank_, n_);
    for (Index i = 0; i < n_; ++i) {
        const Index p = cell_start_[keys_[i]]++;
        sx_[p] = points[i].x();
        sy_[p] = points[i].y();
        sz_[p] = points[i].z();
        sorted_id_[p] = i;
        if (small) rank_[i] = p;
    }
    for (std::uint64_t k = buckets_; k > 0; --k) cell_start_[k] = cell_start_[k - 1];
    cell_start_[0] = 0;
}

int ParticleCellGrid::gatherHashed(const Voxel& c, IndexRange* rows) const {
    // Several neighbour cells may share a bucket (a hash conflict): visit it once.
    std::uint64_t seen[27];
    int n_seen = 0, count = 0;
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const std::uint64_t k = hashVoxel({c.x + dx, c.y + dy, c.z + dz}, buckets_);
                if (std::find(seen, seen + n_seen, k) != seen + n_seen) continue;
                seen[n_seen++] = k;
                const Index b = cell_start_[k], e = cell_start_[k + 1];
                if (b < e) rows[count++] = {b, e};
            }
    return count;
}

void ParticleCellGrid::denseUnit(Index zy, DenseUnit& u) const {
    // The <= 9 rows of cells at (y-1..y+1, z-1..z+1); empty rows are left out.
    const VoxelIndex y = zy % dims_[1], z = zy / dims_[1];
    u.n_rows = 0;
    for (VoxelIndex rz = std::max<VoxelIndex>(z - 1, 0); rz <= std::min(z + 1, dims_[2] - 1); ++rz)
        for (VoxelIndex ry = std::max<VoxelIndex>(y - 1, 0); ry <= std::min(y + 1, dims_[1] - 1);
             ++ry) {
            const std::uint64_t base = std::uint64_t(row_bins_ * (ry + dims_[1] * rz));
            if (cell_start_[base] == cell_start_[base + std::uint64_t(row_bins_)]) continue;
            u.rows[u.n_rows++] = {base, int(ry - y + 1) + 3 * int(rz - z + 1)};
        }
    u.ylo = origin_.y() + Real(y) * cell_;
    u.yhi = u.ylo + cell_;
    u.zlo = origin_.z() + Real(z) * cell_;
    u.zhi = u.zlo + cell_;
}

inline int ParticleCellGrid::denseRuns(const DenseUnit& u, Real px, Real py, Real pz,
                                       IndexRange* runs, std::size_t& candidates) const {
    // In each neighbour row, only the x bins that overlap [x - h, x + h]. With w = cell_
    // >= r and d the particle's distance to the row in (y, z), a point of the row within
    // r lies within the half chord sqrt(r^2 - d^2) <= r - d^2 / (2 r) <= w - d^2 / (2 w)
    // = h in x (sqrt(1 - t) <= 1 - t / 2): no square root, and exact, since w exceeds r by
    // more than the rounding of d, of h and of x -+ h, and binOf is monotone. A row with
    // d > w is skipped (only corner rows can be).
    const Real w = cell_, w2 = cell_ * cell_, inv2w = 1 / (2 * cell_);
    // Squared (y, z) distances to the rows below, at and above the particle's own.
    const Real by = std::max(py - u.ylo, Real(0)), ay = std::max(u.yhi - py, Real(0));
    const Real bz = std::max(pz - u.zlo, Real(0)), az = std::max(u.zhi - pz, Real(0));
    const Real by2 = by * by, ay2 = ay * ay, bz2 = bz * bz, az2 = az * az;
    // Indexed by DenseRow::side: (dy + 1) + 3 (dz + 1).
    const Real side_d2[9] = {by2 + bz2, bz2, ay2 + bz2, by2, 0, ay2, by2 + az2, az2, ay2 + az2};
    int n_runs = 0;
    for (int i = 0; i < u.n_rows; ++i) {
        const DenseRow& r = u.rows[i];
        const Real d2 = side_d2[r.side];
        if (d2 > w2) continue;
        const Real h = w - d2 * inv2w;
        const Index b = cell_start_[r.base + std::uint64_t(binOf(px - h))];
        const Index e = cell_start_[r.base + std::uint64_t(binOf(px + h)) + 1];
        runs[n_runs] = {b, e};
        n_runs += b < e;
        candidates += std::size_t(e - b);
    }
    return n_runs;
}

Index ParticleCellGrid::unitCount() const {
    return dense_ ? Index(dims_[1] * dims_[2]) : Index(buckets_);
}

Index ParticleCellGrid::unitStart(Index u) const {
    return cell_start_[dense_ ? std::uint64_t(u) * std::uint64_t(row_bins_) : std::uint64_t(u)];
}

void ParticleCellGrid::ListBuffer::reserve(std::size_t needed) {
    if (needed <= capacity) return;
    // Grows keeping what is written; new Index[] leaves the memory uninitialised (no
    // zero-filling pass over hundreds of MB on the first build).
    const std::size_t grown = std::max(needed, capacity + capacity / 2);
    std::unique_ptr<Index[]> bigger(new Index[grown]);
    adviseHugePages(bigger.get(), grown * sizeof(Index));
    std::copy(data.get(), data.get() + size, bigger.get());
    data = std::move(bigger);
    capacity = grown;
}

void ParticleCellGrid::listsOfUnits(Index unit_begin, Index unit_end, Real radius,
                                    RadiusKernel kernel, ListBuffer& buf, Index* offsets) {
    const Real r2 = radius * radius;
    const Real* X = sx_.data();
    const Real* Y = sy_.data();
    const Real* Z = sz_.data();
    const Index* ids = sorted_id_.data();
    IndexRange runs[27];
    // One particle: its runs are already in `runs`, `candidates` their total length.
    auto emit = [&](Index p, int n_runs, std::size_t candidates) {
        buf.reserve(buf.size + candidates + 4);  // the kernel may write 4 ids past the hits
        Index* const start = buf.data.get() + buf.size;
        Index* const dst = kernel(X[p], Y[p], Z[p], r2, X, Y, Z, ids, runs, n_runs, start);
        list_start_[p] = Index(buf.size);
        buf.size += std::size_t(dst - start);
        offsets[ids[p] + 1] = Index(dst - start);
    };
    if (dense_) {
        DenseUnit u;
        for (Index zy = unit_begin; zy < unit_end; ++zy) {
            denseUnit(zy, u);
            const Index p_end = cell_start_[std::uint64_t(zy + 1) * std::uint64_t(row_bins_)];
            for (Index p = cell_start_[std::uint64_t(zy) * std::uint64_t(row_bins_)]; p < p_end;
                 ++p) {
                std::size_t candidates = 0;
                const int n_runs = denseRuns(u, X[p], Y[p], Z[p], runs, candidates);
                emit(p, n_runs, candidates);
            }
        }
        return;
    }
    for (Index k = unit_begin; k < unit_end; ++k) {
        Index a = cell_start_[k];
        const Index bucket_end = cell_start_[k + 1];
        while (a < bucket_end) {
            // A run of particles of the same cell (a bucket may mix cells).
            const Voxel c = voxelOfSorted(a);
            Index b = a + 1;
            while (b < bucket_end && voxelOfSorted(b) == c) ++b;
            const int n_runs = gatherHashed(c, runs);
            std::size_t candidates = 0;
            for (int i = 0; i < n_runs; ++i) candidates += std::size_t(runs[i].end - runs[i].begin);
            for (Index p = a; p < b; ++p) emit(p, n_runs, candidates);
            a = b;
        }
    }
}

void ParticleCellGrid::listsInCallerOrder(Real radius, RadiusKernel kernel, NeighbourLists& out) {
    const Real r2 = radius * radius;
    const Real* X = sx_.data();
    const Real* Y = sy_.data();
    const Real* Z = sz_.data();
    const Index* ids = sorted_id_.data();
    Index* offsets = out.offsets.data();
    std::vector<Index>& indices = out.indices;
    // Capacity for the expected lists (the last build's length, or ~50 at first), but
    // the size grows only a page or so ahead of what is written: resize() zero-fills, and
    // on a fresh structure each page it touches is a page fault (several microseconds on
    // a virtual machine). A steady state writes almost no zeros and allocates nothing.
    const double per_particle = last_per_particle_ > 0 ? last_per_particle_ * 1.05 + 2 : 50;
    const std::size_t expected = std::size_t(double(n_) * per_particle) + 64;
    if (indices.capacity() < expected) indices.reserve(expected);
    std::size_t pos = 0;
    offsets[0] = 0;
    IndexRange runs[27];
    int n_runs = 0;
    std::size_t candidates = 0;
    DenseUnit u;
    std::uint64_t unit_first = 1, unit_last = 0;  // the bucket range of the unit in `u` (none yet)
    Voxel cell{};
    bool have_cell = false;
    for (Index i = 0; i < n_; ++i) {
        const Index p = rank_[i];
        if (dense_) {
            // Consecutive particles often share a row of cells (its rows are kept).
            const std::uint64_t key = keys_[i];
            if (key < unit_first || key >= unit_last) {
                const std::uint64_t zy = key / std::uint64_t(row_bins_);
                denseUnit(Index(zy), u);
                unit_first = zy * std::uint64_t(row_bins_);
                unit_last = unit_first + std::uint64_t(row_bins_);
            }
            candidates = 0;
            n_runs = denseRuns(u, X[p], Y[p], Z[p], runs, candidates);
        } else {
            const Voxel c = voxelOfSorted(p);
            if (!have_cell || !(c == cell)) {
                cell = c;
                have_cell = true;
                n_runs = gatherHashed(c, runs);
                candidates = 0;
                for (int k = 0; k < n_runs; ++k)
                    candidates += std::size_t(runs[k].end - runs[k].begin);
            }
        }
        const std::size_t need = pos + candidates + 4;  // the kernel may write 4 ids past the hits
        if (need > indices.size())
            indices.resize(std::max(need, std::min(indices.capacity(), indices.size() + 1024)));
        Index* const start = indices.data() + pos;
        pos += std::size_t(kernel(X[p], Y[p], Z[p], r2, X, Y, Z, ids, runs, n_runs, start) - start);
        offsets[i + 1] = Index(pos);
    }
    indices.resize(pos);
    last_per_particle_ = n_ > 0 ? double(pos) / double(n_) : 0;
}

void ParticleCellGrid::build(const Vec3Array& points, Real radius, NeighbourLists& out) {
    sort(points, radius);
    const RadiusKernel kernel = bestRadiusKernel();
    if (n_ < kParallelFrom) {
        resizeWithHeadroom(out.offsets, std::size_t(n_) + 1);
        listsInCallerOrder(radius, kernel, out);
        return;
    }
    const Index* ids = sorted_id_.data();
    // Small sets are all in cache: a parallel region would cost more than it saves.
    const int threads = n_ < kParallelFrom ? 1 : omp_get_max_threads();
    if (buffers_.size() < std::size_t(threads)) buffers_.resize(std::size_t(threads));
    resizeWithHeadroom(list_start_, std::size_t(n_) + 1);
    resizeWithHeadroom(out.offsets, std::size_t(n_) + 1);
    Index* offsets = out.offsets.data();
    // Expected list length: the last build's, or a typical SPH support (~50) at first.
    const double per_particle = last_per_particle_ > 0 ? last_per_particle_ * 1.05 + 2 : 50;

    // Pass 1, in parallel: thread t takes a contiguous share of the units (about n/T
    // particles) and writes the lists of its particles, in cell order, to its buffer.
    // A list's content depends only on the positions, so the result does not depend on
    // the number of threads; only where the lists wait before pass 2 does.
    std::vector<Index>& first_unit = first_unit_;
    first_unit.assign(std::size_t(threads) + 1, unitCount());
    first_unit[0] = 0;
    for (int t = 1; t < threads; ++t) {
        // The first unit starting at or after particle n t / T (unit starts are sorted).
        const Index target = Index(std::int64_t(n_) * t / threads);
        Index lo = first_unit[t - 1], hi = unitCount();
        while (lo < hi) {
            const Index mid = lo + (hi - lo) / 2;
            if (unitStart(mid) < target)
                lo = mid + 1;
            else
                hi = mid;
        }
        first_unit[t] = lo;
    }
    auto particle_of_unit = [&](Index u) { return u >= unitCount() ? n_ : unitStart(u); };
    auto pass1 = [&](int t) {
        ListBuffer& buf = buffers_[std::size_t(t)];
        buf.size = 0;
        const Index p_begin = particle_of_unit(first_unit[t]),
                    p_end = particle_of_unit(first_unit[t + 1]);
        buf.reserve(std::size_t(double(p_end - p_begin) * per_particle) + 64);
        listsOfUnits(first_unit[t], first_unit[t + 1], radius, kernel, buf, offsets);
    };
    // One thread: no parallel region at all (its start-up is not free even when empty).
    if (threads == 1) {
        pass1(0);
    } else {
#pragma omp parallel num_threads(threads)
        {
            // A loop, in case the team is smaller than asked: every share is done once.
            for (int t = omp_get_thread_num(); t < threads; t += omp_get_num_threads()) pass1(t);
        }
    }
    // Offsets in the caller's order, then pass 2 (in parallel): each list copied to its place.
    offsets[0] = 0;
    for (Index i = 0; i < n_; ++i) offsets[i + 1] += offsets[i];
    const std::size_t total = std::size_t(offsets[n_]);
    last_per_particle_ = n_ > 0 ? double(total) / double(n_) : 0;
    if (total > out.indices.capacity()) {
        out.indices.reserve(total + total / 16);
        adviseHugePages(out.indices.data(), out.indices.capacity() * sizeof(Index));
    }
    out.indices.resize(total);
    Index* indices = out.indices.data();
    auto pass2 = [&](int t) {
        const Index* src = buffers_[std::size_t(t)].data.get();
        const Index p_begin = particle_of_unit(first_unit[t]),
                    p_end = particle_of_unit(first_unit[t + 1]);
        for (Index p = p_begin; p < p_end; ++p) {
            const Index length = offsets[ids[p] + 1] - offsets[ids[p]];
            std::copy(src + list_start_[p], src + list_start_[p] + length,
                      indices + offsets[ids[p]]);
        }
    };
    if (threads == 1) {
        pass2(0);
    } else {
#pragma omp parallel num_threads(threads)
        {
            for (int t = omp_get_thread_num(); t < threads; t += omp_get_num_threads()) pass2(t);
        }
    }
}

void ParticleCellGrid::particlesNearBox(const AABB& box, Real radius,
                                        std::vector<Index>& out) const {
    if (n_ == 0 || box.empty()) return;
    const Real r2 = radius * radius;
    const Vec3 lo = box.min.array() - radius, hi = box.max.array() + radius;
    Voxel a = voxelOfPoint(lo.x(), lo.y(), lo.z()), b = voxelOfPoint(hi.x(), hi.y(), hi.z());
    auto test = [&](Index p) {
        Real d2 = 0;
        const Real c[3] = {sx_[p], sy_[p], sz_[p]};
        for (int k = 0; k < 3; ++k) {
            const Real d = std::max({box.min[k] - c[k], c[k] - box.max[k], Real(0)});
            d2 += d * d;
        }
        if (d2 <= r2) out.push_back(sorted_id_[p]);
    };
    if (dense_) {
        // Outside the grid on some axis: nothing there.
        if (lo.x() - origin_.x() > cell_ * Real(dims_[0]) || hi.x() < origin_.x()) return;
        if (lo.y() - origin_.y() > cell_ * Real(dims_[1]) || hi.y() < origin_.y()) return;
        if (lo.z() - origin_.z() > cell_ * Real(dims_[2]) || hi.z() < origin_.z()) return;
        // The x bins of [lo.x, hi.x], one more on each side against rounding in lo, hi.
        const VoxelIndex bx0 = std::max<VoxelIndex>(binOf(lo.x()) - 1, 0);
        const VoxelIndex bx1 = std::min<VoxelIndex>(binOf(hi.x()) + 1, row_bins_ - 1);
        for (VoxelIndex z = a.z; z <= b.z; ++z)
            for (VoxelIndex y = a.y; y <= b.y; ++y) {
                const VoxelIndex row = row_bins_ * (y + dims_[1] * z);
                for (Index p = cell_start_[row + bx0]; p < cell_start_[row + bx1 + 1]; ++p) test(p);
            }
        return;
    }
    for (VoxelIndex z = a.z; z <= b.z; ++z)
        for (VoxelIndex y = a.y; y <= b.y; ++y)
            for (VoxelIndex x = a.x; x <= b.x; ++x) {
                const Voxel v{x, y, z};
                const std::uint64_t k = bucketOf(v);
                // A bucket is shared by conflicting cells: take only this cell's points.
                for (Index p = cell_start_[k]; p < cell_start_[k + 1]; ++p)
                    if (voxelOfSorted(p) == v) test(p);
            }
}

}  // namespace tomato::spatial
