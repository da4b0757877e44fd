#include "surface/sample_grid.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace tomato::surface {

namespace {

constexpr std::int64_t kBias = std::int64_t(1) << 20;  // block coordinates in 21 bits
constexpr std::uint64_t kEmpty = ~std::uint64_t(0);

std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
    const std::int64_t q = a / b;
    return q - ((a % b != 0) && ((a < 0) != (b < 0)));
}

std::uint64_t packKey(std::int64_t x, std::int64_t y, std::int64_t z) {
    return (std::uint64_t(z + kBias) << 42) | (std::uint64_t(y + kBias) << 21) |
           std::uint64_t(x + kBias);
}

spatial::Voxel unpackKey(std::uint64_t k) {
    const std::uint64_t m = (std::uint64_t(1) << 21) - 1;
    return {std::int64_t(k & m) - kBias, std::int64_t((k >> 21) & m) - kBias,
            std::int64_t((k >> 42) & m) - kBias};
}

// Fibonacci hashing: the top bits of the product, which every bit of the key reaches.
std::uint64_t slotHash(std::uint64_t k, int shift) { return (k * 0x9E3779B97F4A7C15ULL) >> shift; }

void checkRange(std::int64_t v) {
    if (v <= -kBias || v >= kBias - 1)
        throw InputError(
            "surface: the liquid spans too many blocks for the surface resolution; use a "
            "coarser `resolution`");
}

// Adds offsets lo..hi along one axis (0: x, 1: y, 2: z) to every key, then sorts and
// removes duplicates.
void dilate(std::vector<std::uint64_t>& keys, int axis, int lo, int hi) {
    std::vector<std::uint64_t> out;
    out.reserve(keys.size() * std::size_t(hi - lo + 1));
    const int shift = 21 * axis;
    for (std::uint64_t k : keys)
        for (int o = lo; o <= hi; ++o)
            out.push_back(std::uint64_t(std::int64_t(k) + (std::int64_t(o) << shift)));
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    keys.swap(out);
}

Real blockVoxel(Real voxel) {
    if (!(voxel > 0) || !std::isfinite(voxel))
        throw InputError("surface: resolution must be finite and > 0");
    return voxel;
}

}  // namespace

void SampleGrid::build(const Vec3Array& points, Real reach, Real voxel, int block_samples,
                       Real outside) {
    blockVoxel(voxel);
    const Real inv = 1 / voxel;
    std::vector<std::uint64_t> keys(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        std::int64_t c[3];
        for (int a = 0; a < 3; ++a) {
            c[a] = floorDiv(spatial::voxelCoordinate(points[i][a], inv), block_samples);
            checkRange(c[a]);
        }
        keys[i] = packKey(c[0], c[1], c[2]);
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    // Samples within `reach` of a point are at most ceil((reach / voxel + 1) / B) blocks
    // away; one more block below owns the cubes reaching up into them.
    const int d = int(std::ceil((reach * inv + 1) / block_samples));
    for (int a = 0; a < 3; ++a) dilate(keys, a, -d - 1, d);
    finish(keys, voxel, block_samples, outside);
}

void SampleGrid::buildDense(const Vec3& lo, const Vec3& hi, Real reach, Real voxel,
                            int block_samples, Real outside) {
    blockVoxel(voxel);
    const Real inv = 1 / voxel;
    std::int64_t a[3], b[3];
    for (int k = 0; k < 3; ++k) {
        a[k] = floorDiv(spatial::voxelCoordinate(lo[k] - reach, inv), block_samples) - 1;
        b[k] = floorDiv(spatial::voxelCoordinate(hi[k] + reach, inv), block_samples) + 1;
        checkRange(a[k]);
        checkRange(b[k]);
    }
    std::vector<std::uint64_t> keys;
    for (std::int64_t z = a[2]; z <= b[2]; ++z)
        for (std::int64_t y = a[1]; y <= b[1]; ++y)
            for (std::int64_t x = a[0]; x <= b[0]; ++x) keys.push_back(packKey(x, y, z));
    finish(keys, voxel, block_samples, outside);
}

void SampleGrid::finish(std::vector<std::uint64_t>& keys, Real voxel, int block_samples,
                        Real outside) {
    voxel_ = voxel;
    outside_ = outside;
    b_ = block_samples;
    b3_ = b_ * b_ * b_;
    const std::size_t n = keys.size();
    coords_.resize(n);
    for (std::size_t i = 0; i < n; ++i) coords_[i] = unpackKey(keys[i]);
    std::size_t size = 16;
    slot_shift_ = 60;
    while (size < 2 * n) size *= 2, --slot_shift_;
    slots_.assign(size, kEmpty);
    slot_block_.assign(size, -1);
    for (std::size_t i = 0; i < n; ++i) {
        std::size_t s = slotHash(keys[i], slot_shift_);
        while (slots_[s] != kEmpty) s = (s + 1) & (size - 1);
        slots_[s] = keys[i];
        slot_block_[s] = Index(i);
    }
    neighbours_.resize(n * 27);
#pragma omp parallel for schedule(static)
    for (Index b = 0; b < Index(n); ++b) {
        const spatial::Voxel& c = coords_[std::size_t(b)];
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    neighbours_[std::size_t(b) * 27 +
                                std::size_t((dx + 1) + 3 * (dy + 1) + 9 * (dz + 1))] =
                        find(packKey(c.x + dx, c.y + dy, c.z + dz));
    }
    evaluated.assign(n, 0);
    value.assign(n * std::size_t(b3_), outside);
    raw.clear();
    nearest.assign(n * std::size_t(b3_), -1);
    has_moved_.assign(n, 0);
    moved_.clear();
}

Index SampleGrid::find(std::uint64_t key) const {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t s = slotHash(key, slot_shift_);; s = (s + 1) & mask) {
        if (slots_[s] == key) return slot_block_[s];
        if (slots_[s] == kEmpty) return -1;
    }
}

