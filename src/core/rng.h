#pragma once
// Deterministic random numbers for jitter, tests and benchmarks. A fixed seed makes
// runs repeatable (no hidden global state; determinism is tested).
#include <cstdint>
#include <random>

#include "core/types.h"

namespace tomato {

class Rng {
  public:
    explicit Rng(std::uint64_t seed = 0x7011a70ULL) : engine_(seed) {}
    Real uniform(Real lo = 0, Real hi = 1) {
        return std::uniform_real_distribution<Real>(lo, hi)(engine_);
    }
    Vec3 uniformVec(const Vec3& lo, const Vec3& hi) {
        return Vec3(uniform(lo.x(), hi.x()), uniform(lo.y(), hi.y()), uniform(lo.z(), hi.z()));
    }
    std::uint64_t next() { return engine_(); }
    std::mt19937_64& engine() { return engine_; }

  private:
    std::mt19937_64 engine_;
};

}  // namespace tomato
