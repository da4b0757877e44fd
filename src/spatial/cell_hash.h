#pragma once
// Voxel coordinates and the spatial hash function of thesis eq. 5.2 (after Teschner et
// al. 2003): h(p) = (alpha*floor(px/s) + beta*floor(py/s) + gamma*floor(pz/s)) mod m.
// floor() is a true floor, so negative coordinates land in their own voxels (a plain
// cast to integer would merge voxels -1 and 0). Arithmetic is done in unsigned 64 bits,
// where wrap-around is defined, so negative voxel indices hash without special cases.
#include <cmath>
#include <cstdint>

#include "core/error.h"
#include "core/types.h"
#include "spatial/prime.h"

namespace tomato::spatial {

using VoxelIndex = std::int64_t;

struct Voxel {
    VoxelIndex x = 0, y = 0, z = 0;
    bool operator==(const Voxel&) const = default;
};

// The large primes of eq. 5.2.
inline constexpr std::uint64_t kHashAlpha = 73856093ULL;
inline constexpr std::uint64_t kHashBeta = 19349663ULL;
inline constexpr std::uint64_t kHashGamma = 83492791ULL;

// Beyond 2^52 voxels a double no longer tells neighbouring voxels apart.
inline constexpr Real kMaxVoxelCoordinate = 4.0e15;

// floor(v / cell) as an integer; throws when the coordinate is too far out for the
// chosen cell size (a scene many orders of magnitude larger than its elements). The
// floor is a truncation corrected by one below zero: std::floor is a library call on
// baseline x86-64 (no SSE4.1 round instruction), and this runs for every voxel lookup.
inline VoxelIndex voxelCoordinate(Real v, Real inverse_cell) {
    const Real q = v * inverse_cell;
    if (!(std::abs(q) < kMaxVoxelCoordinate))
        throw InputError("spatial hash: coordinate " + std::to_string(v) +
                         " is not finite or too large for cell size " +
                         std::to_string(1 / inverse_cell));
    const VoxelIndex t = VoxelIndex(q);  // toward zero
    return t - VoxelIndex(Real(t) > q);
}

inline Voxel voxelOf(const Vec3& p, Real inverse_cell) {
    return {voxelCoordinate(p.x(), inverse_cell), voxelCoordinate(p.y(), inverse_cell),
            voxelCoordinate(p.z(), inverse_cell)};
}

// Eq. 5.2 without the final "mod m" (callers reduce, eq. 5.3 sums several of these).
inline std::uint64_t hashVoxelRaw(const Voxel& v) {
    return kHashAlpha * std::uint64_t(v.x) + kHashBeta * std::uint64_t(v.y) +
           kHashGamma * std::uint64_t(v.z);
}

inline std::uint64_t hashVoxel(const Voxel& v, std::uint64_t table_size) {
    return hashVoxelRaw(v) % table_size;
}
// The same, reduced by a precomputed reciprocal (no division): equal results.
inline std::uint64_t hashVoxel(const Voxel& v, const PrimeModulus& m) {
    return m.reduce(hashVoxelRaw(v));
}

// The parent voxel `levels` classes up: classes are powers of two, so a voxel of class
// c lies in exactly one voxel of class c + levels (thesis definition 5.1). An arithmetic
// right shift of a signed integer is a floor division by 2^levels (C++20).
inline Voxel parentVoxel(const Voxel& v, int levels) {
    return {v.x >> levels, v.y >> levels, v.z >> levels};
}

}  // namespace tomato::spatial
