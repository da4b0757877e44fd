#pragma once
// The same-run baseline of the symplectic Euler target (a peer's figure comes from a
// plain driver): the textbook loop on the benchmark sheet, spring forces (eq. 9.7) with
// projected damping (eq. 9.10) and gravity only; no instability check, no external
// buffer, pins as a zero inverse mass, one thread. Header-only so that `tomato bench
// cloth` (harness/bench_cloth.cpp) and bench/bench_cloth.cpp time exactly the same loop.
#include <vector>

#include "cloth/cloth_mesh.h"
#include "cloth/cloth_settings.h"
#include "cloth/springs.h"
#include "core/types.h"

namespace tomato::bench {

class PlainClothBaseline {
  public:
    // mesh: the sheet; pinned: vertices held fixed; dt: the step.
    PlainClothBaseline(const cloth::ClothMesh& mesh, const cloth::Material& mat,
                       const std::vector<Index>& pinned, Real dt, const Vec3& gravity)
        : masses_(cloth::lumpedMasses(mesh, mat.mass)),
          x_(mesh.rest),
          v_(x_.size(), Vec3::Zero()),
          f_(x_.size()),
          h_(dt),
          d_(mat.damping),
          g_(gravity) {
        for (const cloth::Spring& s : cloth::buildSprings(mesh, mat))
            springs_.push_back({s.i, s.j, s.stiffness, s.rest});
        inv_m_.resize(masses_.size());
        for (std::size_t i = 0; i < masses_.size(); ++i) inv_m_[i] = 1 / masses_[i];
        for (Index p : pinned) inv_m_[p] = 0;
    }

    void step() {
        // Raw local pointers, the spring range included: otherwise the stores through f
        // make the compiler reload the members' data and end pointers on every spring
        // (a loop over the members ran 0.81-0.93 ms instead of 0.56 ms at 128^2).
        const std::size_t n = x_.size();
        Vec3 *x = x_.data(), *v = v_.data(), *f = f_.data();
        const Real *m = masses_.data(), *inv_m = inv_m_.data();
        const Real h = h_, d = d_;
        const Vec3 g = g_;
        for (std::size_t i = 0; i < n; ++i) f[i] = m[i] * g;
        for (const S *s = springs_.data(), *end = s + springs_.size(); s != end; ++s) {
            const Vec3 r = x[s->j] - x[s->i];
            const Real l = r.norm();
            const Vec3 fs = ((s->k * (l - s->rest) + d * (v[s->j] - v[s->i]).dot(r) / l) / l) * r;
            f[s->i] += fs;
            f[s->j] -= fs;
        }
        for (std::size_t i = 0; i < n; ++i) {
            v[i] += h * inv_m[i] * f[i];
            x[i] += h * v[i];
        }
    }

    const Vec3Array& positions() const { return x_; }

  private:
    struct S {
        Index i, j;
        Real k, rest;
    };
    std::vector<S> springs_;
    std::vector<Real> masses_, inv_m_;
    Vec3Array x_, v_, f_;
    Real h_, d_;
    Vec3 g_;
};

}  // namespace tomato::bench
