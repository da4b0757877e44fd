#include "spatial/hierarchical_hash.h"

#include <algorithm>
#include <cmath>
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

// Eq. 5.1, dim(t) = ceil(ln(max(t)) / ln 2), computed exactly with frexp (no ln()).
int dimOf(Real largestEdge) {
    if (!(largestEdge > 0) || !std::isfinite(largestEdge))
        throw InputError("hierarchical hash: an element box has size " + std::to_string(largestEdge) +
                         " (must be finite and > 0; is epsilon > 0?)");
    int e = 0;
    const Real f = std::frexp(largestEdge, &e);  // largestEdge = f * 2^e, f in [0.5, 1)
    return f == Real(0.5) ? e - 1 : e;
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
        for (ClassTable& t : classes_) {
            std::fill(t.triangleStamp.begin(), t.triangleStamp.end(), 0);
            std::fill(t.childStamp.begin(), t.childStamp.end(), 0);
            std::fill(t.particleStamp.begin(), t.particleStamp.end(), 0);
        }
        stamp_ = 1;
    }
}

int HierarchicalHash::classOfBox(const AABB& box) const {
    return std::max(dimOf(box.size().maxCoeff()), particleExponent_);
}

int HierarchicalHash::findClass(int exponent) const {
    for (int c = int(classes_.size()) - 1; c >= 0; --c)
        if (classes_[c].exponent >= exponent) return c;
    return -1;
}

void HierarchicalHash::addClass(int exponent) {
    ClassTable t;
    t.exponent = exponent;
    t.inverseCell = std::ldexp(Real(1), -exponent);
    const std::uint64_t m = tableSize_;
    t.triangleStamp.assign(m, 0);
    t.childStamp.assign(m, 0);
    t.particleStamp.assign(m, 0);
    t.triangleHead.assign(m, -1);
    t.particleHead.assign(m, -1);
    auto at = std::find_if(classes_.begin(), classes_.end(), [&](const ClassTable& c) { return c.exponent < exponent; });
    classes_.insert(at, std::move(t));
}

void HierarchicalHash::resizeTables(std::uint64_t m) {
    tableSize_ = m;
    for (ClassTable& t : classes_) {
        t.triangleStamp.assign(m, 0);
        t.childStamp.assign(m, 0);
        t.particleStamp.assign(m, 0);
        t.triangleHead.assign(m, -1);
        t.particleHead.assign(m, -1);
    }
}

void HierarchicalHash::setUpClasses() {
    // Pre-processing of sec. 5.3.1: the distinct dims of the elements, C^p, a sentinel.
    classes_.clear();
    std::vector<int> exponents;
    if (settings_.particleRadius > 0) exponents.push_back(particleExponent_);
    for (const AABB& b : triangles_.boxes()) exponents.push_back(classOfBox(b));
    std::sort(exponents.begin(), exponents.end());
    exponents.erase(std::unique(exponents.begin(), exponents.end()), exponents.end());
    if (exponents.empty()) return;
    exponents.push_back(exponents.back() + 1);  // the sentinel
    for (int e : exponents) addClass(e);
}

void HierarchicalHash::insertTriangles() {
    const Index nTriangles = triangles_.count();
    const std::uint64_t elements = std::uint64_t(nTriangles) + std::uint64_t(particleCountHint_);
    if (elements > tableSize_ || tableSize_ == 0) resizeTables(nextPrime(std::max<std::uint64_t>(elements, 61)));
    if (settings_.particleRadius > 0) {
        const int pe = dimOf(settings_.particleRadius);
        if (classes_.empty() || classes_.back().exponent != pe) {
            particleExponent_ = pe;
            setUpClasses();
        }
    } else if (classes_.empty()) {
        // No particles: C^p is the smallest triangle class of the first step.
        particleExponent_ = std::numeric_limits<int>::max();
        for (const AABB& b : triangles_.boxes()) particleExponent_ = std::min(particleExponent_, dimOf(b.size().maxCoeff()));
        if (nTriangles == 0) particleExponent_ = 0;
        setUpClasses();
    }
    if (!classes_.empty()) particleExponent_ = classes_.back().exponent;
    if (classes_.empty()) {
        inserted_ = true;
        return;
    }

    // Classify every triangle first: a class added now changes every key (eq. 5.3).
    triangleClass_.resize(std::size_t(nTriangles));
    for (Index t = 0; t < nTriangles; ++t) {
        const int d = classOfBox(triangles_.boxes()[t]);
        triangleClass_[t] = d;
        if (d > classes_.front().exponent) {
            // Outgrew the sentinel (sec. 5.3.1): a new largest class and a new sentinel.
            addClass(d);
            addClass(d + 1);
            addedAtRunTime_ += 1;
        }
    }
    // Headroom so that a count varying from step to step stops reallocating after warm-up.
    if (triangleNodes_.capacity() < triangleNodes_.size() + triangleNodes_.size() / 8)
        triangleNodes_.reserve(2 * triangleNodes_.size());
    triangleNodes_.clear();
    const std::uint64_t m = tableSize_;
    for (Index t = 0; t < nTriangles; ++t) {
        const int c = findClass(triangleClass_[t]);
        const ClassTable& table = classes_[c];
        const AABB& box = triangles_.boxes()[t];
        const Voxel lo = voxelOf(box.min, table.inverseCell), hi = voxelOf(box.max, table.inverseCell);
        for (VoxelIndex z = lo.z; z <= hi.z; ++z)
            for (VoxelIndex y = lo.y; y <= hi.y; ++y)
                for (VoxelIndex x = lo.x; x <= hi.x; ++x) {
                    const Voxel v{x, y, z};
                    // Eq. 5.3, descending from the largest class: each ancestor's key
                    // shifts the next, and each ancestor learns it has a child.
                    std::uint64_t key = 0;
                    for (int i = 0; i <= c; ++i) {
                        key = (key + hashVoxel(parentVoxel(v, classes_[i].exponent - table.exponent), m)) % m;
                        if (i < c) classes_[i].childStamp[key] = stamp_;
                    }
                    ClassTable& target = classes_[c];
                    if (target.triangleStamp[key] != stamp_) {
                        target.triangleStamp[key] = stamp_;
                        target.triangleHead[key] = -1;
                    }
                    triangleNodes_.push_back({t, target.triangleHead[key]});
                    target.triangleHead[key] = Index(triangleNodes_.size() - 1);
                }
    }
    if (seenBy_.size() < std::size_t(nTriangles)) seenBy_.resize(std::size_t(nTriangles), 0);
    if (particleNodes_.capacity() < std::size_t(particleCountHint_) + std::size_t(particleCountHint_) / 8)
        particleNodes_.reserve(2 * std::size_t(particleCountHint_));
    particleNodes_.clear();
    inserted_ = true;
}

