#pragma once
// Turns a FluidDesc (and the scene's obstacles, which bound every fluid) into a
// fluid::Fluid: solver settings, emitters, and boundaries (boxes, planes, imported
// meshes; spheres are tessellated into meshes). Errors are InputErrors located at the
// scene keyword that caused them.
#include <memory>

#include "fluid/fluid.h"
#include "scene/scene_desc.h"

namespace tomato {

fluid::FluidSettings fluidSettings(const FluidDesc& desc);
std::vector<fluid::EmitterSettings> fluidEmitters(const FluidDesc& desc);
std::vector<fluid::Boundary> fluidBoundaries(const SceneDesc& scene);
std::unique_ptr<fluid::Fluid> buildFluid(const SceneDesc& scene, const FluidDesc& desc);

}  // namespace tomato
