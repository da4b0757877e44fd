#include "spatial/particle_cell_grid.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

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
    return bytesOf(keys_) + bytesOf(cellStart_) + bytesOf(sx_) + bytesOf(sy_) + bytesOf(sz_) + bytesOf(sortedId_) +
           bytesOf(sortedStart_) + bytesOf(scratch_);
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

int ParticleCellGrid::gatherHashed(const Voxel& c, Range* ranges) const {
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
                if (b < e) ranges[count++] = {b, e};
            }
    return count;
}

void ParticleCellGrid::reserveLists(std::size_t needed) {
    if (needed > scratch_.size()) {
        // Grows keeping the lists written so far; after the first step it is big enough.
        const std::size_t grown = std::max(needed, scratch_.size() + scratch_.size() / 2);
        scratch_.reserve(grown);
        scratch_.resize(grown);
    }
}

void ParticleCellGrid::build(const Vec3Array& points, Real radius, NeighbourLists& out) {
    sort(points, radius);
    const Real r2 = radius * radius;
    // Bound of the corner-row pruning: wider than r by more than rounding (see cell_).
    const Real rs2 = cell_ * cell_;
    const RadiusKernel kernel = bestRadiusKernel();
    resizeWithHeadroom(sortedStart_, n_ + 1);
    // First guess for the lists: 32 neighbours per particle (grows by half when short).
    if (scratch_.size() < std::size_t(n_) * 32) scratch_.resize(std::size_t(n_) * 32 + 64);
    std::size_t written = 0;
    const Real* X = sx_.data();
    const Real* Y = sy_.data();
    const Real* Z = sz_.data();
    const Index* ids = sortedId_.data();

    if (dense_) {
        // One row = the cells x-1, x, x+1 at one (y, z): contiguous in cell order.
        struct Row {
            Index left, rightEnd;     // the row's run in sorted order
            Real ylo, yhi, zlo, zhi;  // its extent across y and z
        };
        Row rows[9];
        for (VoxelIndex z = 0; z < dims_[2]; ++z)
            for (VoxelIndex y = 0; y < dims_[1]; ++y)
                for (VoxelIndex x = 0; x < dims_[0]; ++x) {
                    const std::uint64_t k = std::uint64_t(x + dims_[0] * (y + dims_[1] * z));
                    const Index a = cellStart_[k], b = cellStart_[k + 1];
                    if (a == b) continue;
                    int nRows = 0;
                    std::size_t total = 0;
                    for (VoxelIndex rz = std::max<VoxelIndex>(z - 1, 0); rz <= std::min(z + 1, dims_[2] - 1); ++rz)
                        for (VoxelIndex ry = std::max<VoxelIndex>(y - 1, 0); ry <= std::min(y + 1, dims_[1] - 1);
                             ++ry) {
                            const VoxelIndex row = dims_[0] * (ry + dims_[1] * rz);
                            Row& r = rows[nRows];
                            r.left = cellStart_[row + std::max<VoxelIndex>(x - 1, 0)];
                            r.rightEnd = cellStart_[row + std::min(x + 1, dims_[0] - 1) + 1];
                            if (r.left == r.rightEnd) continue;
                            r.ylo = origin_.y() + Real(ry) * cell_;
                            r.yhi = r.ylo + cell_;
                            r.zlo = origin_.z() + Real(rz) * cell_;
                            r.zhi = r.zlo + cell_;
                            total += std::size_t(r.rightEnd - r.left);
                            ++nRows;
                        }
                    reserveLists(written + std::size_t(b - a) * total + 4);
                    Index* const base = scratch_.data();
                    Index* dst = base + written;
                    for (Index p = a; p < b; ++p) {
                        sortedStart_[p] = Index(dst - base);
                        const Real px = X[p], py = Y[p], pz = Z[p];
                        for (int i = 0; i < nRows; ++i) {
                            Row& r = rows[i];
                            const Real dy = std::max({r.ylo - py, py - r.yhi, Real(0)});
                            const Real dz = std::max({r.zlo - pz, pz - r.zhi, Real(0)});
                            if (dy * dy + dz * dz > rs2) continue;  // a corner row out of reach
                            dst = kernel(px, py, pz, r2, X, Y, Z, ids, r.left, r.rightEnd, dst);
                        }
                    }
                    written = std::size_t(dst - base);
                }
    } else {
        Range ranges[27];
        for (std::uint64_t k = 0; k < buckets_; ++k) {
            Index a = cellStart_[k];
            const Index bucketEnd = cellStart_[k + 1];
            while (a < bucketEnd) {
                // A run of particles of the same cell (a bucket may mix cells).
                const Voxel c = voxelOfSorted(a);
                Index b = a + 1;
                while (b < bucketEnd && voxelOfSorted(b) == c) ++b;
                const int nRanges = gatherHashed(c, ranges);
                std::size_t total = 0;
                for (int r = 0; r < nRanges; ++r) total += std::size_t(ranges[r].end - ranges[r].begin);
                reserveLists(written + std::size_t(b - a) * total + 4);
                Index* const base = scratch_.data();
                Index* dst = base + written;
                for (Index p = a; p < b; ++p) {
                    sortedStart_[p] = Index(dst - base);
                    for (int r = 0; r < nRanges; ++r)
                        dst = kernel(X[p], Y[p], Z[p], r2, X, Y, Z, ids, ranges[r].begin, ranges[r].end, dst);
                }
                written = std::size_t(dst - base);
                a = b;
            }
        }
    }
    sortedStart_[n_] = Index(written);

    // Back to the caller's indexing: offsets by caller index, then each list copied.
    resizeWithHeadroom(out.offsets, std::size_t(n_) + 1);
    out.offsets[0] = 0;
    for (Index p = 0; p < n_; ++p) out.offsets[sortedId_[p] + 1] = sortedStart_[p + 1] - sortedStart_[p];
    for (Index i = 0; i < n_; ++i) out.offsets[i + 1] += out.offsets[i];
    if (written > out.indices.capacity()) out.indices.reserve(written + written / 16);
    out.indices.resize(written);
    for (Index p = 0; p < n_; ++p)
        std::copy(scratch_.begin() + sortedStart_[p], scratch_.begin() + sortedStart_[p + 1],
                  out.indices.begin() + out.offsets[sortedId_[p]]);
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
