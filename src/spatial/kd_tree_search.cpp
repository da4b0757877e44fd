#include "spatial/kd_tree_search.h"

#include <cmath>
#include <nanoflann.hpp>

#include "spatial/distance.h"

namespace tomato::spatial {

namespace {
struct PointCloud {
    const Vec3Array* points = nullptr;
    std::size_t kdtree_get_point_count() const { return points->size(); }
    Real kdtree_get_pt(std::size_t i, std::size_t dim) const {
        return (*points)[i][Eigen::Index(dim)];
    }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
        return false;
    }
};
using Tree3 = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<Real, PointCloud>,
                                                  PointCloud, 3, Index>;

// Appends straight into the lists, re-testing each hit with distance.h (nanoflann's own
// test is strict and rounds differently at exactly r).
struct ListResultSet {
    std::vector<Index>& out;
    const Vec3Array& points;
    Vec3 query;
    Real radius2, search_radius2;
    std::size_t found = 0;
    void init() {}
    std::size_t size() const { return found; }
    bool full() const { return true; }
    bool addPoint(Real, Index j) {
        if (withinRadius(query, points[j], radius2)) {
            out.push_back(j);
            ++found;
        }
        return true;
    }
    Real worstDist() const { return search_radius2; }
};
}  // namespace

struct KdTreeSearch::Tree {
    PointCloud cloud;
    std::unique_ptr<Tree3> index;
};

KdTreeSearch::KdTreeSearch() : tree_(std::make_unique<Tree>()) {}
KdTreeSearch::~KdTreeSearch() = default;

void KdTreeSearch::build(const Vec3Array& points, Real radius, NeighbourLists& out) {
    tree_->cloud.points = &points;
    tree_->index =
        std::make_unique<Tree3>(3, tree_->cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    tree_->index->buildIndex();
    const Index n = Index(points.size());
    const Real r2 = radius * radius;
    out.offsets.resize(std::size_t(n) + 1);
    out.indices.clear();
    out.offsets[0] = 0;
    nanoflann::SearchParams params(32, 0, false);
    for (Index i = 0; i < n; ++i) {
        ListResultSet set{out.indices, points, points[i], r2, r2 * (1 + 1e-9) + 1e-300};
        tree_->index->findNeighbors(set, points[i].data(), params);
        out.offsets[i + 1] = Index(out.indices.size());
    }
}

std::size_t KdTreeSearch::memoryBytes() const {
    if (!tree_->index) return 0;
    return tree_->index->usedMemory(*tree_->index) + tree_->index->vAcc.capacity() * sizeof(Index);
}

}  // namespace tomato::spatial
