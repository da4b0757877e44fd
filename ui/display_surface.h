#pragma once
// The fluid surface the viewport shows in its "fluid surface" mode (thesis ch. 7,
// surface/surface_extractor.h), extracted on demand from the World's particles when the
// scene itself extracts none (output { surface } off), with the cloths and bounded
// obstacles as membranes for the visibility correction. It has its own hash: the
// World's belongs to the World. No Qt.
#include <memory>

#include "scene/world.h"
#include "spatial/hierarchical_hash.h"
#include "surface/surface_extractor.h"

namespace tomato::studio {

class DisplaySurface {
  public:
    // The surface of `world`'s fluids now; null when it has no fluid particles. The
    // World's own surface when it extracts one.
    const surface::SurfaceMesh* update(const World& world);
    void clear() { mesh_ = {}, has_ = false; }
    const surface::SurfaceMesh* mesh() const { return has_ ? &mesh_ : nullptr; }

  private:
    spatial::HierarchicalHash hash_;
    std::unique_ptr<surface::SurfaceExtractor> extractor_;
    surface::SurfaceSettings settings_;
    Vec3Array particles_;
    surface::SurfaceMesh mesh_;
    bool has_ = false;
};

}  // namespace tomato::studio
