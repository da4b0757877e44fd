#pragma once
// The boundary samples of a fluid's meshes sorted into cells of the SPH radius over
// their bounding box, so that each fluid particle finds the samples within the radius
// in its 27 cells. The fluid's neighbour search then runs over the fluid particles
// alone (the samples need no neighbour lists of their own after psi is known), and the
// sample neighbours are appended to each particle's list from here, from positions
// copied in cell order (a particle's 27 cells are 9 contiguous runs). Rebuilt every step
// (a counting sort, cheap against the search), so moved samples are always right.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/types.h"
#include "spatial/radius_kernel.h"

namespace tomato::fluid {

class SampleGrid {
  public:
    // False (and unusable) when the box holds too many cells for its samples, e.g. two
    // meshes far apart: the caller then searches fluid and samples together.
    bool build(const Vec3Array& xs, Real radius) {
        n_cells_ = 0;
        if (xs.empty() || !(radius > 0)) return false;
        lo_ = xs[0], hi_ = xs[0];
        for (const Vec3& x : xs) lo_ = lo_.cwiseMin(x), hi_ = hi_.cwiseMax(x);
        inv_ = 1 / radius, r2_ = radius * radius;
        std::int64_t cells = 1;
        for (int a = 0; a < 3; ++a) {
            dims_[a] = std::int64_t(std::floor((hi_[a] - lo_[a]) * inv_)) + 1;
            cells *= dims_[a];
            if (cells > 8 * std::int64_t(xs.size()) + 4096) return false;
        }
        n_cells_ = cells;
        start_.assign(std::size_t(cells) + 1, 0);
        cell_of_.resize(xs.size());
        for (std::size_t k = 0; k < xs.size(); ++k) {
            cell_of_[k] = cellIndex(xs[k]);
            ++start_[std::size_t(cell_of_[k]) + 1];
        }
        for (std::int64_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
        sorted_.resize(xs.size());
        fill_.assign(start_.begin(), start_.end() - 1);
        for (std::size_t k = 0; k < xs.size(); ++k) sorted_[fill_[cell_of_[k]]++] = Index(k);
        sx_.resize(xs.size()), sy_.resize(xs.size()), sz_.resize(xs.size());
        for (std::size_t k = 0; k < xs.size(); ++k) {
            const Vec3& x = xs[sorted_[k]];
            sx_[k] = x[0], sy_[k] = x[1], sz_[k] = x[2];
        }
        return true;
    }

    // At most this many samples are within the radius of x (those of its 27 cells).
    Index candidates(const Vec3& x) const {
        Index total = 0;
        forEachRun(x, [&](Index b, Index e) { total += e - b; });
        return total;
    }

    // Calls visit(j) for each sample j within the radius of x, in a fixed order.
    template <class Visit>
    void forEachNear(const Vec3& x, Visit&& visit) const {
        forEachRun(x, [&](Index b, Index e) {
            for (Index k = b; k < e; ++k) {
                const Real dx = sx_[k] - x[0], dy = sy_[k] - x[1], dz = sz_[k] - x[2];
                if (dx * dx + dy * dy + dz * dz <= r2_) visit(sorted_[k]);
            }
        });
    }

    // Writes the samples within the radius of x at dst, in forEachNear's order, with the
    // neighbour search's vector kernel (spatial/radius_kernel.h); returns the end. dst
    // has room for candidates(x) + 4 entries.
    Index* appendNear(const Vec3& x, Index* dst) const {
        spatial::IndexRange runs[9];
        int m = 0;
        forEachRun(x, [&](Index b, Index e) { runs[m++] = {b, e}; });
        if (m == 0) return dst;
        return kernel_(x[0], x[1], x[2], r2_, sx_.data(), sy_.data(), sz_.data(), sorted_.data(),
                       runs, m, dst);
    }

  private:
    // The samples of x's 27 cells as at most 9 runs of the sorted arrays (a row of three
    // cells along x is contiguous in cell order).
    template <class Run>
    void forEachRun(const Vec3& x, Run&& run) const {
        std::int64_t c[3];
        for (int a = 0; a < 3; ++a) {
            c[a] = std::int64_t(std::floor((x[a] - lo_[a]) * inv_));
            if (c[a] < -1 || c[a] > dims_[a]) return;  // more than a radius away
        }
        const std::int64_t x0 = std::max<std::int64_t>(c[0] - 1, 0);
        const std::int64_t x1 = std::min(c[0] + 1, dims_[0] - 1);
        if (x0 > x1) return;
        for (std::int64_t z = std::max<std::int64_t>(c[2] - 1, 0);
             z <= std::min(c[2] + 1, dims_[2] - 1); ++z)
            for (std::int64_t y = std::max<std::int64_t>(c[1] - 1, 0);
                 y <= std::min(c[1] + 1, dims_[1] - 1); ++y) {
                const std::int64_t row = dims_[0] * (y + dims_[1] * z);
                const Index b = start_[row + x0], e = start_[row + x1 + 1];
                if (b < e) run(b, e);
            }
    }

    std::int64_t cellIndex(const Vec3& x) const {
        std::int64_t c[3];
        for (int a = 0; a < 3; ++a)
            c[a] = std::clamp<std::int64_t>(std::int64_t(std::floor((x[a] - lo_[a]) * inv_)), 0,
                                            dims_[a] - 1);
        return c[0] + dims_[0] * (c[1] + dims_[1] * c[2]);
    }

    Vec3 lo_ = Vec3::Zero(), hi_ = Vec3::Zero();
    Real inv_ = 1, r2_ = 0;
    std::int64_t dims_[3] = {0, 0, 0};
    std::int64_t n_cells_ = 0;
    std::vector<Index> start_, sorted_, fill_;
    std::vector<std::int64_t> cell_of_;
    std::vector<Real> sx_, sy_, sz_;  // sample positions in cell order
    spatial::RadiusKernel kernel_ = spatial::bestRadiusKernel();
};

}  // namespace tomato::fluid
