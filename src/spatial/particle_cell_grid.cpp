#include "spatial/particle_cell_grid.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include <omp.h>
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
    std::size_t bytes = bytesOf(keys_) + bytesOf(cellStart_) + bytesOf(sx_) + bytesOf(sy_) + bytesOf(sz_) +
                        bytesOf(sortedId_);
    bytes += bytesOf(listStart_) + bytesOf(firstUnit_);
    for (const ListBuffer& b : buffers_) bytes += b.capacity * sizeof(Index);
    return bytes;
}

Voxel ParticleCellGrid::voxelOfPoint(Real x, Real y, Real z) const {
    Voxel v{voxelCoordinate(x - origin_.x(), inverseCell_), voxelCoordinate(y - origin_.y(), inverseCell_),
            voxelCoordinate(z - origin_.z(), inverseCell_)};
    if (dense_) {
        // The last cell is closed: rounding may put the box maximum one cell out.
        v.x = std::clamp<VoxelIndex>(v.x, 0, dims_[0] - 1);
        v.y = std::clamp<VoxelIndex>(v.y, 0, dims_[1] - 1);
        v.z = std::clamp<VoxelIndex>(v.z, 0, dims_[2] - 1);
    }
    return v;
}

Voxel ParticleCellGrid::voxelOfSorted(Index p) const { return voxelOfPoint(sx_[p], sy_[p], sz_[p]); }

std::uint64_t ParticleCellGrid::bucketOf(const Voxel& v) const {
    if (dense_) return std::uint64_t(v.x + dims_[0] * (v.y + dims_[1] * v.z));
    return hashVoxel(v, buckets_);
}

void ParticleCellGrid::sort(const Vec3Array& points, Real radius) {
    if (!(radius > 0) || !std::isfinite(radius))
        throw InputError("neighbour search: radius must be finite and > 0, got " + std::to_string(radius));
    n_ = Index(points.size());
    AABB box;
    Real maxAbs = 0;
    for (const Vec3& p : points) {
        if (!p.allFinite()) throw InputError("neighbour search: a particle position is not finite");
        box.expand(p);
        maxAbs = std::max(maxAbs, p.cwiseAbs().maxCoeff());
    }
    // A cell slightly larger than r, by more than the rounding of (x - origin) / cell,
    // so that two points within r never fall two cells apart.
    cell_ = radius * (1 + 1e-9) + 32 * DBL_EPSILON * (maxAbs + radius);
    inverseCell_ = 1 / cell_;
    origin_ = n_ > 0 ? box.min : Vec3::Zero();
    Real cells = 1;
    for (int a = 0; a < 3; ++a) {
        const Real extent = n_ > 0 ? box.max[a] - box.min[a] : 0;
        const Real d = std::floor(extent * inverseCell_) + 1;
        cells *= d;
        dims_[a] = d < kMaxVoxelCoordinate ? VoxelIndex(d) : VoxelIndex(kMaxVoxelCoordinate);
    }
    dense_ = cells <= Real(8) * n_ + 4096;
    buckets_ = dense_ ? std::uint64_t(cells) : nextPrime(2 * std::uint64_t(n_) + 1);

    resizeWithHeadroom(keys_, n_);
    resizeWithHeadroom(cellStart_, buckets_ + 1);
    std::fill(cellStart_.begin(), cellStart_.end(), 0);
    for (Index i = 0; i < n_; ++i) {
        const Vec3& p = points[i];
        const std::uint64_t k = bucketOf(voxelOfPoint(p.x(), p.y(), p.z()));
        keys_[i] = std::uint32_t(k);
        ++cellStart_[k + 1];
    }
    for (std::uint64_t k = 0; k < buckets_; ++k) cellStart_[k + 1] += cellStart_[k];
    resizeWithHeadroom(sx_, n_);
    resizeWithHeadroom(sy_, n_);
    resizeWithHeadroom(sz_, n_);
    resizeWithHeadroom(sortedId_, n_);
    // Counting sort: cellStart_[k] walks to the end of bucket k, then is shifted back.
    for (Index i = 0; i < n_; ++i) {
        const Index p = cellStart_[keys_[i]]++;
        sx_[p] = points[i].x();
        sy_[p] = points[i].y();
        sz_[p] = points[i].z();
        sortedId_[p] = i;
    }
    for (std::uint64_t k = buckets_; k > 0; --k) cellStart_[k] = cellStart_[k - 1];
    cellStart_[0] = 0;
}

int ParticleCellGrid::gatherHashed(const Voxel& c, Row* rows) const {
    // Several neighbour cells may share a bucket (a hash conflict): visit it once.
    std::uint64_t seen[27];
    int nSeen = 0, count = 0;
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const std::uint64_t k = hashVoxel({c.x + dx, c.y + dy, c.z + dz}, buckets_);
                if (std::find(seen, seen + nSeen, k) != seen + nSeen) continue;
                seen[nSeen++] = k;
                const Index b = cellStart_[k], e = cellStart_[k + 1];
                if (b < e) rows[count++] = {b, e, false, 0, 0, 0, 0};
            }
    return count;
}

