#pragma once
// The editable parameters of a scene's objects (property_spec.h, one table per kind in
// property_tables.h), what the tree calls each object, and the scene validation's
// findings sorted by the field they concern.
#include <string>
#include <utility>
#include <vector>

#include "property_spec.h"
#include "scene/scene_desc.h"

namespace tomato::studio {

// The editable properties of an object of that kind: every parameter the scene
// language has for it.
const std::vector<PropertySpec>& propertiesOf(ObjectKind kind);
// The property of `kind` written `label`; null when there is none.
const PropertySpec* findProperty(ObjectKind kind, const std::string& label);

// Whether `ref` names an object of `scene`.
bool exists(const SceneDesc& scene, const ObjectRef& ref);
// What the tree shows for it: `cloth "hanky"`, `camera`.
std::string displayName(const SceneDesc& scene, const ObjectRef& ref);

// What the scene validation says about `scene`, sorted for the editor: the messages
// about property `key` of object `ref` (empty key: about the object as a whole).
struct FieldFindings {
    std::vector<std::pair<std::string, std::string>> by_key;  // (key, message)
    std::vector<std::string> other;                           // elsewhere in the scene
};
FieldFindings validateForEditor(const SceneDesc& scene, const ObjectRef& ref);

}  // namespace tomato::studio
