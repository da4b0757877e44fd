#pragma once
// Turns a FluidDesc (and the World's obstacles, which bound every fluid) into a
// fluid::Fluid: solver settings, emitters, and boundaries (boxes and planes analytic;
// meshes and spheres from their triangles). Errors are InputErrors located at the scene
// keyword that caused them.
#include <memory>

#include "fluid/fluid.h"
#include "scene/obstacles.h"
#include "scene/scene_desc.h"

namespace tomato {

fluid::FluidSettings fluidSettings(const FluidDesc& desc);
std::vector<fluid::EmitterSettings> fluidEmitters(const FluidDesc& desc);
std::vector<fluid::Boundary> fluidBoundaries(const std::vector<Obstacle>& obstacles);
// `search`: the World's neighbour search, shared by every fluid (outlives the fluid).
std::unique_ptr<fluid::Fluid> buildFluid(const FluidDesc& desc,
                                         const std::vector<Obstacle>& obstacles,
                                         spatial::NeighbourSearch* search);

}  // namespace tomato
