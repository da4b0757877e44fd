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
    if (!(radius > 0))
        throw InputError("uniform hash: radius must be > 0, got " + std::to_string(radius));
    const Index n = Index(points.size());
    const Real cell = cell_ > 0 ? cell_ : radius;
    const Real inv = 1 / cell;
    const std::uint64_t m = nextPrime(std::max<std::uint64_t>(std::uint64_t(n), 61));
    const PrimeModulus mod(m);
    keys_.resize(std::size_t(n));
    bucket_start_.assign(m + 1, 0);
    for (Index i = 0; i < n; ++i) {
        keys_[i] = std::uint32_t(hashVoxel(voxelOf(points[i], inv), mod));
        ++bucket_start_[keys_[i] + 1];
    }
    for (std::uint64_t k = 0; k < m; ++k) bucket_start_[k + 1] += bucket_start_[k];
    bucket_items_.resize(std::size_t(n));
    for (Index i = 0; i < n; ++i) bucket_items_[bucket_start_[keys_[i]]++] = i;
    for (std::uint64_t k = m; k > 0; --k) bucket_start_[k] = bucket_start_[k - 1];
    bucket_start_[0] = 0;
    if (visit_stamp_.size() != m) {
        visit_stamp_.assign(m, 0);
        visit_ = 0;
    }

    const Real r2 = radius * radius;
    const Real slack = searchSlack(radius, maxAbsCoordinate(points));
    out.offsets.resize(std::size_t(n) + 1);
    out.indices.clear();
    out.offsets[0] = 0;
    for (Index i = 0; i < n; ++i) {
        if (++visit_ == 0) {
            std::fill(visit_stamp_.begin(), visit_stamp_.end(), 0);
            visit_ = 1;
        }
        const Vec3& p = points[i];
        Voxel lo, hi;
        searchVoxels(p, slack, inv, lo, hi);
        for (VoxelIndex z = lo.z; z <= hi.z; ++z)
            for (VoxelIndex y = lo.y; y <= hi.y; ++y)
                for (VoxelIndex x = lo.x; x <= hi.x; ++x) {
                    const std::uint64_t k = hashVoxel({x, y, z}, mod);
                    if (visit_stamp_[k] == visit_) continue;  // bucket shared with a visited cell
                    visit_stamp_[k] = visit_;
                    for (Index s = bucket_start_[k]; s < bucket_start_[k + 1]; ++s) {
                        const Index j = bucket_items_[s];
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
        static_valid_ = false;
    }
}

void UniformHash::insertTriangles() {
    if (!(cell_ > 0)) throw InputError("uniform hash: the broad phase needs a cell size > 0");
    const Index n_triangles = triangles_.count();
    const std::uint64_t elements = std::uint64_t(n_triangles) + std::uint64_t(particle_count_hint_);
    if (elements > table_size_ || table_size_ == 0) {
        table_size_ = nextPrime(std::max<std::uint64_t>(elements, 61));
        modulus_ = PrimeModulus(table_size_);
        cells_.assign(table_size_, Cell{});
        static_valid_ = false;
    }
    // Headroom so that a count varying from step to step stops reallocating after warm-up.
    if (triangle_nodes_.capacity() < triangle_nodes_.size() + triangle_nodes_.size() / 8)
        triangle_nodes_.reserve(2 * triangle_nodes_.size());
    if (particle_nodes_.capacity() <
        std::size_t(particle_count_hint_) + std::size_t(particle_count_hint_) / 8)
        particle_nodes_.reserve(2 * std::size_t(particle_count_hint_));
    triangle_nodes_.clear();
    particle_nodes_.clear();
    const Index n_static = triangles_.staticCount();
    if (triangles_.version() != static_version_) static_valid_ = false;
    if (!static_valid_) {
        if (++static_epoch_ == 0) {
            for (Cell& cell : cells_) cell.static_stamp = 0;
            static_epoch_ = 1;
        }
        static_nodes_.clear();
        insertRange(0, n_static, true);
        static_valid_ = true;
        static_version_ = triangles_.version();
    }
    insertRange(n_static, n_triangles, false);
    if (seen_by_.size() < std::size_t(n_triangles)) seen_by_.resize(std::size_t(n_triangles), 0);
    inserted_ = true;
}

void UniformHash::insertRange(Index begin, Index end, bool is_static) {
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
                    if (is_static) {
                        if (cell.static_stamp != static_epoch_) {
                            cell.static_stamp = static_epoch_;
                            cell.static_head = -1;
                        }
                        static_nodes_.push_back({t, cell.static_head});
                        cell.static_head = Index(static_nodes_.size() - 1);
                        continue;
                    }
                    if (cell.triangle_stamp != stamp_) {
                        cell.triangle_stamp = stamp_;
                        cell.triangle_head = -1;
                    }
                    triangle_nodes_.push_back({t, cell.triangle_head});
                    cell.triangle_head = Index(triangle_nodes_.size() - 1);
                }
    }
}

