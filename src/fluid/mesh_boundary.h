#pragma once
// Triangle-mesh boundaries for the SPH fluid (thesis 9.1; Akinci et al. 2012): the
// triangles are sampled with boundary particles, whose density contribution psi the
// solver computes with its kernel, and a swept test stops any particle whose step
// would cross a triangle, so thin shells (membranes) do not leak either.
// Open for moving membranes: setVertices() re-samples positions and velocities.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fluid/fluid_particles.h"
#include "fluid/fluid_settings.h"

namespace tomato::fluid {

class MeshBoundary {
  public:
    MeshBoundary() = default;
    // Meshes among boundaries; spacing = the sampling distance; cell = the triangle
    // grid cell size (the smoothing radius). Throws InputError on a bad triangle index.
    MeshBoundary(const std::vector<Boundary>& boundaries, Real spacing, Real cell);

    bool empty() const { return triangles_.empty(); }
    const BoundarySamples& samples() const { return samples_; }
    BoundarySamples& samples() { return samples_; }

    // If the segment a -> b crosses a triangle, moves b just before the first hit, on
    // a's side, and removes v's component through the triangle. Returns true if so.
    bool sweep(const Vec3& a, Vec3& b, Vec3& v) const;
    // Smallest distance from x to any triangle within range, or range if none.
    Real distance(const Vec3& x, Real range) const;

  private:
    struct Tri {
        Vec3 a, b, c, n;
        std::string owner;
    };
    void buildGrid();
    template <class F>
    void forEachCandidate(const Vec3& lo, const Vec3& hi, F&& f) const;

    std::vector<Tri> triangles_;
    BoundarySamples samples_;
    Real spacing_ = 0, cell_ = 1;
    std::vector<std::pair<std::uint64_t, int>> grid_;  // (cell key, triangle), sorted
};

}  // namespace tomato::fluid