std::uint64_t HierarchicalHash::keyOf(const Voxel& v, int c) const {
    const std::uint64_t m = tableSize_;
    std::uint64_t key = 0;
    for (int i = 0; i <= c; ++i)
        key = (key + hashVoxel(parentVoxel(v, classes_[i].exponent - classes_[c].exponent), m)) % m;
    return key;
}

void HierarchicalHash::collect(const Vec3Array& xStart, const Vec3Array& xEnd, bool insert,
                               std::vector<CandidatePair>& out) {
    if (xStart.size() != xEnd.size())
        throw InputError("hierarchical hash: start and end positions differ in size (" +
                         std::to_string(xStart.size()) + " vs " + std::to_string(xEnd.size()) + ")");
    if (!inserted_) insertTriangles();
    if (classes_.empty()) return;
    const int p = int(classes_.size()) - 1;  // C^p, the smallest class
    const Real cell = std::ldexp(Real(1), classes_[p].exponent);
    const std::uint64_t m = tableSize_;
    const Index n = Index(xStart.size());
    for (Index i = 0; i < n; ++i) {
        if (++queryStamp_ == 0) {
            std::fill(seenBy_.begin(), seenBy_.end(), 0);
            queryStamp_ = 1;
        }
        traverseVoxels(xStart[i], xEnd[i], cell, [&](const Voxel& v) {
            // Classes from the largest to C^p (fig. 5.4); a cell whose child flag is off
            // has no triangle below it, so the smaller classes are skipped.
            std::uint64_t key = 0;
            for (int c = 0; c <= p; ++c) {
                const ClassTable& t = classes_[c];
                key = (key + hashVoxel(parentVoxel(v, t.exponent - classes_[p].exponent), m)) % m;
                if (t.triangleStamp[key] == stamp_)
                    for (Index k = t.triangleHead[key]; k >= 0; k = triangleNodes_[k].next) {
                        const Index tri = triangleNodes_[k].item;
                        if (seenBy_[tri] != queryStamp_) {
                            seenBy_[tri] = queryStamp_;
                            out.push_back({i, tri});
                        }
                    }
                if (c < p && t.childStamp[key] != stamp_) break;
            }
        });
        if (insert) {
            ClassTable& t = classes_[p];
            const std::uint64_t key = keyOf(voxelOf(xEnd[i], t.inverseCell), p);
            if (t.particleStamp[key] != stamp_) {
                t.particleStamp[key] = stamp_;
                t.particleHead[key] = -1;
            }
            particleNodes_.push_back({i, t.particleHead[key]});
            t.particleHead[key] = Index(particleNodes_.size() - 1);
        }
    }
    if (insert) particleCountHint_ = std::max(particleCountHint_, n);
}

void HierarchicalHash::collectParticleCandidates(const Vec3Array& xStart, const Vec3Array& xEnd,
                                                 std::vector<CandidatePair>& out) {
    collect(xStart, xEnd, true, out);
}

void HierarchicalHash::collectVertexCandidates(const Vec3Array& xStart, const Vec3Array& xEnd,
                                               std::vector<CandidatePair>& out) {
    collect(xStart, xEnd, false, out);
}

std::vector<int> HierarchicalHash::classExponents() const {
    std::vector<int> e;
    for (const ClassTable& t : classes_) e.push_back(t.exponent);
    return e;
}

std::size_t HierarchicalHash::memoryBytes() const {
    std::size_t bytes = triangles_.memoryBytes() + bytesOf(triangleClass_) + bytesOf(triangleNodes_) +
                        bytesOf(particleNodes_) + bytesOf(seenBy_) + grid_.memoryBytes();
    for (const ClassTable& t : classes_)
        bytes += bytesOf(t.triangleStamp) + bytesOf(t.childStamp) + bytesOf(t.particleStamp) +
                 bytesOf(t.triangleHead) + bytesOf(t.particleHead);
    return bytes;
}

}  // namespace tomato::spatial