int ParticleCellGrid::gatherDense(VoxelIndex x, VoxelIndex y, VoxelIndex z, Row* rows) const {
    // One row = the cells x-1, x, x+1 at one (y, z): contiguous in cell order.
    int nRows = 0;
    for (VoxelIndex rz = std::max<VoxelIndex>(z - 1, 0); rz <= std::min(z + 1, dims_[2] - 1); ++rz)
        for (VoxelIndex ry = std::max<VoxelIndex>(y - 1, 0); ry <= std::min(y + 1, dims_[1] - 1); ++ry) {
            const VoxelIndex row = dims_[0] * (ry + dims_[1] * rz);
            Row& r = rows[nRows];
            r.begin = cellStart_[row + std::max<VoxelIndex>(x - 1, 0)];
            r.end = cellStart_[row + std::min(x + 1, dims_[0] - 1) + 1];
            if (r.begin == r.end) continue;
            // A corner row (both y and z differ) may be out of reach of a given particle.
            r.prune = ry != y && rz != z;
            r.ylo = origin_.y() + Real(ry) * cell_;
            r.yhi = r.ylo + cell_;
            r.zlo = origin_.z() + Real(rz) * cell_;
            r.zhi = r.zlo + cell_;
            ++nRows;
        }
    return nRows;
}

Index ParticleCellGrid::unitCount() const {
    return dense_ ? Index(dims_[1] * dims_[2]) : Index(buckets_);
}

Index ParticleCellGrid::unitStart(Index u) const {
    return cellStart_[dense_ ? std::uint64_t(u) * std::uint64_t(dims_[0]) : std::uint64_t(u)];
}

