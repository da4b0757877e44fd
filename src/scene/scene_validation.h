#pragma once
// Validation of a SceneDesc: every value's range, the fields a kind of object requires,
// duplicate object names, files (meshes, maps) that do not exist. Works on any SceneDesc
// (parsed or built in code); diagnostics point at the keyword that set the value when
// the desc came from a file (Provenance), else at the object.
#include <vector>

#include "core/error.h"
#include "scene/scene_desc.h"

namespace tomato {

// Statements the language has but this build cannot honour yet (none at present).
// Reject: each is an error at its keyword (the command line). Accept: they are kept
// (an editor that loads and saves scenes for a later build, the writer's round trip).
enum class Unavailable { Reject, Accept };

// Empty when the scene is valid. Messages read "mass must be > 0, got -1".
std::vector<Diagnostic> validateScene(const SceneDesc& scene,
                                      Unavailable unavailable = Unavailable::Reject);

}  // namespace tomato
