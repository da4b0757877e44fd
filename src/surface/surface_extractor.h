#pragma once
// SurfaceExtractor: the liquid's surface as a triangle mesh (thesis ch. 7), in order:
//  1. the field on the sparse sample grid, from the particles' neighbours in the World's
//     hierarchical hash, one list per block (sec. 7.2, fig. 7.1; field_evaluation.h);
//  2. the visibility correction against membranes (sec. 7.3, Algorithms 3 and 4;
//     visibility_correction.h);
//  3. the volume restoration (beyond the thesis, its sec. 7.5 future work): moving
//     samples onto a membrane removes the liquid's volume on the far side. Around the
//     corrected samples (their blocks and the blocks next to them) every sample is
//     checked; far-side ones are moved onto the membrane too, and the liquid-side ones get
//     back the removed field as one uniform raise d of g, d found by bisection so that the
//     enclosed volume equals the uncorrected surface's;
//  4. marching cubes (marching_cubes.h).
// A caller may read grid() and field() after extract() (tests, benchmarks); nothing else.
#include <cstddef>
#include <optional>
#include <vector>

#include "core/types.h"
#include "spatial/hierarchical_hash.h"
#include "surface/marching_cubes.h"
#include "surface/sample_grid.h"
#include "surface/scalar_field.h"
#include "surface/triangle_view.h"
#include "surface/visibility_correction.h"

namespace tomato::surface {

enum class Evaluation { SharedLists, Naive };

struct SurfaceSettings {
    Real voxel = 0.005;  // sample spacing (the scene's `resolution`), m
    Real support = 0;    // h: field support, the SPH radius, m
    Real spacing = 0;    // the particles' spacing (calibrates the field), m
    FieldKind field = FieldKind::ZhuBridson;
    bool visibility = true;   // correction against membranes
    bool keep_volume = true;  // restoration of the volume the correction removes
    Evaluation evaluation = Evaluation::SharedLists;
    std::optional<Real> iso;              // Thesis field: alpha instead of the calibrated one
    std::optional<Real> particle_radius;  // ZhuBridson: r_p instead of the calibrated one
};

struct SurfaceStats {
    Index vertices = 0, triangles = 0;
    Real volume = 0;              // enclosed by the mesh written
    Real volume_uncorrected = 0;  // enclosed by the surface before the visibility correction
    long long samples_evaluated = 0;
    long long samples_corrected = 0;
    Real volume_raise = 0;  // d of the volume restoration (0: none)
    std::size_t peak_bytes = 0;
};

class SurfaceExtractor {
  public:
    explicit SurfaceExtractor(const SurfaceSettings& settings);
    // Sorts `particles` into `hash` (HierarchicalHash::sortParticles), then steps 1-4.
    const SurfaceStats& extract(spatial::HierarchicalHash& hash, const Vec3Array& particles,
                                const std::vector<TriangleView>& membranes, SurfaceMesh& out);
    const SurfaceStats& stats() const { return stats_; }
    const SampleGrid& grid() const { return grid_; }
    const FieldParameters& field() const { return field_; }
    const SurfaceSettings& settings() const { return settings_; }
    int blockSamples() const { return block_samples_; }

  private:
    void restoreVolume(const Vec3Array& particles);

    SurfaceSettings settings_;
    FieldParameters field_;
    int block_samples_ = 2;
    SampleGrid grid_;
    VisibilityCorrection visibility_;
    MarchingCubes marching_cubes_;
    SurfaceStats stats_;
};

}  // namespace tomato::surface
