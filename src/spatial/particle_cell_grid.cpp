#include "spatial/particle_cell_grid.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include <omp.h>

#include "core/error.h"
#include "spatial/prime.h"
#include "spatial/radius_kernel.h"

namespace tomato::spatial {

namespace {
template <class T>
std::size_t bytesOf(const std::vector<T>& v) {
    return v.capacity() * sizeof(T);
}
// Grow with headroom so that lists that vary a little from step to step stop
// reallocating after the warm-up.
template <class T>
void resizeWithHeadroom(std::vector<T>& v, std::size_t n) {
    if (n > v.capacity()) v.reserve(n + n / 4 + 16);
    v.resize(n);
}
}  // namespace

std::size_t ParticleCellGrid::memoryBytes() const {
    std::size_t bytes = bytesOf(keys_) + bytesOf(cellStart_) + bytesOf(sx_) + bytesOf(sy_) + bytesOf(sz_) +
                        bytesOf(sortedId_);
    bytes += bytesOf(sortedStart_) + bytesOf(scratch_);
    for (const std::vector<Index>& b : buffers_) bytes += bytesOf(b);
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

template <class PerCell>
void ParticleCellGrid::forEachCell(PerCell&& perCell) const {
    // Work items are independent (each particle's list depends only on the positions),
    // so any schedule gives the same lists; dynamic balances clustered inputs.
    Row rows[27];
    if (dense_) {
        const VoxelIndex nzy = dims_[1] * dims_[2];
#pragma omp for schedule(dynamic, 4)
        for (VoxelIndex zy = 0; zy < nzy; ++zy) {
            const VoxelIndex y = zy % dims_[1], z = zy / dims_[1];
            for (VoxelIndex x = 0; x < dims_[0]; ++x) {
                const std::uint64_t k = std::uint64_t(x + dims_[0] * zy);
                const Index a = cellStart_[k], b = cellStart_[k + 1];
                if (a == b) continue;
                perCell(a, b, rows, gatherDense(x, y, z, rows));
            }
        }
    } else {
        const std::int64_t nb = std::int64_t(buckets_);
#pragma omp for schedule(dynamic, 64)
        for (std::int64_t k = 0; k < nb; ++k) {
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

// A corner row of the dense grid out of reach of (py, pz): skipped by both passes alike.
// Bound: the cell size, wider than r by more than rounding (see cell_).
static inline bool rowOutOfReach(bool prune, Real ylo, Real yhi, Real zlo, Real zhi, Real py, Real pz, Real rs2) {
    if (!prune) return false;
    const Real dy = std::max({ylo - py, py - yhi, Real(0)});
    const Real dz = std::max({zlo - pz, pz - zhi, Real(0)});
    return dy * dy + dz * dz > rs2;
}

void ParticleCellGrid::buildOnePass(Real r2, NeighbourLists& out) {
    // Small sets (everything in cache): one thread, one distance pass writing the lists
    // in cell order into scratch_, then one copy into the caller's order. Same lists as
    // the two-pass build: same kernel, same rows, same pruning.
    const Real rs2 = cell_ * cell_;
    const RadiusKernel kernel = bestRadiusKernel();
    const Real* X = sx_.data();
    const Real* Y = sy_.data();
    const Real* Z = sz_.data();
    const Index* ids = sortedId_.data();
    resizeWithHeadroom(sortedStart_, std::size_t(n_) + 1);
    std::size_t written = 0;
    forEachCell([&](Index a, Index b, const Row* rows, int nRows) {
        std::size_t candidates = 4;
        for (int i = 0; i < nRows; ++i) candidates += std::size_t(rows[i].end - rows[i].begin);
        const std::size_t needed = written + std::size_t(b - a) * candidates;
        if (scratch_.size() < needed) scratch_.resize(needed + needed / 2);  // keeps what is written
        Index* const base = scratch_.data();
        Index* dst = base + written;
        for (Index p = a; p < b; ++p) {
            sortedStart_[p] = Index(dst - base);
            const Real px = X[p], py = Y[p], pz = Z[p];
            for (int i = 0; i < nRows; ++i) {
                const Row& r = rows[i];
                if (rowOutOfReach(r.prune, r.ylo, r.yhi, r.zlo, r.zhi, py, pz, rs2)) continue;
                dst = kernel(px, py, pz, r2, X, Y, Z, ids, r.begin, r.end, dst);
            }
        }
        written = std::size_t(dst - base);
    });
    sortedStart_[n_] = Index(written);
    resizeWithHeadroom(out.offsets, std::size_t(n_) + 1);
    out.offsets[0] = 0;
    for (Index p = 0; p < n_; ++p) out.offsets[ids[p] + 1] = sortedStart_[p + 1] - sortedStart_[p];
    for (Index i = 0; i < n_; ++i) out.offsets[i + 1] += out.offsets[i];
    if (written > out.indices.capacity()) out.indices.reserve(written + written / 16);
    out.indices.resize(written);
    for (Index p = 0; p < n_; ++p)
        std::copy(scratch_.begin() + sortedStart_[p], scratch_.begin() + sortedStart_[p + 1],
                  out.indices.begin() + out.offsets[ids[p]]);
}

void ParticleCellGrid::build(const Vec3Array& points, Real radius, NeighbourLists& out) {
    sort(points, radius);
    const Real r2 = radius * radius;
    const Real rs2 = cell_ * cell_;
    const RadiusKernel kernel = bestRadiusKernel();
    const RadiusCounter counter = bestRadiusCounter();
    const Real* X = sx_.data();
    const Real* Y = sy_.data();
    const Real* Z = sz_.data();
    const Index* ids = sortedId_.data();
    resizeWithHeadroom(out.offsets, std::size_t(n_) + 1);
    Index* offsets = out.offsets.data();
    if (n_ < kOnePassBelow) {
        buildOnePass(r2, out);
        return;
    }
    const int threads = omp_get_max_threads();
    if (int(buffers_.size()) < threads) buffers_.resize(std::size_t(threads));

    // Count pass (in parallel): the length of every list, stored at its caller index.
    offsets[0] = 0;
#pragma omp parallel
    forEachCell([&](Index a, Index b, const Row* rows, int nRows) {
        for (Index p = a; p < b; ++p) {
            const Real px = X[p], py = Y[p], pz = Z[p];
            Index count = 0;
            for (int i = 0; i < nRows; ++i) {
                const Row& r = rows[i];
                if (rowOutOfReach(r.prune, r.ylo, r.yhi, r.zlo, r.zhi, py, pz, rs2)) continue;
                count += counter(px, py, pz, r2, X, Y, Z, r.begin, r.end);
            }
            offsets[ids[p] + 1] = count;
        }
    });
    for (Index i = 0; i < n_; ++i) offsets[i + 1] += offsets[i];
    const std::size_t total = std::size_t(offsets[n_]);
    if (total > out.indices.capacity()) out.indices.reserve(total + total / 16);
    out.indices.resize(total);
    Index* indices = out.indices.data();

    // Fill pass (in parallel): each list written to a per-thread buffer (the kernel may
    // write a few ids past the hits), then copied to its final place.
#pragma omp parallel
    {
        std::vector<Index>& buffer = buffers_[std::size_t(omp_get_thread_num())];
        forEachCell([&](Index a, Index b, const Row* rows, int nRows) {
            std::size_t candidates = 4;
            for (int i = 0; i < nRows; ++i) candidates += std::size_t(rows[i].end - rows[i].begin);
            if (buffer.size() < candidates) buffer.resize(candidates + candidates / 2);
            for (Index p = a; p < b; ++p) {
                const Real px = X[p], py = Y[p], pz = Z[p];
                Index* dst = buffer.data();
                for (int i = 0; i < nRows; ++i) {
                    const Row& r = rows[i];
                    if (rowOutOfReach(r.prune, r.ylo, r.yhi, r.zlo, r.zhi, py, pz, rs2)) continue;
                    dst = kernel(px, py, pz, r2, X, Y, Z, ids, r.begin, r.end, dst);
                }
                const Index begin = offsets[ids[p]];
                std::copy(buffer.data(), dst, indices + begin);
            }
        });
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