Index SampleGrid::findBlock(const spatial::Voxel& c) const {
    if (slots_.empty()) return -1;
    for (std::int64_t v : {c.x, c.y, c.z})
        if (v <= -kBias || v >= kBias - 1) return -1;
    return find(packKey(c.x, c.y, c.z));
}

Vec3 SampleGrid::position(Index b, int lx, int ly, int lz) const {
    if (has_moved_[std::size_t(b)]) {
        const auto it = moved_.find(flat(b, local(lx, ly, lz)));
        if (it != moved_.end()) return it->second;
    }
    return latticePosition(sampleCoord(b, lx, ly, lz));
}

void SampleGrid::gatherHalo(Index b, const std::vector<Real>& field, Real* out) const {
    const int side = b_ + 3;
    // Along each axis the halo -1 .. B+1 is three runs: -1 (the block below), 0 .. B-1
    // (this block), B .. B+1 (the block above, B >= 2).
    const int run_lo[3] = {-1, 0, b_}, run_hi[3] = {-1, b_ - 1, b_ + 1};
    for (int oz = 0; oz < 3; ++oz)
        for (int oy = 0; oy < 3; ++oy)
            for (int ox = 0; ox < 3; ++ox) {
                const Index nb = neighbour(b, ox - 1, oy - 1, oz - 1);
                const bool have = nb >= 0 && evaluated[std::size_t(nb)];
                const Real* src = have ? field.data() + flat(nb, 0) : nullptr;
                for (int lz = run_lo[oz]; lz <= run_hi[oz]; ++lz)
                    for (int ly = run_lo[oy]; ly <= run_hi[oy]; ++ly) {
                        Real* row = out + (lz + 1) * side * side + (ly + 1) * side + 1;
                        const int sz = lz - (oz - 1) * b_, sy = ly - (oy - 1) * b_;
                        for (int lx = run_lo[ox]; lx <= run_hi[ox]; ++lx)
                            row[lx] = have ? src[local(lx - (ox - 1) * b_, sy, sz)] : outside_;
                    }
            }
}

std::size_t SampleGrid::memoryBytes() const {
    return coords_.capacity() * sizeof(spatial::Voxel) + neighbours_.capacity() * sizeof(Index) +
           slots_.capacity() * sizeof(std::uint64_t) + slot_block_.capacity() * sizeof(Index) +
           evaluated.capacity() + has_moved_.capacity() + value.capacity() * sizeof(Real) +
           raw.capacity() * sizeof(Real) + nearest.capacity() * sizeof(Index) +
           moved_.size() * (sizeof(Vec3) + 32);
}

}  // namespace tomato::surface
