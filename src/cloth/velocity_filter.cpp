#include "cloth/velocity_filter.h"
#include "cloth/parallel.h"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace tomato::cloth {

VelocityFilter::VelocityFilter(const ForceModel& forces, Real lambda) : forces_(forces), lambda_(lambda) {
    if (!(lambda > 0)) throw InputError("velocity filter lambda must be > 0, got " + std::to_string(lambda));
    const auto& springs = forces.springs();
    const Index n = forces.vertexCount();
    std::vector<Real> beta(springs.size()), norm(n, lambda);
    for (std::size_t s = 0; s < springs.size(); ++s) {
        beta[s] = lambda * std::exp(-lambda * std::abs(springs[s].rest));  // eq. 4.17
        norm[springs[s].i] += beta[s];
        norm[springs[s].j] += beta[s];
    }
    wi_.resize(springs.size()), wj_.resize(springs.size());
    const auto& m = forces.masses();
    for (std::size_t s = 0; s < springs.size(); ++s) {
        const Index i = springs[s].i, j = springs[s].j;
        Real c = 0.5 * beta[s] * std::min(m[i] / norm[i], m[j] / norm[j]);
        if (forces.isPinned(i) || forces.isPinned(j)) c = 0;
        wi_[s] = c / m[i];
        wj_[s] = c / m[j];
    }
    scratch_.resize(n);
}

void VelocityFilter::apply(Vec3Array& v) const {
    const auto& springs = forces_.springs();
    const Index n = forces_.vertexCount();
    const Index ns = static_cast<Index>(springs.size());
    Vec3Array& out = scratch_;
    // Same terms in the same order on both paths: bitwise equal for any thread count.
    if (omp_get_max_threads() == 1) {
        std::copy(v.begin(), v.end(), out.begin());
        for (Index s = 0; s < ns; ++s) {
            const Vec3 d = v[springs[s].j] - v[springs[s].i];
            out[springs[s].i] += wi_[s] * d;
            out[springs[s].j] -= wj_[s] * d;
        }
    } else {
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
        for (Index i = 0; i < n; ++i) {
            Vec3 vi = v[i];
            for (Index e = forces_.incidentBegin(i); e < forces_.incidentBegin(i + 1); ++e) {
                const Index code = forces_.incidentEntry(e), s = code >> 1;
                const Vec3 d = v[springs[s].j] - v[springs[s].i];
                if (code & 1)
                    vi -= wj_[s] * d;
                else
                    vi += wi_[s] * d;
            }
            out[i] = vi;
        }
    }
    v.swap(out);
}

}  // namespace tomato::cloth