template <class PerCell>
void ParticleCellGrid::forEachCell(Index unitBegin, Index unitEnd, PerCell&& perCell) const {
    // A unit is a row of cells along x (dense grid) or one bucket (hashed cells): either
    // way a contiguous run of sorted particles.
    Row rows[27];
    if (dense_) {
        for (Index zy = unitBegin; zy < unitEnd; ++zy) {
            const VoxelIndex y = zy % dims_[1], z = zy / dims_[1];
            for (VoxelIndex x = 0; x < dims_[0]; ++x) {
                const std::uint64_t k = std::uint64_t(x + dims_[0] * zy);
                const Index a = cellStart_[k], b = cellStart_[k + 1];
                if (a == b) continue;
                perCell(a, b, rows, gatherDense(x, y, z, rows));
            }
        }
    } else {
        for (Index k = unitBegin; k < unitEnd; ++k) {
            Index a = cellStart_[k];
            const Index bucketEnd = cellStart_[k + 1];
            while (a < bucketEnd) {
                // A run of particles of the same cell (a bucket may mix cells).
                const Voxel c = voxelOfSorted(a);
                Index b = a + 1;
                while (b < bucketEnd && voxelOfSorted(b) == c) ++b;
                perCell(a, b, rows, gatherHashed(c, rows));
                a = b;
            }
        }
    }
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

static inline bool rowOutOfReach(bool prune, Real ylo, Real yhi, Real zlo, Real zhi, Real py, Real pz, Real rs2) {
    if (!prune) return false;
    const Real dy = std::max({ylo - py, py - yhi, Real(0)});
    const Real dz = std::max({zlo - pz, pz - zhi, Real(0)});
    return dy * dy + dz * dz > rs2;
}

void ParticleCellGrid::build(const Vec3Array& points, Real radius, NeighbourLists& out) {
    sort(points, radius);
    const Real r2 = radius * radius;
    const Real rs2 = cell_ * cell_;
    const RadiusKernel kernel = bestRadiusKernel();
    const Real* X = sx_.data();
    const Real* Y = sy_.data();
    const Real* Z = sz_.data();
    const Index* ids = sortedId_.data();
    // Small sets are all in cache: a parallel region would cost more than it saves.
    const int threads = n_ < kParallelFrom ? 1 : omp_get_max_threads();
    if (buffers_.size() < std::size_t(threads)) buffers_.resize(std::size_t(threads));
    resizeWithHeadroom(listStart_, std::size_t(n_) + 1);
    resizeWithHeadroom(out.offsets, std::size_t(n_) + 1);
    Index* offsets = out.offsets.data();
    // Expected list length: the last build's, or a typical SPH support (~50) at first.
    const double perParticle = lastPerParticle_ > 0 ? lastPerParticle_ * 1.05 + 2 : 50;

    // Pass 1, in parallel: thread t takes a contiguous share of the units (about n/T
    // particles) and writes the lists of its particles, in cell order, to its buffer.
    // A list's content depends only on the positions, so the result does not depend on
    // the number of threads; only where the lists wait before pass 2 does.
    std::vector<Index>& firstUnit = firstUnit_;
    firstUnit.assign(std::size_t(threads) + 1, unitCount());
    firstUnit[0] = 0;
    for (int t = 1; t < threads; ++t) {
        // The first unit starting at or after particle n t / T (unit starts are sorted).
        const Index target = Index(std::int64_t(n_) * t / threads);
        Index lo = firstUnit[t - 1], hi = unitCount();
        while (lo < hi) {
            const Index mid = lo + (hi - lo) / 2;
            if (unitStart(mid) < target) lo = mid + 1; else hi = mid;
        }
        firstUnit[t] = lo;
    }
    auto particleOfUnit = [&](Index u) { return u >= unitCount() ? n_ : unitStart(u); };
#pragma omp parallel num_threads(threads) if (threads > 1)
    {
        // A loop, in case the team is smaller than asked: every share is done once.
        for (int t = omp_get_thread_num(); t < threads; t += omp_get_num_threads()) {
            ListBuffer& buf = buffers_[std::size_t(t)];
            buf.size = 0;
            const Index pBegin = particleOfUnit(firstUnit[t]), pEnd = particleOfUnit(firstUnit[t + 1]);
            buf.reserve(std::size_t(double(pEnd - pBegin) * perParticle) + 64);
            forEachCell(firstUnit[t], firstUnit[t + 1], [&](Index a, Index b, const Row* rows, int nRows) {
                std::size_t candidates = 4;
                for (int i = 0; i < nRows; ++i) candidates += std::size_t(rows[i].end - rows[i].begin);
                for (Index p = a; p < b; ++p) {
                    buf.reserve(buf.size + candidates);  // the kernel may write 4 ids past the hits
                    Index* const start = buf.data.get() + buf.size;
                    Index* dst = start;
                    const Real px = X[p], py = Y[p], pz = Z[p];
                    for (int i = 0; i < nRows; ++i) {
                        const Row& r = rows[i];
                        if (rowOutOfReach(r.prune, r.ylo, r.yhi, r.zlo, r.zhi, py, pz, rs2)) continue;
                        dst = kernel(px, py, pz, r2, X, Y, Z, ids, r.begin, r.end, dst);
                    }
                    listStart_[p] = Index(buf.size);
                    buf.size += std::size_t(dst - start);
                    offsets[ids[p] + 1] = Index(dst - start);
                }
            });
        }
    }
    // Offsets in the caller's order, then pass 2 (in parallel): each list copied to its place.
    offsets[0] = 0;
    for (Index i = 0; i < n_; ++i) offsets[i + 1] += offsets[i];
    const std::size_t total = std::size_t(offsets[n_]);
    lastPerParticle_ = n_ > 0 ? double(total) / double(n_) : 0;
    if (total > out.indices.capacity()) {
        out.indices.reserve(total + total / 16);
        adviseHugePages(out.indices.data(), out.indices.capacity() * sizeof(Index));
    }
    out.indices.resize(total);
    Index* indices = out.indices.data();
#pragma omp parallel num_threads(threads) if (threads > 1)
    {
        for (int t = omp_get_thread_num(); t < threads; t += omp_get_num_threads()) {
            const Index* src = buffers_[std::size_t(t)].data.get();
            const Index pBegin = particleOfUnit(firstUnit[t]), pEnd = particleOfUnit(firstUnit[t + 1]);
            for (Index p = pBegin; p < pEnd; ++p) {
                const Index length = offsets[ids[p] + 1] - offsets[ids[p]];
                std::copy(src + listStart_[p], src + listStart_[p] + length, indices + offsets[ids[p]]);
            }
        }
    }
}

void ParticleCellGrid::particlesNearBox(const AABB& box, Real radius, std::vector<Index>& out) const {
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
        if (d2 <= r2) out.push_back(sortedId_[p]);
    };
    if (dense_) {
        // Outside the grid on some axis: nothing there.
        if (lo.x() - origin_.x() > cell_ * Real(dims_[0]) || hi.x() < origin_.x()) return;
        if (lo.y() - origin_.y() > cell_ * Real(dims_[1]) || hi.y() < origin_.y()) return;
        if (lo.z() - origin_.z() > cell_ * Real(dims_[2]) || hi.z() < origin_.z()) return;
        for (VoxelIndex z = a.z; z <= b.z; ++z)
            for (VoxelIndex y = a.y; y <= b.y; ++y) {
                const VoxelIndex row = dims_[0] * (y + dims_[1] * z);
                for (Index p = cellStart_[row + a.x]; p < cellStart_[row + b.x + 1]; ++p) test(p);
            }
        return;
    }
    for (VoxelIndex z = a.z; z <= b.z; ++z)
        for (VoxelIndex y = a.y; y <= b.y; ++y)
            for (VoxelIndex x = a.x; x <= b.x; ++x) {
                const Voxel v{x, y, z};
                const std::uint64_t k = bucketOf(v);
                // A bucket is shared by conflicting cells: take only this cell's points.
                for (Index p = cellStart_[k]; p < cellStart_[k + 1]; ++p)
                    if (voxelOfSorted(p) == v) test(p);
            }
}

}  // namespace tomato::spatial
