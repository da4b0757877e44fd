#include "surface/surface_extractor.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "surface/field_evaluation.h"

namespace tomato::surface {

SurfaceExtractor::SurfaceExtractor(const SurfaceSettings& s) : settings_(s) {
    if (!(s.voxel > 0) || !std::isfinite(s.voxel))
        throw InputError("surface: resolution must be finite and > 0");
    field_ = calibrateField(s.field, s.support, s.spacing);
    if (s.iso) field_.iso = *s.iso;
    if (s.particle_radius) field_.particle_radius = *s.particle_radius;
    // A block is about one cell of the hash's particle class, 2^ceil(log2 h) (eq. 5.1).
    const Real cell = std::exp2(std::ceil(std::log2(s.support)));
    block_samples_ = std::max(2, int(std::lround(cell / s.voxel)));
    if (block_samples_ > 64)
        throw InputError("surface: resolution " + std::to_string(s.voxel) +
                         " is more than 64 times finer than the particle cell; use a coarser one");
}

const SurfaceStats& SurfaceExtractor::extract(spatial::HierarchicalHash& hash,
                                              const Vec3Array& particles,
                                              const std::vector<TriangleView>& membranes,
                                              SurfaceMesh& out) {
    stats_ = SurfaceStats{};
    out.positions.clear(), out.normals.clear(), out.triangles.clear();
    if (particles.empty()) {
        grid_.build(particles, field_.support, settings_.voxel, block_samples_,
                    field_.outsideValue());
        return stats_;
    }
    hash.sortParticles(particles, field_.support);
    if (settings_.evaluation == Evaluation::SharedLists) {
        grid_.build(particles, field_.support, settings_.voxel, block_samples_,
                    field_.outsideValue());
        stats_.samples_evaluated = evaluateSharedLists(grid_, hash, particles, field_);
    } else {
        AABB box;
        for (const Vec3& p : particles) box.expand(p);
        grid_.buildDense(box.min, box.max, field_.support, settings_.voxel, block_samples_,
                         field_.outsideValue());
        stats_.samples_evaluated = evaluateNaive(grid_, hash, particles, field_);
    }
    const bool correct =
        settings_.visibility && visibility_.setMembranes(membranes, field_.support);
    if (correct) {
        grid_.raw = grid_.value;
        stats_.volume_uncorrected = MarchingCubes::enclosedVolume(grid_, grid_.raw);
        stats_.samples_corrected = visibility_.correctBorder(grid_, particles);
        if (settings_.keep_volume && stats_.samples_corrected > 0) restoreVolume(particles);
    }
    marching_cubes_.extract(grid_, out);
    stats_.vertices = Index(out.positions.size());
    stats_.triangles = Index(out.triangles.size());
    stats_.volume = meshVolume(out);
    if (!correct) stats_.volume_uncorrected = stats_.volume;
    stats_.peak_bytes = grid_.memoryBytes() + (correct ? visibility_.memoryBytes() : 0) +
                        out.positions.capacity() * 2 * sizeof(Vec3) +
                        out.triangles.capacity() * sizeof(spatial::TriangleIndices) +
                        hash.memoryBytes();
    return stats_;
}

void SurfaceExtractor::restoreVolume(const Vec3Array& particles) {
    SampleGrid& g = grid_;
    const Index blocks = g.blockCount();
    const int B3 = g.samplesPerBlock();
    // The region: blocks holding a corrected sample, and the blocks next to them.
    std::vector<Index> region;
    for (Index b = 0; b < blocks; ++b) {
        if (!g.blockMoved(b)) continue;
        for (int k = 0; k < 27; ++k) {
            const Index nb = g.neighbour(b, k % 3 - 1, (k / 3) % 3 - 1, k / 9 - 1);
            if (nb >= 0) region.push_back(nb);
        }
    }
    std::sort(region.begin(), region.end());
    region.erase(std::unique(region.begin(), region.end()), region.end());
    std::vector<std::uint8_t> liquid_side(g.value.size(), 0);
    stats_.samples_corrected += visibility_.correctBlocks(g, particles, region, liquid_side);
    // Samples raised: on the liquid side, with a particle of their own within h (the
    // others stay outside whatever d is, so the surface stays where particles are).
    std::vector<std::int64_t> raised;
    for (Index b : region) {
        if (!g.evaluated[std::size_t(b)]) continue;
        for (int l = 0; l < B3; ++l) {
            const std::int64_t i = g.flat(b, l);
            if (liquid_side[std::size_t(i)] && g.nearest[std::size_t(i)] >= 0) raised.push_back(i);
        }
    }
    if (raised.empty()) return;
    // The cubes whose corners the raise changes: those owned by the region's blocks and
    // by the blocks just below them.
    std::vector<Index> touched;
    for (Index b : region)
        for (int k = 0; k < 8; ++k) {
            const Index nb = g.neighbour(b, -(k & 1), -((k >> 1) & 1), -((k >> 2) & 1));
            if (nb >= 0) touched.push_back(nb);
        }
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    const Real target = stats_.volume_uncorrected;
    const Real elsewhere = MarchingCubes::enclosedVolume(g, g.value) -
                           MarchingCubes::volumeOfBlocks(g, g.value, touched);
    std::vector<Real> trial = g.value;
    auto volume = [&](Real d) {
        for (std::int64_t i : raised) trial[std::size_t(i)] = g.value[std::size_t(i)] + d;
        return elsewhere + MarchingCubes::volumeOfBlocks(g, trial, touched);
    };
    // g is a distance (Zhu-Bridson) or a sum of terms <= 1 per particle (eq. 7.1): a
    // raise of h, or of alpha + 1, is more than any contact removes.
    // The volume grows with d: regula falsi with the Illinois rule (a few volume passes
    // over the region), to a relative error of 1e-4 or 16 passes.
    Real lo = 0, hi = field_.kind == FieldKind::ZhuBridson ? field_.support : field_.iso + 1;
    Real f_lo = volume(lo) - target;
    if (f_lo >= 0) return;
    Real f_hi = volume(hi) - target;
    Real d = hi;
    if (f_hi > 0) {
        int side = 0;
        for (int it = 0; it < 16; ++it) {
            d = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
            if (!(d > lo && d < hi)) d = (lo + hi) / 2;
            const Real f = volume(d) - target;
            if (std::abs(f) <= 1e-4 * target) break;
            if (f < 0) {
                lo = d, f_lo = f;
                if (side == -1) f_hi /= 2;
                side = -1;
            } else {
                hi = d, f_hi = f;
                if (side == 1) f_lo /= 2;
                side = 1;
            }
        }
    }
    stats_.volume_raise = d;
    for (std::int64_t i : raised) g.value[std::size_t(i)] += d;
}

}  // namespace tomato::surface
