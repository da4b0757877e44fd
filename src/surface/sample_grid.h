#pragma once
// SampleGrid: the sparse grid on which the scalar field is sampled (thesis sec. 7.2,
// fig. 7.1). Samples sit at k * voxel for integer k; they are grouped in blocks of
// B x B x B samples, B * voxel about the hash's particle cell (2^ceil(log2 h), sec. 5.3.1),
// so the samples of one block share one neighbour list. Only the blocks within reach of a
// particle exist (plus one layer below them, which owns the cubes whose lowest corner is
// there): the cost follows the liquid, not its bounding box. A block that exists but has
// no particle within h of it is not evaluated and reads as outside.
//
// Plain arrays in block order (blocks sorted by z, then y, then x); a caller reads them
// and the stages of the surface extraction fill them.
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/types.h"
#include "spatial/cell_hash.h"

namespace tomato::surface {

class SampleGrid {
  public:
    // Blocks covering every sample within `reach` of a point of `points`, and the layer
    // below; the field is not evaluated yet (every block reads as outside).
    void build(const Vec3Array& points, Real reach, Real voxel, int block_samples, Real outside);
    // Every block of the box [lo, hi] grown by `reach` (the naive evaluation's full box).
    void buildDense(const Vec3& lo, const Vec3& hi, Real reach, Real voxel, int block_samples,
                    Real outside);

    Real voxel() const { return voxel_; }
    int blockSamples() const { return b_; }  // B
    int samplesPerBlock() const { return b3_; }
    Index blockCount() const { return Index(coords_.size()); }
    const spatial::Voxel& block(Index b) const { return coords_[std::size_t(b)]; }
    // The block at block coordinates c, or -1.
    Index findBlock(const spatial::Voxel& c) const;
    // The neighbour block at offset (dx, dy, dz) in -1..1, or -1.
    Index neighbour(Index b, int dx, int dy, int dz) const {
        return neighbours_[std::size_t(b) * 27 +
                           std::size_t((dx + 1) + 3 * (dy + 1) + 9 * (dz + 1))];
    }
    // Local index of sample (lx, ly, lz) of a block, and flat index in the sample arrays.
    int local(int lx, int ly, int lz) const { return lx + b_ * (ly + b_ * lz); }
    std::int64_t flat(Index b, int l) const { return std::int64_t(b) * b3_ + l; }
    // Integer lattice coordinates of a sample.
    spatial::Voxel sampleCoord(Index b, int lx, int ly, int lz) const {
        const spatial::Voxel& c = coords_[std::size_t(b)];
        return {c.x * b_ + lx, c.y * b_ + ly, c.z * b_ + lz};
    }
    Vec3 latticePosition(const spatial::Voxel& k) const {
        return Vec3(Real(k.x) * voxel_, Real(k.y) * voxel_, Real(k.z) * voxel_);
    }
    // Where a sample is: its lattice point, or where the visibility correction moved it.
    Vec3 position(Index b, int lx, int ly, int lz) const;
    void move(std::int64_t flat_index, const Vec3& p) {
        moved_[flat_index] = p;
        has_moved_[std::size_t(flat_index / b3_)] = 1;
    }
    bool moved(std::int64_t flat_index) const {
        return has_moved_[std::size_t(flat_index / b3_)] && moved_.count(flat_index) != 0;
    }
    bool blockMoved(Index b) const { return has_moved_[std::size_t(b)] != 0; }
    Real outside() const { return outside_; }

    // The values of `field` around block b, samples -1 .. B+1 on each axis, into
    // out[(lz + 1) * (B + 3)^2 + (ly + 1) * (B + 3) + (lx + 1)]; missing or unevaluated
    // blocks read as outside.
    void gatherHalo(Index b, const std::vector<Real>& field, Real* out) const;
    int haloSide() const { return b_ + 3; }

    // Per block: 1 once its samples hold field values.
    std::vector<std::uint8_t> evaluated;
    // Per sample (flat index): g, positive inside (scalar_field.h); the field before the
    // visibility correction (for normals and the volume before correction); the sample's
    // nearest particle within h (its reference point, sec. 7.3), -1 when none.
    std::vector<Real> value, raw;
    std::vector<Index> nearest;

    std::size_t memoryBytes() const;

  private:
    void finish(std::vector<std::uint64_t>& keys, Real voxel, int block_samples, Real outside);
    Index find(std::uint64_t key) const;

    Real voxel_ = 0, outside_ = 0;
    int b_ = 2, b3_ = 8;
    std::vector<spatial::Voxel> coords_;
    std::vector<Index> neighbours_;     // 27 per block
    std::vector<std::uint64_t> slots_;  // open-addressing table of block keys
    std::vector<Index> slot_block_;
    int slot_shift_ = 60;  // 64 - log2(slots_.size())
    std::vector<std::uint8_t> has_moved_;
    std::unordered_map<std::int64_t, Vec3> moved_;
};

}  // namespace tomato::surface
