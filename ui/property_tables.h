#pragma once
// The property tables of each object kind (scene_properties.h gathers them): every
// parameter the scene language has for that object, in the order a scene file writes it.
#include <vector>

#include "property_spec.h"

namespace tomato::studio {

std::vector<PropertySpec> sceneProperties();
std::vector<PropertySpec> clothProperties();
std::vector<PropertySpec> fluidProperties();
std::vector<PropertySpec> emitterProperties();
std::vector<PropertySpec> obstacleProperties();
std::vector<PropertySpec> cameraProperties();
std::vector<PropertySpec> lightProperties();
std::vector<PropertySpec> outputProperties();

// Emitter `flat` of the scene, numbering the emitters across the fluids in order; the
// fluid it belongs to and its index there. False when there is no such emitter.
bool locateEmitter(const SceneDesc& scene, int flat, int& fluid, int& emitter);
EmitterDesc& emitterAt(SceneDesc& scene, int flat);

}  // namespace tomato::studio
