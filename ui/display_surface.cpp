#include "display_surface.h"

#include <algorithm>

namespace tomato::studio {

const surface::SurfaceMesh* DisplaySurface::update(const World& world) {
    if (const surface::SurfaceMesh* own = world.surfaceMesh()) {
        mesh_ = *own;
        has_ = true;
        return &mesh_;
    }
    particles_.clear();
    for (const auto& f : world.fluids())
        particles_.insert(particles_.end(), f.fluid->positions().begin(),
                          f.fluid->positions().end());
    has_ = !particles_.empty();
    if (!has_) return nullptr;
    // The settings the World would use (world.cpp), but samples no finer than half the
    // particle spacing: a picture, computed while the user watches, needs no finer grid.
    const SceneDesc& scene = world.scene();
    surface::SurfaceSettings s;
    for (const FluidDesc& d : scene.fluids) s.support = std::max(s.support, d.settings.radius);
    s.spacing = scene.fluids.front().emitters.empty()
                    ? s.support / 2
                    : scene.fluids.front().emitters.front().settings.spacing;
    s.voxel = std::max(scene.output.surface_resolution, 0.5 * s.spacing);
    s.visibility = scene.output.visibility;
    s.field = scene.output.surface_field == SurfaceField::Thesis ? surface::FieldKind::Thesis
                                                                 : surface::FieldKind::ZhuBridson;
    if (!extractor_ || s.voxel != settings_.voxel || s.support != settings_.support ||
        s.spacing != settings_.spacing || s.visibility != settings_.visibility ||
        s.field != settings_.field) {
        extractor_ = std::make_unique<surface::SurfaceExtractor>(s);
        settings_ = s;
    }
    // Planes are left out of the membranes: the fluid's own walls keep it on one side.
    std::vector<surface::TriangleView> membranes;
    for (const ClothObject& c : world.cloths())
        membranes.push_back({&c.cloth().positions(), &c.cloth().triangles()});
    for (const Obstacle& o : world.obstacles())
        if (!o.triangles.empty()) membranes.push_back({&o.vertices, &o.triangles});
    extractor_->extract(hash_, particles_, membranes, mesh_);
    return &mesh_;
}

}  // namespace tomato::studio
