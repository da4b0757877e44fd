#pragma once
// Adding and removing a scene's objects (the studio's Add and Remove): the new object
// of each kind is one that validates and runs as it is, named so that no other object
// has its name. Plain SceneDesc edits, no Qt; the document makes them undoable.
#include "property_spec.h"

namespace tomato::studio {

// Whether objects of `kind` can be added and removed (cloths, fluids, emitters,
// obstacles, lights; not the scene, its camera or its output).
bool canAddOrRemove(ObjectKind kind);
// Adds an object of `kind` (an emitter goes to fluid `fluid`, copying the spacing of
// that fluid's first emitter) and returns it; the scene is unchanged, and the result
// is the scene itself (kind Scene), when `kind` cannot be added.
ObjectRef addObject(SceneDesc& scene, ObjectKind kind, int fluid = 0);
// Removes `ref`; false when it does not exist or cannot be removed.
bool removeObject(SceneDesc& scene, const ObjectRef& ref);

}  // namespace tomato::studio