void UniformHash::collect(const Vec3Array& x_start, const Vec3Array& x_end, bool insert,
                          const PathFilter& filter, std::vector<CandidatePair>& out) {
    if (x_start.size() != x_end.size())
        throw InputError("uniform hash: start and end positions differ in size");
    if (!inserted_) insertTriangles();
    const Index n = Index(x_start.size());
    const Real inv = 1 / cell_;
    const std::vector<AABB>& boxes = triangles_.boxes();
    for (Index i = 0; i < n; ++i) {
        if (++query_stamp_ == 0) {
            std::fill(seen_by_.begin(), seen_by_.end(), 0);
            query_stamp_ = 1;
        }
        const Vec3 lo = x_start[i].cwiseMin(x_end[i]), hi = x_start[i].cwiseMax(x_end[i]);
        traverseVoxels(x_start[i], x_end[i], cell_, [&](const Voxel& v) {
            const Cell& cell = cells_[hashVoxel(v, modulus_)];
            if (cell.triangle_stamp == stamp_)
                for (Index e = cell.triangle_head; e >= 0; e = triangle_nodes_[e].next) {
                    const Index tri = triangle_nodes_[e].item;
                    // The same order as the hierarchical hash: box test, then "already paired".
                    if (pathMeetsBox(lo, hi, boxes[tri]) && seen_by_[tri] != query_stamp_) {
                        seen_by_[tri] = query_stamp_;
                        if (!filter.isOwn(i, tri)) out.push_back({i, tri});
                    }
                }
            if (cell.static_stamp == static_epoch_)
                for (Index e = cell.static_head; e >= 0; e = static_nodes_[e].next) {
                    const Index tri = static_nodes_[e].item;
                    if (pathMeetsBox(lo, hi, boxes[tri]) && seen_by_[tri] != query_stamp_) {
                        seen_by_[tri] = query_stamp_;
                        if (!filter.isOwn(i, tri)) out.push_back({i, tri});
                    }
                }
        });
        if (insert) {
            Cell& cell = cells_[hashVoxel(voxelOf(x_end[i], inv), modulus_)];
            if (cell.particle_stamp != stamp_) {
                cell.particle_stamp = stamp_;
                cell.particle_head = -1;
            }
            particle_nodes_.push_back({i, cell.particle_head});
            cell.particle_head = Index(particle_nodes_.size() - 1);
        }
    }
    if (insert) particle_count_hint_ = std::max(particle_count_hint_, n);
}

void UniformHash::collectParticleCandidates(const Vec3Array& x_start, const Vec3Array& x_end,
                                            std::vector<CandidatePair>& out) {
    collect(x_start, x_end, true, PathFilter{}, out);
}

void UniformHash::collectVertexCandidates(const Vec3Array& x_start, const Vec3Array& x_end,
                                          std::vector<CandidatePair>& out) {
    collect(x_start, x_end, false, PathFilter{}, out);
}

void UniformHash::collectVertexCandidates(const Vec3Array& x_start, const Vec3Array& x_end,
                                          const std::vector<TriangleIndices>& mesh,
                                          Index first_triangle, std::vector<CandidatePair>& out) {
    collect(x_start, x_end, false, PathFilter{&mesh, first_triangle}, out);
}

std::size_t UniformHash::memoryBytes() const {
    return bytesOf(keys_) + bytesOf(visit_stamp_) + bytesOf(bucket_start_) +
           bytesOf(bucket_items_) + triangles_.memoryBytes() + bytesOf(cells_) + bytesOf(seen_by_) +
           bytesOf(triangle_nodes_) + bytesOf(static_nodes_) + bytesOf(particle_nodes_);
}

}  // namespace tomato::spatial
