#include "spatial/uniform_hash.h"

#include <algorithm>

#include "core/error.h"
#include "spatial/distance.h"
#include "spatial/prime.h"
#include "spatial/search_range.h"
#include "spatial/voxel_traversal.h"

namespace tomato::spatial {

namespace {
template <class T>
std::size_t bytesOf(const std::vector<T>& v) {
    return v.capacity() * sizeof(T);
}
}  // namespace

void UniformHash::build(const Vec3Array& points, Real radius, NeighbourLists& out) {
    if (!(radius > 0)) throw InputError("uniform hash: radius must be > 0, got " + std::to_string(radius));
    const Index n = Index(points.size());
    const Real cell = cell_ > 0 ? cell_ : radius;
    const Real inv = 1 / cell;
    const std::uint64_t m = nextPrime(std::max<std::uint64_t>(std::uint64_t(n), 61));
    const PrimeModulus mod(m);
    keys_.resize(std::size_t(n));
    bucketStart_.assign(m + 1, 0);
    for (Index i = 0; i < n; ++i) {
        keys_[i] = std::uint32_t(hashVoxel(voxelOf(points[i], inv), mod));
        ++bucketStart_[keys_[i] + 1];
    }
    for (std::uint64_t k = 0; k < m; ++k) bucketStart_[k + 1] += bucketStart_[k];
    bucketItems_.resize(std::size_t(n));
    for (Index i = 0; i < n; ++i) bucketItems_[bucketStart_[keys_[i]]++] = i;
    for (std::uint64_t k = m; k > 0; --k) bucketStart_[k] = bucketStart_[k - 1];
    bucketStart_[0] = 0;
    if (visitStamp_.size() != m) {
        visitStamp_.assign(m, 0);
        visit_ = 0;
    }

    const Real r2 = radius * radius;
    const Real slack = searchSlack(radius, maxAbsCoordinate(points));
    out.offsets.resize(std::size_t(n) + 1);
    out.indices.clear();
    out.offsets[0] = 0;
    for (Index i = 0; i < n; ++i) {
        if (++visit_ == 0) {
            std::fill(visitStamp_.begin(), visitStamp_.end(), 0);
            visit_ = 1;
        }
        const Vec3& p = points[i];
        Voxel lo, hi;
        searchVoxels(p, slack, inv, lo, hi);
        for (VoxelIndex z = lo.z; z <= hi.z; ++z)
            for (VoxelIndex y = lo.y; y <= hi.y; ++y)
                for (VoxelIndex x = lo.x; x <= hi.x; ++x) {
                    const std::uint64_t k = hashVoxel({x, y, z}, mod);
                    if (visitStamp_[k] == visit_) continue;  // bucket shared with a visited cell
                    visitStamp_[k] = visit_;
                    for (Index s = bucketStart_[k]; s < bucketStart_[k + 1]; ++s) {
                        const Index j = bucketItems_[s];
                        if (withinRadius(p, points[j], r2)) out.indices.push_back(j);
                    }
                }
        out.offsets[i + 1] = Index(out.indices.size());
    }
}

void UniformHash::beginStep() {
    triangles_.clear();
    inserted_ = false;
    if (++stamp_ == 0) {
        std::fill(cells_.begin(), cells_.end(), Cell{});
        stamp_ = 1;
        staticValid_ = false;
    }
}

void UniformHash::insertTriangles() {
    if (!(cell_ > 0)) throw InputError("uniform hash: the broad phase needs a cell size > 0");
    const Index nTriangles = triangles_.count();
    const std::uint64_t elements = std::uint64_t(nTriangles) + std::uint64_t(particleCountHint_);
    if (elements > tableSize_ || tableSize_ == 0) {
        tableSize_ = nextPrime(std::max<std::uint64_t>(elements, 61));
        modulus_ = PrimeModulus(tableSize_);
        cells_.assign(tableSize_, Cell{});
        staticValid_ = false;
    }
    // Headroom so that a count varying from step to step stops reallocating after warm-up.
    if (triangleNodes_.capacity() < triangleNodes_.size() + triangleNodes_.size() / 8)
        triangleNodes_.reserve(2 * triangleNodes_.size());
    if (particleNodes_.capacity() < std::size_t(particleCountHint_) + std::size_t(particleCountHint_) / 8)
        particleNodes_.reserve(2 * std::size_t(particleCountHint_));
    triangleNodes_.clear();
    particleNodes_.clear();
    const Index nStatic = triangles_.staticCount();
    if (triangles_.version() != staticVersion_) staticValid_ = false;
    if (!staticValid_) {
        if (++staticEpoch_ == 0) {
            for (Cell& cell : cells_) cell.staticStamp = 0;
            staticEpoch_ = 1;
        }
        staticNodes_.clear();
        insertRange(0, nStatic, true);
        staticValid_ = true;
        staticVersion_ = triangles_.version();
    }
    insertRange(nStatic, nTriangles, false);
    if (seenBy_.size() < std::size_t(nTriangles)) seenBy_.resize(std::size_t(nTriangles), 0);
    inserted_ = true;
}

void UniformHash::insertRange(Index begin, Index end, bool isStatic) {
    // Triangles [begin, end) into every cell of their box: the per-step lists, or the
    // static lists kept across steps.
    const Real inv = 1 / cell_;
    for (Index t = begin; t < end; ++t) {
        const AABB& box = triangles_.boxes()[t];
        const Voxel lo = voxelOf(box.min, inv), hi = voxelOf(box.max, inv);
        for (VoxelIndex z = lo.z; z <= hi.z; ++z)
            for (VoxelIndex y = lo.y; y <= hi.y; ++y)
                for (VoxelIndex x = lo.x; x <= hi.x; ++x) {
                    Cell& cell = cells_[hashVoxel({x, y, z}, modulus_)];
                    if (isStatic) {
                        if (cell.staticStamp != staticEpoch_) {
                            cell.staticStamp = staticEpoch_;
                            cell.staticHead = -1;
                        }
                        staticNodes_.push_back({t, cell.staticHead});
                        cell.staticHead = Index(staticNodes_.size() - 1);
                        continue;
                    }
                    if (cell.triangleStamp != stamp_) {
                        cell.triangleStamp = stamp_;
                        cell.triangleHead = -1;
                    }
                    triangleNodes_.push_back({t, cell.triangleHead});
                    cell.triangleHead = Index(triangleNodes_.size() - 1);
                }
    }
}

void UniformHash::collect(const Vec3Array& xStart, const Vec3Array& xEnd, bool insert, const PathFilter& filter,
                          std::vector<CandidatePair>& out) {
    if (xStart.size() != xEnd.size()) throw InputError("uniform hash: start and end positions differ in size");
    if (!inserted_) insertTriangles();
    const Index n = Index(xStart.size());
    const Real inv = 1 / cell_;
    const std::vector<AABB>& boxes = triangles_.boxes();
    for (Index i = 0; i < n; ++i) {
        if (++queryStamp_ == 0) {
            std::fill(seenBy_.begin(), seenBy_.end(), 0);
            queryStamp_ = 1;
        }
        const Vec3 lo = xStart[i].cwiseMin(xEnd[i]), hi = xStart[i].cwiseMax(xEnd[i]);
        traverseVoxels(xStart[i], xEnd[i], cell_, [&](const Voxel& v) {
            const Cell& cell = cells_[hashVoxel(v, modulus_)];
            if (cell.triangleStamp == stamp_)
                for (Index e = cell.triangleHead; e >= 0; e = triangleNodes_[e].next) {
                    const Index tri = triangleNodes_[e].item;
                    // The same order as the hierarchical hash: box test, then "already paired".
                    if (pathMeetsBox(lo, hi, boxes[tri]) && seenBy_[tri] != queryStamp_) {
                        seenBy_[tri] = queryStamp_;
                        if (!filter.isOwn(i, tri)) out.push_back({i, tri});
                    }
                }
            if (cell.staticStamp == staticEpoch_)
                for (Index e = cell.staticHead; e >= 0; e = staticNodes_[e].next) {
                    const Index tri = staticNodes_[e].item;
                    if (pathMeetsBox(lo, hi, boxes[tri]) && seenBy_[tri] != queryStamp_) {
                        seenBy_[tri] = queryStamp_;
                        if (!filter.isOwn(i, tri)) out.push_back({i, tri});
                    }
                }
        });
        if (insert) {
            Cell& cell = cells_[hashVoxel(voxelOf(xEnd[i], inv), modulus_)];
            if (cell.particleStamp != stamp_) {
                cell.particleStamp = stamp_;
                cell.particleHead = -1;
            }
            particleNodes_.push_back({i, cell.particleHead});
            cell.particleHead = Index(particleNodes_.size() - 1);
        }
    }
    if (insert) particleCountHint_ = std::max(particleCountHint_, n);
}

void UniformHash::collectParticleCandidates(const Vec3Array& xStart, const Vec3Array& xEnd,
                                            std::vector<CandidatePair>& out) {
    collect(xStart, xEnd, true, PathFilter{}, out);
}

void UniformHash::collectVertexCandidates(const Vec3Array& xStart, const Vec3Array& xEnd,
                                          std::vector<CandidatePair>& out) {
    collect(xStart, xEnd, false, PathFilter{}, out);
}

void UniformHash::collectVertexCandidates(const Vec3Array& xStart, const Vec3Array& xEnd,
                                          const std::vector<TriangleIndices>& mesh, Index firstTriangle,
                                          std::vector<CandidatePair>& out) {
    collect(xStart, xEnd, false, PathFilter{&mesh, firstTriangle}, out);
}

std::size_t UniformHash::memoryBytes() const {
    return bytesOf(keys_) + bytesOf(visitStamp_) + bytesOf(bucketStart_) + bytesOf(bucketItems_) +
           triangles_.memoryBytes() + bytesOf(cells_) + bytesOf(seenBy_) + bytesOf(triangleNodes_) +
           bytesOf(staticNodes_) + bytesOf(particleNodes_);
}

}  // namespace tomato::spatial
